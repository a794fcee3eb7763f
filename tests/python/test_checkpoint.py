# A checkpoint saved from Python continues bit-identically, with its tools added again.
import numpy as np

import dem
from conftest import lower_tool, settled_world


def state(w):
    """The state in id order: a restart rebuilds its neighbour list, and so re-sorts the
    slots at other steps, without changing any particle's doubles."""
    p = w.particles
    s = np.column_stack([p.id, p.x, p.y, p.z, p.vx, p.vy, p.vz, p.wx, p.wy, p.wz])
    return s[np.argsort(p.id)]


def test_restart_with_tools_is_bit_identical(small_scene, tmp_path):
    a = settled_world(small_scene, 1500)
    dem.add_model_tools(a)
    lower_tool(a, 5, 20, 2.5e-4)
    path = str(tmp_path / "world.ckpt")
    a.save_checkpoint(path)
    b = dem.World.load_checkpoint(small_scene.model, path, model_tools=True)
    assert (b.time, b.step_count, b.dt) == (a.time, a.step_count, a.dt)
    assert np.array_equal(state(a), state(b))
    wa = lower_tool(a, 5, 20, 2.5e-4)
    wb = lower_tool(b, 5, 20, 2.5e-4)
    for x, y in zip(wa, wb):
        assert np.array_equal(x["force"], y["force"]) and np.array_equal(x["torque"], y["torque"])
    assert np.array_equal(state(a), state(b))


def test_a_checkpoint_without_its_tools_is_refused(small_scene, tmp_path):
    a = settled_world(small_scene, 10)
    dem.add_model_tools(a)
    path = str(tmp_path / "world.ckpt")
    a.save_checkpoint(path)
    try:
        dem.World.load_checkpoint(small_scene.model, path)
    except dem.Error as e:
        assert str(e)
    else:
        raise AssertionError("a checkpoint with a tool loaded into a World without one")
