"""Worker thread, processing queue, settings and the 3D view, without the database."""

from __future__ import annotations

import json
import threading
import time

import numpy as np
import pytest

from clinic_app.domain.errors import InvalidInput, RecordingError
from clinic_app.domain.processing import PlacementMethod
from clinic_app.services import settings as st


# --- settings ------------------------------------------------------------------------------
def test_settings_round_trip_in_app_home(_private_app_home):
    s = st.AppSettings(camera_name="Kinect A", default_placement=PlacementMethod.CRMH,
                       suit=st.SuitColour((100, 150, 10), (140, 255, 200)))
    path = st.save_settings(s)
    assert path.parent == _private_app_home
    assert st.load_settings() == s


def test_settings_v1_file_is_upgraded(_private_app_home):
    (_private_app_home / "settings.json").write_text(json.dumps(
        {"schema_version": 1, "suit_low": [95, 120, 5], "suit_high": [145, 250, 170],
         "placement": "metric-height", "camera_name": "cam"}))
    s = st.load_settings()
    assert s.schema_version == st.SCHEMA_VERSION
    assert s.suit.hsv_low == (95, 120, 5) and s.suit.hsv_high == (145, 250, 170)
    assert s.default_placement is PlacementMethod.METRIC_HEIGHT


def test_settings_v2_file_with_the_old_default_suit_gets_the_new_one(_private_app_home):
    """The authors' range (hue 90-150) took in teal shirts; a clinic that never picked its
    own suit colour gets the new default, one that picked its own keeps it."""
    old = {"schema_version": 2, "suit": {"hsv_low": [90, 140, 0], "hsv_high": [150, 255, 174]}}
    (_private_app_home / "settings.json").write_text(json.dumps(old))
    s = st.load_settings()
    assert (s.suit.hsv_low, s.suit.hsv_high) == (st.DEFAULT_SUIT_HSV_LOW, st.DEFAULT_SUIT_HSV_HIGH)
    own = {"schema_version": 2, "suit": {"hsv_low": [0, 120, 40], "hsv_high": [8, 255, 220]}}
    (_private_app_home / "settings.json").write_text(json.dumps(own))
    s = st.load_settings()
    assert (s.suit.hsv_low, s.suit.hsv_high) == ((0, 120, 40), (8, 255, 220))


def test_settings_newer_or_broken_file(_private_app_home):
    f = _private_app_home / "settings.json"
    f.write_text(json.dumps({"schema_version": 99}))
    with pytest.raises(InvalidInput, match="newer clinic_app"):
        st.load_settings()
    f.write_text("{not json")
    assert st.load_settings() == st.AppSettings()
    assert (_private_app_home / "settings.json.broken").is_file()


def test_unknown_processing_runner_is_refused(_private_app_home):
    (_private_app_home / "settings.json").write_text(json.dumps(
        {"schema_version": st.SCHEMA_VERSION, "processing_runner": "gpu"}))
    with pytest.raises(InvalidInput, match="'process' or a 'thread'"):
        st.load_settings()


def test_suit_colour_out_of_range_is_refused():
    with pytest.raises(InvalidInput, match="outside hue"):
        st.SuitColour((200, 0, 0), (210, 255, 255))


# --- worker --------------------------------------------------------------------------------
def test_worker_runs_off_the_main_thread_and_reports(qtbot):
    from clinic_app.gui.worker import TaskHandle

    seen_threads = []

    def work(task):
        seen_threads.append(threading.get_ident())
        for i in range(5):
            task.progress((i + 1) / 5, f"step {i}")
            time.sleep(0.06)
        return 42

    handle = TaskHandle(work)
    progress = []
    handle.progress.connect(lambda f, m: progress.append((f, m, threading.get_ident())))
    with qtbot.waitSignal(handle.succeeded, timeout=5000) as blocker:
        handle.start()
    assert blocker.args == [42]
    assert seen_threads[0] != threading.get_ident()
    assert progress and progress[-1][0] == 1.0
    assert all(t == threading.get_ident() for *_x, t in progress)  # slots on the main thread


