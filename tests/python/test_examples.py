# The examples in python/examples run, each on a shortened stroke, and write what they say.
import csv
import os
import subprocess
import sys

import numpy as np

from conftest import ROOT


def test_host_dig_drives_the_tool_through_its_stroke(tmp_path):
    out, png = tmp_path / "dig.csv", tmp_path / "dig.png"
    subprocess.run([sys.executable, str(ROOT / "python/examples/host_dig.py"), "--particles", "600",
                    "--depth-mm", "3", "--distance-mm", "6", "--speed", "0.2",
                    "--out", str(out), "--plot", str(png)],
                   cwd=ROOT, check=True, capture_output=True, text=True, env=dict(os.environ))
    rows = list(csv.DictReader(open(out)))
    phases = [r["phase"] for r in rows]
    assert phases[0] == "penetrate" and phases[-1] == "lift" and "drag" in phases
    f = np.array([[float(r[k]) for k in ("fx_N", "fy_N", "fz_N")] for r in rows])
    assert np.isfinite(f).all()
    # the plate is in the bed while it penetrates and drags: the grains push it up and back
    for phase in ("penetrate", "drag"):
        inside = np.array([p == phase for p in phases])
        assert np.abs(f[inside]).max() > 0.0, phase
    assert f[np.array([p == "penetrate" for p in phases]), 2].max() > 0.0
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return
    assert png.stat().st_size > 0
