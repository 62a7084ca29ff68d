"""SessionMeasures survive their JSON form exactly: every float bit for bit, NaN and inf too."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from clinic_app.metrics.session_measures import (
    SessionMeasures,
    compute_session_measures,
    measures_from_json,
    measures_to_json,
)
from tests.metrics.motions import abduction_direction, series, set_arm, standing

FPS = 30.0


def _waving(n: int, centre, lag: int = 0) -> np.ndarray:
    j = standing(n, centre=centre)
    t = (np.arange(n) - lag) / FPS
    angle = 50 + 40 * np.sin(2 * np.pi * 0.4 * t)
    set_arm(j, "left", abduction_direction("left", angle))
    set_arm(j, "right", abduction_direction("right", angle))
    return j


def _assert_same(a: object, b: object, where: str = "measures") -> None:
    """Equal in type and value, NaN equal to NaN, 0.0 different from -0.0, dict order kept
    (a numpy float64 the measures hold comes back as the Python float of the same bits)."""
    if isinstance(a, float):
        assert isinstance(b, float), f"{where}: {b!r} is not a float"
        assert (math.isnan(a) and math.isnan(b)) or a.hex() == b.hex(), f"{where}: {a!r} != {b!r}"
        return
    assert type(a) is type(b), f"{where}: {type(a).__name__} != {type(b).__name__}"
    if dataclasses.is_dataclass(a):
        for f in dataclasses.fields(a):
            _assert_same(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
    elif isinstance(a, dict):
        assert isinstance(b, dict)
        assert list(a) == list(b), f"{where}: keys differ"
        for k in a:
            _assert_same(a[k], b[k], f"{where}[{k!r}]")
    elif isinstance(a, (list, tuple)):
        assert isinstance(b, (list, tuple)) and len(a) == len(b), f"{where}: lengths differ"
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            _assert_same(x, y, f"{where}[{k}]")
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


def _through_text(m: SessionMeasures) -> SessionMeasures:
    """As the store keeps it: strict JSON text (no NaN token) and back."""
    text = json.dumps(measures_to_json(m), allow_nan=False)
    return measures_from_json(json.loads(text))


@pytest.fixture(scope="module")
def pair_measures() -> SessionMeasures:
    n = 1200
    child_valid = np.ones(n, bool)
    child_valid[:300] = False
    return compute_session_measures(
        [series(_waving(n, (-0.2, 0.2, 2.4), lag=15), "child", valid=child_valid),
         series(_waving(n, (0.8, 0.0, 2.6)), "therapist", track_id=2)],
        total_frames=n, child_height_m=1.05, person_roles=("child",))


def test_a_computed_two_person_session_round_trips_exactly(pair_measures) -> None:
    m = pair_measures
    # what the round trip must carry: imitation segments, bone ratios, flags and NaN values
    assert m.imitation is not None and m.imitation.segments
    assert m.quality.bone_ratios and m.quality.flags
    assert any(math.isnan(v) for v in m.values.values())  # the therapist's own are not asked
    back = _through_text(m)
    _assert_same(m, back)
    assert back.quality.poor == m.quality.poor


def test_a_session_with_one_person_round_trips_exactly() -> None:
    m = compute_session_measures([series(_waving(300, (0, 0, 2.5)), "therapist")],
                                 total_frames=400)
    assert m.imitation is None and math.isnan(m.values["coverage_child"]) is False
    _assert_same(m, _through_text(m))


def test_infinities_and_extra_values_round_trip(pair_measures) -> None:
    values = dict(pair_measures.values)
    first, second = list(values)[:2]
    values[first], values[second] = math.inf, -math.inf
    m = dataclasses.replace(pair_measures, values=values, extra={
        "note": "x", "n": 3, "ok": True, "none": None, "nan": math.nan, "neg_zero": -0.0,
        "pair": (1.5, math.inf), "list": [1, "NaN"], "nested": {"a": (-math.inf,)}})
    back = _through_text(m)
    _assert_same(m, back)
    assert back.values[first] == math.inf and back.values[second] == -math.inf
    assert back.extra["list"] == [1, "NaN"]  # a string stays a string


def test_extra_without_a_json_form_is_refused(pair_measures) -> None:
    m = dataclasses.replace(pair_measures, extra={"array": np.zeros(3)})
    with pytest.raises(TypeError, match="has no JSON form"):
        measures_to_json(m)


def test_a_payload_of_another_form_is_refused(pair_measures) -> None:
    data = measures_to_json(pair_measures)
    for broken in ({**data, "values": {"x": "high"}}, {k: v for k, v in data.items()
                                                        if k != "coverage"}):
        with pytest.raises(ValueError):
            measures_from_json(broken)
