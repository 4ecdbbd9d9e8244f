"""Scene loading from Python: files, dicts, overrides and the errors they raise."""

import covsim
import pytest
from conftest import kinematic_scene


def test_file_with_overrides_as_dict_and_as_strings(source_dir):
    path = source_dir / "scenes" / "panagou2015.yaml"
    a = covsim.load_scene(path, {"time.duration": 20, "seed": 3})
    b = covsim.load_scene(str(path), ["time.duration=20", "seed=3"])
    assert a.name == "panagou2015"
    assert a.duration == 20.0 and a.seed == 3 and a.dt == 0.01
    assert a.robot_count == 5
    assert a.domain == (0.0, 0.0, 25.0, 25.0)
    assert a.controller == "paper"
    assert a.to_yaml() == b.to_yaml()
    assert a.hash() == b.hash()
    assert a.overrides == ["time.duration=20", "seed=3"]


def test_dict_scene_reads_back_from_its_yaml():
    scene = covsim.load_scene(kinematic_scene([[5, 5, 0], [20, 20, 1]]))
    assert scene.source == "<dict>"
    assert scene.robot_count == 2
    again = covsim._covsim.load_scene_text(scene.to_yaml(), "<again>")
    assert again.hash() == scene.hash()


def test_bad_field_raises_value_error_naming_file_and_field(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nsensing: {rnage: 3}\n")
    with pytest.raises(ValueError) as info:
        covsim.load_scene(bad)
    assert str(bad) in str(info.value)
    assert "sensing.rnage" in str(info.value)


def test_bad_override_raises_value_error_naming_it(source_dir):
    with pytest.raises(ValueError, match="sensing.range"):
        covsim.load_scene(source_dir / "scenes" / "panagou2015.yaml", {"sensing.range": -1})


def test_unknown_controller_raises_value_error():
    with pytest.raises(ValueError, match="controller") as info:
        covsim.load_scene(kinematic_scene([[5, 5, 0]], controller="no_such_controller"))
    assert "<dict>" in str(info.value)


def test_missing_file_raises_value_error(tmp_path):
    with pytest.raises(ValueError, match="nothing.yaml"):
        covsim.load_scene(tmp_path / "nothing.yaml")
