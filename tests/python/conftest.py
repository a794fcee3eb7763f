# Shared by the Python tests: where the repository and the test scene are, and the host
# sequence that reference_host.cpp runs in C++ (test_same_as_cpp.py compares the two).
import os
import pathlib

import pytest

import dem

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = pathlib.Path(__file__).resolve().parent / "data"
SMALL_BED = DATA / "small_bed.yaml"


@pytest.fixture(scope="session")
def small_scene():
    return dem.load_scene(str(SMALL_BED))


def settled_world(scene, settle_steps):
    """The small bed inserted by its seed and left to fall: steps 1-3 of reference_host.cpp."""
    world = dem.World(scene.model)
    dem.insert_random_particles(world, scene.bed.falling)
    world.resolve_time_step()
    world.step(settle_steps)
    return world


def lower_tool(world, calls, substeps, dz):
    """Step 4 of reference_host.cpp: tool 0 lowered dz per call; the mean wrench of each."""
    tool = dem.ToolId(0)
    start = dem.tool_pose(world, tool).position
    wrenches = []
    for k in range(1, calls + 1):
        target = start - [0.0, 0.0, dz * k]
        wrenches.append(dem.step_tool_to(world, tool, target, (1.0, 0.0, 0.0, 0.0), substeps))
    return wrenches


def reference_exe():
    exe = os.environ.get("DEM_PYTHON_REFERENCE")
    if not exe or not os.path.exists(exe):
        pytest.skip("DEM_PYTHON_REFERENCE (the C++ reference host) is not set: run through ctest")
    return exe
