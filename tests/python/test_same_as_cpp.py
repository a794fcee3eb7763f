# The Python-driven World gives the same doubles as a C++ host on the same scene: the tool's
# mean wrench of every call and the final particle state, bit for bit (reference_host.cpp
# makes the same calls; both print or hold exact doubles).
import subprocess

import numpy as np

import dem
from conftest import SMALL_BED, lower_tool, reference_exe, settled_world

SETTLE, CALLS, SUBSTEPS, DZ = 3000, 30, 40, 2.5e-4


def run_cpp():
    out = subprocess.run([reference_exe(), str(SMALL_BED), str(SETTLE), str(CALLS), str(SUBSTEPS),
                          repr(DZ)], check=True, capture_output=True, text=True).stdout
    wrenches, particles, clock = [], [], None
    for line in out.splitlines():
        f = line.split()
        if f[0] == "wrench":
            wrenches.append([float.fromhex(v) for v in f[1:]])
        elif f[0] == "particle":
            particles.append([float(int(f[1]))] + [float.fromhex(v) for v in f[2:]])
        elif f[0] == "time":
            clock = (float.fromhex(f[1]), int(f[3]))
    return np.array(wrenches), np.array(particles), clock


def test_drag_force_and_positions_are_bit_identical_to_cpp(small_scene):
    cpp_wrench, cpp_particles, cpp_clock = run_cpp()

    world = settled_world(small_scene, SETTLE)
    dem.add_model_tools(world)
    py = lower_tool(world, CALLS, SUBSTEPS, DZ)
    py_wrench = np.array([np.concatenate([w["force"], w["torque"]]) for w in py])
    p = world.particles
    py_particles = np.column_stack([p.id.astype(float), p.x, p.y, p.z, p.vx, p.vy, p.vz])

    # the plate reached the bed: the comparison is of real contact forces
    assert np.abs(cpp_wrench[:, 2]).max() > 0.0
    assert np.array_equal(py_wrench, cpp_wrench)
    assert np.array_equal(py_particles, cpp_particles)
    assert (world.time, world.step_count) == cpp_clock
