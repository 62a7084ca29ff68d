"""A hand-edited settings file with wrongly typed values is a sentence, never a crash."""

from __future__ import annotations

import json

import pytest

from clinic_app.domain.errors import InvalidInput
from clinic_app.services.settings import AppSettings, load_settings, save_settings


@pytest.mark.parametrize("changes, words", [
    ({"max_long_side_px": "big"}, "max_long_side_px"),
    ({"max_long_side_px": True}, "whole number"),
    ({"max_long_side_px": 1.5}, "whole number"),
    ({"max_people": "ten"}, "max_people"),
    ({"max_people": 0}, "people limit"),
    ({"database_url": 5}, "database_url"),
    ({"processing_runner": ["process"]}, "processing_runner"),
    ({"suit": "blue"}, "suit colour"),
    ({"suit": {"hsv_low": "abc", "hsv_high": [1, 2, 3]}}, "suit colour"),
    ({"schema_version": "two"}, "schema_version"),
    ({"schema_version": 99}, "newer clinic_app"),
])
def test_wrongly_typed_values_are_refused_with_a_sentence(tmp_path, changes, words):
    path = save_settings(AppSettings(), tmp_path / "settings.json")
    data = json.loads(path.read_text())
    data.update(changes)
    path.write_text(json.dumps(data))
    with pytest.raises(InvalidInput) as err:
        load_settings(path)
    assert words in err.value.user_message
    assert json.loads(path.read_text()) == data  # the user's file is left for them to fix


def test_an_unknown_placement_falls_back_to_the_default(tmp_path):
    path = save_settings(AppSettings(), tmp_path / "settings.json")
    data = json.loads(path.read_text()) | {"default_placement": {"not": "a method"}}
    path.write_text(json.dumps(data))
    assert load_settings(path).default_placement == AppSettings().default_placement


def test_the_people_limit_covers_a_group_of_ten_and_reaches_the_backend(tmp_path, monkeypatch):
    """An older settings file without the limit gets 10; a clinic's own limit is what
    processing hands the pose backend."""
    from clinic_app.services.processing import ProcessingOptions

    monkeypatch.setenv("CLINIC_APP_HOME", str(tmp_path))
    path = save_settings(AppSettings(), tmp_path / "settings.json")
    data = json.loads(path.read_text())
    del data["max_people"]
    path.write_text(json.dumps(data))
    assert load_settings(path).max_people == 10
    save_settings(AppSettings(max_people=14))
    assert ProcessingOptions.from_settings(load_settings()).estimator == {"max_people": 14}