def test_worker_cancel_and_failure(qtbot):
    from clinic_app.gui.worker import TaskHandle

    def loop(task):
        while True:
            task.check_cancelled()
            time.sleep(0.01)

    h = TaskHandle(loop).start()
    with qtbot.waitSignal(h.cancelled, timeout=5000):
        h.cancel()
    qtbot.waitUntil(lambda: not h.is_running())

    def bad(task):
        raise RecordingError("The recording x.mp4 does not exist.")

    h2 = TaskHandle(bad)
    with qtbot.waitSignal(h2.failed, timeout=5000) as blocker:
        h2.start()
    assert isinstance(blocker.args[0], RecordingError)


def test_queue_runs_jobs_one_after_another(qtbot):
    from clinic_app.gui.processing_queue import ProcessingQueue

    running = []
    overlap = []

    def process(rid, task):
        if running:
            overlap.append(rid)
        running.append(rid)
        for i in range(4):
            task.check_cancelled()
            time.sleep(0.08)
            task.progress((i + 1) / 4, "")
        running.remove(rid)
        return f"run-{rid}"

    q = ProcessingQueue(process, frame_count=lambda rid: 100)
    done, prog = [], []
    q.job_succeeded.connect(lambda rid, run: done.append((rid, run)))
    q.job_progress.connect(prog.append)
    q.enqueue(1)
    q.enqueue(2)
    assert not q.enqueue(2)  # already queued
    qtbot.waitUntil(lambda: len(done) == 2, timeout=10000)
    assert done == [(1, "run-1"), (2, "run-2")] and not overlap
    last = [p for p in prog if p.recording_id == 2][-1]
    assert last.frames_done == 100 and last.fps and last.fps > 0
    assert "100 / 100 frames" in last.describe()


def test_queue_takes_a_recording_again_once_its_result_is_reported(qtbot):
    """The result signal comes before the job's thread has ended: a slot that queues the same
    recording again (a re-run, a resume after cancel) must not be refused. (The benchmark did
    this right after job_succeeded, was refused, and waited for ever for a job never started.)"""
    from clinic_app.gui.processing_queue import ProcessingQueue

    q = ProcessingQueue(lambda rid, task: f"run-{rid}", frame_count=lambda rid: 10)
    done, requeued = [], []

    def again(rid, run):
        done.append(run)
        if len(done) == 1:
            requeued.append((q.enqueue(rid), q.pending(), q.current()))

    q.job_succeeded.connect(again)
    assert q.enqueue(7)
    qtbot.waitUntil(lambda: bool(requeued), timeout=10000)
    assert requeued == [(True, [7], None)]
    qtbot.waitUntil(lambda: len(done) == 2, timeout=10000)
    assert done == ["run-7", "run-7"]
    qtbot.waitUntil(lambda: not q.is_busy(), timeout=10000)


def test_queue_cancel_current(qtbot):
    from clinic_app.gui.processing_queue import ProcessingQueue

    def process(rid, task):
        for _ in range(500):
            task.check_cancelled()
            time.sleep(0.01)
        raise AssertionError("not cancelled")

    q = ProcessingQueue(process, frame_count=lambda rid: 10)
    with qtbot.waitSignal(q.job_started, timeout=3000):
        q.enqueue(7)
    with qtbot.waitSignal(q.job_cancelled, timeout=5000) as b:
        q.cancel_current()
    assert b.args == [7]
    qtbot.waitUntil(lambda: not q.is_busy())


# --- errors --------------------------------------------------------------------------------
def test_error_box_folds_details_away(qtbot):
    from clinic_app.domain.errors import ClinicError
    from clinic_app.gui.errors import error_box

    box = error_box(None, ClinicError("The height must be between 0.45 and 2.30 m.", details="got 3.1"))
    assert box.text() == "The height must be between 0.45 and 2.30 m."
    assert box.detailedText() == "got 3.1"
    box2 = error_box(None, ZeroDivisionError("boom"))
    assert "unexpected" in box2.text() and "ZeroDivisionError" in box2.detailedText()


