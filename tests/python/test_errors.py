# Bad input raises dem.Error with the engine's own message (file:line: key), never a crash.
import numpy as np
import pytest

import dem
from conftest import SMALL_BED


def test_bad_yaml_names_file_line_and_key(tmp_path):
    text = SMALL_BED.read_text().replace("kn: 1.0e4, kt: 2.5e3, e: 0.5, mu_s: 0.3, mu_r: 0.03}\n  - {pair: [glass, wall]",
                                         "kn: -1.0e4, kt: 2.5e3, e: 0.5, mu_s: 0.3, mu_r: 0.03}\n  - {pair: [glass, wall]", 1)
    assert "kn: -1.0e4" in text
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    line = 1 + text.splitlines().index(next(l for l in text.splitlines() if "kn: -1.0e4" in l))
    with pytest.raises(dem.Error) as e:
        dem.load_scene(str(bad))
    msg = str(e.value)
    assert f"bad.yaml:{line}" in msg and "kn" in msg


def test_unknown_key_from_a_string_is_named():
    text = SMALL_BED.read_text().replace("neighbor:", "neighbour:")
    with pytest.raises(dem.Error) as e:
        dem.load_model_from_string(text, "inline.yaml")
    assert "inline.yaml:" in str(e.value) and "neighbour" in str(e.value)


def test_missing_file():
    with pytest.raises(dem.Error) as e:
        dem.load_scene("/nonexistent/scene.yaml")
    assert "/nonexistent/scene.yaml" in str(e.value)


def test_bad_particles_are_refused_before_any_is_added(small_scene):
    w = dem.World(small_scene.model)
    with pytest.raises(dem.Error, match="no material 'sand'"):
        w.add_particle([0.01, 0.01, 0.01], 1e-3, "sand")
    with pytest.raises(dem.Error, match="not a particle material"):
        w.add_particle([0.01, 0.01, 0.01], 1e-3, "wall")
    with pytest.raises(dem.Error, match="radius"):
        w.add_particle([0.01, 0.01, 0.01], -1e-3, 0)
    with pytest.raises(dem.Error, match="finite"):
        w.add_particle([np.nan, 0.01, 0.01], 1e-3, 0)
    with pytest.raises(dem.Error, match=r"\(N, 3\)"):
        w.add_particles(np.zeros((4, 2)), np.ones(4) * 1e-3, 0)
    radii = np.array([1e-3, 1e-3, 0.0])
    with pytest.raises(dem.Error, match="radius"):
        w.add_particles(np.full((3, 3), 0.01), radii, "glass")
    assert len(w) == 0
    with pytest.raises(TypeError):
        w.add_particle([0.01, 0.01], 1e-3, 0)


def test_bad_calls_on_a_world(small_scene):
    w = dem.World(small_scene.model)
    with pytest.raises(dem.Error, match="must not be negative"):
        w.step(-1)
    with pytest.raises(dem.Error, match="tool id 3"):
        dem.tool_pose(w, 3)
    with pytest.raises(dem.Error):
        w.set_time_step(-1.0)
    dem.add_model_tools(w)
    with pytest.raises(dem.Error, match="unit quaternion"):
        dem.step_tool_to(w, 0, [0.0, 0.0, 0.0], (0.0, 0.0, 0.0, 2.0), 1)
    with pytest.raises(dem.Error, match="4 numbers"):
        dem.set_tool_target(w, 0, [0.0, 0.0, 0.0], (1.0, 0.0, 0.0), 1)
    assert dem.find_tool(w, "no such tool") is None


def test_a_missing_checkpoint_is_an_error(small_scene):
    with pytest.raises(dem.Error):
        dem.World.load_checkpoint(small_scene.model, "/nonexistent/world.ckpt")
