#!/usr/bin/env python3
"""A host loop that drives a tool through a digging stroke and records its force over time.

The Python twin of tools/dem_host_example.cpp: a World from a YAML scene, its bed prepared by
the falling method, the scene's first tool driven by the host (motion kind host). Each host
call sets the tool's target pose at the end of the call, steps K DEM substeps and reads the
impulse-consistent mean force and torque over them (dem.step_tool_to). The stroke:

  penetrate   the tool's lower edge from 2 mm above the free surface to --depth-mm under it
  drag        --distance-mm along +x at that depth
  lift        back to 2 mm above the surface

all at --speed. Writes a CSV (time_s, phase, x_m, z_m, fx_N, fy_N, fz_N, tx_Nm, ty_Nm,
tz_Nm; world frame, torque about the tool's report point) and, when matplotlib is
installed and --plot is given, a plot of force and torque against time.

  PYTHONPATH=build/python python3 python/examples/host_dig.py --out dig.csv --plot dig.png
"""
import argparse
import csv
import sys

import numpy as np

import dem


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scene", default="configs/host_example.yaml",
                   help="a bed and a host-driven tool (default: %(default)s)")
    p.add_argument("--particles", type=int, default=0,
                   help="the bed's particle count instead of the scene's (0: the scene's)")
    p.add_argument("--substeps", type=int, default=20, help="DEM steps per host call")
    p.add_argument("--depth-mm", type=float, default=8.0, help="the tip's depth under the surface")
    p.add_argument("--distance-mm", type=float, default=30.0, help="the drag's length along +x")
    p.add_argument("--speed", type=float, default=0.1, help="m/s, in every phase")
    p.add_argument("--out", default="host_dig.csv", help="the CSV written")
    p.add_argument("--plot", default="", help="a PNG of force and torque over time (matplotlib)")
    return p.parse_args(argv)


def stroke(start, surface, depth, distance):
    """The stroke's corners: (phase, position at its end) after the start above the bed."""
    top = np.array([start[0], start[1], surface + 2e-3])
    down = top - [0.0, 0.0, 2e-3 + depth]
    along = down + [distance, 0.0, 0.0]
    return top, [("penetrate", down), ("drag", along), ("lift", along + [0.0, 0.0, 2e-3 + depth])]


def main(argv):
    a = parse_args(argv)
    scene = dem.load_scene(a.scene)
    if a.particles > 0:
        scene.bed.falling.count = a.particles
    world = dem.World(scene.model)
    print(f"preparing the bed: {scene.bed.falling.count} particles falling...", file=sys.stderr)
    dem.prepare_falling_bed(world, scene.bed.falling)
    world.resolve_time_step()
    dem.add_model_tools(world)
    tool = dem.ToolId(0)

    surface = dem.measure_surface(world, 8, 4)["mean"]
    top, corners = stroke(dem.tool_pose(world, tool).position, surface, 1e-3 * a.depth_mm,
                          1e-3 * a.distance_mm)
    pose = dem.tool_pose(world, tool)
    pose.position = top
    dem.set_tool_pose(world, tool, pose)  # out of the bed, at rest
    q = pose.orientation
    call = a.substeps * world.dt  # s of one host call
    rows = []
    here = top
    # the host loop: one target per call, along straight segments at the stroke's speed
    for phase, end in corners:
        calls = max(1, int(np.ceil(np.linalg.norm(end - here) / (a.speed * call))))
        for k in range(1, calls + 1):
            target = here + (end - here) * (k / calls)
            w = dem.step_tool_to(world, tool, target, q, a.substeps)
            p = dem.tool_pose(world, tool).position
            rows.append([world.time, phase, p[0], p[2], *w["force"], *w["torque"]])
        here = end
    for warning in dem.tool_warnings(world, tool):
        print(warning, file=sys.stderr)

    with open(a.out, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["time_s", "phase", "x_m", "z_m", "fx_N", "fy_N", "fz_N", "tx_Nm", "ty_Nm", "tz_Nm"])
        out.writerows(rows)
    print(f"{len(rows)} host calls of {a.substeps} substeps ({call * 1e3:.3g} ms each); wrote {a.out}")
    if a.plot:
        plot(rows, a.plot)
    return 0


def plot(rows, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot (the CSV has the data)", file=sys.stderr)
        return
    t = np.array([r[0] for r in rows])
    v = np.array([r[4:] for r in rows], dtype=float)
    fig, (ax_f, ax_t) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    for i, name in enumerate("xyz"):
        ax_f.plot(t, v[:, i], label=f"F{name}")
        ax_t.plot(t, v[:, 3 + i], label=f"T{name}")
    # the phases' boundaries
    for i in range(1, len(rows)):
        if rows[i][1] != rows[i - 1][1]:
            for ax in (ax_f, ax_t):
                ax.axvline(t[i - 1], color="grey", lw=0.5)
    ax_f.set_ylabel("force on the tool (N)")
    ax_t.set_ylabel("torque (N m)")
    ax_t.set_xlabel("time (s)")
    ax_f.legend(loc="upper left")
    ax_t.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except dem.Error as e:  # the engine's message names the file, line and key
        print(f"host_dig: {e}", file=sys.stderr)
        sys.exit(1)
