"""Files are written whole or not at all: a process killed mid-write leaves the old file whole."""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import threading
import time

import pytest

from clinic_app.io.atomic import PART_SUFFIX, atomic_path, atomic_write, write_text
from tests.conftest import REPO_ROOT

OLD = "old settings, whole\n" * 100

#: A child that writes a large file through atomic_write, says when it is half-way, then stalls
#: (it is killed there, as a crash or a power cut would stop it).
_WRITER = """
import sys, time
from clinic_app.io.atomic import atomic_write
with atomic_write(sys.argv[1], "w") as fh:
    for k in range(20000):
        fh.write("new line %d, this write never finishes\\n" % k)
    fh.flush()
    print("half-way", flush=True)
    time.sleep(60)
    fh.write("the end")
"""


@pytest.mark.skipif(os.name != "posix", reason="kills the writer with SIGKILL")
def test_a_writer_killed_mid_write_leaves_the_old_file_whole(tmp_path):
    target = tmp_path / "settings.json"
    target.write_text(OLD)
    child = subprocess.Popen([sys.executable, "-c", _WRITER, str(target)], cwd=REPO_ROOT,
                             stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout is not None
        assert child.stdout.readline().strip() == "half-way"
        parts = [p for p in tmp_path.iterdir() if p.name.endswith(PART_SUFFIX)]
        assert len(parts) == 1 and parts[0].stat().st_size > 100_000  # it really was writing
        os.kill(child.pid, signal.SIGKILL)
    finally:
        child.wait(timeout=30)
    assert child.returncode == -signal.SIGKILL
    assert target.read_text() == OLD  # the old file, whole
    # nothing under the real name but the old file; the hidden part file is the only leftover
    assert sorted(p.name for p in tmp_path.iterdir() if not p.name.endswith(PART_SUFFIX)) == [
        "settings.json"]


def test_an_exception_inside_the_block_keeps_the_old_file_and_leaves_no_part(tmp_path):
    target = tmp_path / "export.csv"
    target.write_text(OLD)
    with pytest.raises(RuntimeError), atomic_write(target, "w", newline="") as fh:
        fh.write("half a row,")
        raise RuntimeError("disk full")
    assert target.read_text() == OLD
    assert [p.name for p in tmp_path.iterdir()] == ["export.csv"]
    with pytest.raises(RuntimeError), atomic_path(tmp_path / "report.pdf") as tmp:
        tmp.write_bytes(b"%PDF-half")
        raise RuntimeError("reportlab failed")
    assert [p.name for p in tmp_path.iterdir()] == ["export.csv"]


@pytest.mark.skipif(os.name != "posix", reason="POSIX permission bits")
def test_new_files_are_private_and_existing_files_keep_their_mode(tmp_path):
    new = write_text(tmp_path / "report.csv", "a,b\n")
    assert stat.S_IMODE(new.stat().st_mode) == 0o600  # children's data: this user only
    shared = tmp_path / "settings.json"
    shared.write_text("{}")
    shared.chmod(0o640)  # a file the clinic shared on purpose stays shared
    write_text(shared, '{"lang": "pt"}')
    assert stat.S_IMODE(shared.stat().st_mode) == 0o640 and "pt" in shared.read_text()


def test_the_umask_is_never_changed_while_threads_write(tmp_path):
    """Writers on several threads: each file whole, and the process umask as it was."""
    mask = os.umask(0o027)
    try:
        errors: list[BaseException] = []

        def write(k: int) -> None:
            try:
                for n in range(20):
                    write_text(tmp_path / f"f{k}.txt", f"{k}:{n}\n" * 200)
            except BaseException as exc:  # noqa: BLE001
                errors.append(exc)

        threads = [threading.Thread(target=write, args=(k,)) for k in range(4)]
        for t in threads:
            t.start()
        deadline = time.monotonic() + 60
        while any(t.is_alive() for t in threads) and time.monotonic() < deadline:
            current = os.umask(0o027)  # read it back (and set the same value again)
            assert current == 0o027
            time.sleep(0.001)
        for t in threads:
            t.join()
        assert not errors
        for k in range(4):
            assert (tmp_path / f"f{k}.txt").read_text() == f"{k}:19\n" * 200
    finally:
        os.umask(mask)
