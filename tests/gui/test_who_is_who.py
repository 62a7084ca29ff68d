"""Who-is-who confirmation through the GUI on a real processed clip: every track listed with a
picture, the roles chosen by the buttons stored as the user's, the people placed again with
their confirmed roles' heights, each body of its person's recorded height."""

from __future__ import annotations

import numpy as np
import pytest

from clinic_app.geometry.stature import estimate_stature_m
from clinic_app.persistence.repositories import SkeletonRepository
from clinic_app.services import records
from clinic_app.services.processing import ProcessingOptions, process_recording
from tests.conftest import shared_file

pytestmark = pytest.mark.slow

CHILD_H, THERAPIST_H = 1.14, 1.71


def test_confirmation_stores_the_roles_and_places_again(window, qtbot, database):
    video = shared_file("pose2sim/multi_cam01.mp4")
    records.register_patient(database, "C021", "child")
    records.add_height(database, "C021", "2026-01-05", CHILD_H)
    records.register_patient(database, "T03", "therapist")
    records.add_height(database, "T03", "2026-01-05", THERAPIST_H)
    session = records.create_session(database, "C021", "T03", "2026-02-02")
    rec = records.import_recording(database, session.id, video)
    run = process_recording(database, rec.id, options=ProcessingOptions(
        max_long_side=640, max_frames=30, filter=None, swap_window_s=0.2))
    repo = SkeletonRepository(database)
    tracks = sorted(repo.tracks(run.id), key=lambda t: -t.frames_valid)
    assert len(tracks) >= 2 and not any(t.confirmed for t in tracks)

    window.open_review(records.get_recording(database, rec.id))
    who = window.review.confirm_roles()
    assert who is not None
    rows = {r.track_id: r for r in who.view.rows}
    assert set(rows) == {t.track_id for t in tracks}
    for t in tracks:  # the suggestion is selected, a picture is shown, the evidence is said
        row = rows[t.track_id]
        assert row.picture.pixmap() is not None and not row.picture.pixmap().isNull()
        assert f"Suggested: {t.suggested_role}" in row.label.text()
        if str(t.suggested_role) in row.buttons:
            assert row.chosen() == t.suggested_role
    child, therapist, *rest = tracks
    rows[child.track_id].buttons["child"].click()
    rows[therapist.track_id].buttons["therapist"].click()
    for t in rest:
        rows[t.track_id].buttons["not-a-person"].click()
    with qtbot.waitSignal(window.review.placement_updated, timeout=60_000) as replaced:
        who.view.confirm_button.click()
    (new_run,) = replaced.args
    assert new_run != run.id and window.review.run_id == new_run

    want = {child.track_id: "child", therapist.track_id: "therapist"} | {
        t.track_id: "not-a-person" for t in rest}
    for run_id in (run.id, new_run):  # stored on the shown run and on the re-placed one
        stored = {t.track_id: t for t in repo.tracks(run_id)}
        assert {k: stored[k].manual_role for k in want} == want
        assert all(stored[k].confirmed for k in want)
    # Each confirmed person has a body of their recorded height (BlazePose's own body is
    # adult-sized for everyone), and the raw body's scale is kept for the next re-placement.
    for t, h in ((child, CHILD_H), (therapist, THERAPIST_H)):
        s = repo.load_series(new_run, t.track_id)
        stature = estimate_stature_m(s.joints_3d[s.valid], s.convention)
        assert float(np.median(stature)) == pytest.approx(h, rel=0.01)
        assert s.body_scale is not None and np.isfinite(s.body_scale).all()
