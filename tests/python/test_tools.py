# Tools from Python: a spec from the model, host targets with substeps, the mean wrench, the
# per-triangle loads and the contacts as arrays.
import numpy as np
import pytest

import dem
from conftest import lower_tool, settled_world


def test_add_a_model_tool_spec_moved(small_scene):
    w = settled_world(small_scene, 1500)
    spec = small_scene.model.tools[0]
    assert spec.name == "plate" and spec.motion.kind == dem.ToolMotionSpec.Kind.Host
    spec.name = "moved"
    spec.position = [8e-3, 12e-3, 14e-3]
    tool = dem.add_tool(w, spec)
    assert dem.find_tool(w, "moved") == tool and dem.tool_count(w) == 1
    assert np.allclose(dem.tool_pose(w, tool).position, [8e-3, 12e-3, 14e-3])
    assert np.array_equal(dem.tool_pose(w, tool).orientation, [1.0, 0.0, 0.0, 0.0])
    assert dem.tool_triangle_count(w, tool) > 0 and dem.tool_mesh_report(w, tool)


def test_step_tool_to_reaches_its_target_and_reports_the_mean(small_scene):
    w = settled_world(small_scene, 3000)
    dem.add_model_tools(w)
    steps0 = w.step_count
    wrenches = lower_tool(w, 30, 40, 2.5e-4)
    assert w.step_count == steps0 + 30 * 40
    assert np.allclose(dem.tool_pose(w, 0).position[2], 12e-3 - 30 * 2.5e-4, atol=1e-12)
    fz = np.array([x["force"][2] for x in wrenches])
    assert fz[-1] > 0.0  # the bed pushes the plate up once it is in
    last = dem.tool_mean_wrench(w, 0)
    assert np.array_equal(last["force"], wrenches[-1]["force"])

    loads = dem.tool_triangle_loads(w, 0)
    n = dem.tool_triangle_count(w, 0)
    assert loads["force"].shape == (n, 3) and loads["normal"].shape == (n,)
    # the triangles' loads add up to the tool's force of the last step
    assert np.allclose(loads["force"].sum(axis=0), dem.tool_wrench(w, 0)["force"], rtol=1e-9, atol=1e-12)
    c = dem.tool_contacts(w, 0)
    assert len(c["particle"]) > 0 and c["force"].shape == (len(c["particle"]), 3)
    assert set(c["particle"]) <= set(w.particles.id)


def test_a_tool_from_a_mesh_given_in_code(small_scene):
    w = settled_world(small_scene, 10)
    spec = dem.ToolSpec()
    spec.name = "square"
    spec.vertices = np.array([[0, 0, 0], [10, 0, 0], [10, 10, 0], [0, 10, 0]], dtype=float)
    spec.triangles = np.array([[0, 1, 2], [0, 2, 3]])
    spec.scale = 1e-3
    spec.material = small_scene.model.material_index("plate")
    spec.position = [5e-3, 5e-3, 30e-3]
    tool = dem.add_tool(w, spec)
    assert dem.tool_triangle_count(w, tool) == 2
    bad = dem.ToolSpec()
    bad.vertices = spec.vertices
    bad.triangles = np.array([[0, 1, 7]])
    bad.material = spec.material
    with pytest.raises(dem.Error):
        dem.add_tool(w, bad)
