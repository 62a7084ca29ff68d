"""Measures and reports say when nobody confirmed who is who and the cues were not sure."""

from __future__ import annotations

from clinic_app.domain.skeleton import TrackInfo, TrackRole
from clinic_app.metrics.quality import ROLES_UNCONFIRMED, role_flags
from clinic_app.reports import i18n


def _track(tid: int, role: str, confidence: float | None, manual: str | None = None) -> TrackInfo:
    return TrackInfo(run_id=1, track_id=tid, role=TrackRole(manual or role), role_cue="stature",
                     convention="blazepose33", frames_valid=100,
                     manual_role=None if manual is None else TrackRole(manual),
                     suggested_role=TrackRole(role), role_confidence=confidence)


def test_unconfirmed_roles_of_low_confidence_are_flagged() -> None:
    sure = [_track(1, "child", 0.9), _track(2, "therapist", 0.8), _track(3, "other", 0.5)]
    unsure = [_track(1, "child", 0.3), _track(2, "therapist", 0.8)]
    assert role_flags(sure) == ()
    assert role_flags(unsure) == (ROLES_UNCONFIRMED,)
    assert role_flags([_track(1, "child", None), _track(2, "therapist", 0.9)]) == (
        ROLES_UNCONFIRMED,)  # a run stored before confidences were kept
    assert role_flags([_track(1, "unknown", 0.0), _track(2, "therapist", 0.9)]) == (
        ROLES_UNCONFIRMED,)  # no child named at all
    # Once the user has said who is who, the low confidence no longer matters.
    confirmed = [_track(1, "child", 0.3, manual="child"), _track(2, "therapist", 0.8)]
    assert role_flags(confirmed) == ()
    assert "not confirmed" in i18n.flag_label("en", ROLES_UNCONFIRMED)
    assert "confirmados" in i18n.flag_label("pt", ROLES_UNCONFIRMED)