def test_uncaught_exception_is_logged_and_shown(qtbot, tmp_path, monkeypatch):
    import sys

    from clinic_app.gui import errors

    monkeypatch.setattr(sys, "excepthook", sys.excepthook)
    monkeypatch.setattr(threading, "excepthook", threading.excepthook)
    log_file = tmp_path / "clinic.log"
    errors.install_excepthooks(log_file)
    before = len(errors.last_shown)
    t = threading.Thread(target=lambda: 1 / 0)
    t.start()
    t.join()
    qtbot.waitUntil(lambda: len(errors.last_shown) > before, timeout=3000)
    assert "ZeroDivisionError" in errors.last_shown[-1][1]
    assert "ZeroDivisionError" in log_file.read_text()
    boxes = errors.open_boxes()
    assert any("unexpected" in b.text() for b in boxes)  # shown, not only logged
    for box in boxes:
        box.close()


# --- 3D view -------------------------------------------------------------------------------
def _standing_person(x: float, z: float, height: float) -> np.ndarray:
    j = np.zeros((33, 3), np.float32)
    j[:, 0] = x
    j[:, 2] = z
    j[:, 1] = np.linspace(-height / 2, height / 2, 33)  # y down: head first
    return j


def test_3d_views_draw_both_people_and_turn(qtbot):
    from clinic_app.gui.skeleton3d_view import PersonPose3D, Skeleton3DView

    free, top = Skeleton3DView("free"), Skeleton3DView("top")
    for v in (free, top):
        qtbot.addWidget(v)
        v.resize(400, 300)
    people = [PersonPose3D("child", "blazepose33", _standing_person(-0.5, 2.2, 1.1)),
              PersonPose3D("therapist", "blazepose33", _standing_person(0.6, 2.6, 1.7))]
    for v in (free, top):
        v.set_people(people)
    # top view: the nearer child is lower on screen, the left one further left
    pc, pt = top.project(people[0].joints).mean(0), top.project(people[1].joints).mean(0)
    assert pc[1] > pt[1] and pc[0] < pt[0]
    before = free.project(people[1].joints).copy()
    free.turn(90, 0)
    assert not np.allclose(before, free.project(people[1].joints))
    img = free.grab().toImage()
    # something orange (the child) was drawn
    orange = [img.pixelColor(x, y) for x in range(0, 400, 2) for y in range(0, 300, 2)]
    assert any(c.red() > 200 and 100 < c.green() < 150 and c.blue() < 60 for c in orange)


def test_closing_stops_running_tasks(qtbot):
    from clinic_app.gui.worker import TaskHandle, stop_all_tasks

    started = threading.Event()

    def loop(task):
        started.set()
        while True:
            task.check_cancelled()
            time.sleep(0.01)

    h = TaskHandle(loop).start()
    assert started.wait(5)
    assert stop_all_tasks(5000)
    assert h.qthread.isFinished()


def test_progress_never_runs_backwards(qtbot):
    """Frames estimated, then frames saved (a smaller fraction): the bar keeps the furthest."""
    from clinic_app.gui.processing_queue import ProcessingQueue

    def process(rid, task):
        for f in (0.2, 0.4, 0.25, 0.6, 0.5, 1.0):
            task.progress(f, "")
            time.sleep(0.06)
        return "run"

    q = ProcessingQueue(process, frame_count=lambda rid: 20)
    seen = []
    q.job_progress.connect(lambda p: seen.append(p.fraction))
    with qtbot.waitSignal(q.job_succeeded, timeout=5000):
        q.enqueue(1)
    assert seen == sorted(seen) and seen[-1] == 1.0 and 0.6 in seen
