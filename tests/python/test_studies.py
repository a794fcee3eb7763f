# The plate-drag study from Python: its config, a run's summary as a dict, and the cost
# estimates, with the study's own refusals as dem.Error.
import json
import math

import pytest

import dem
from conftest import ROOT

TINY = ROOT / "tests/cli/tiny_plate_drag.yaml"


def test_config_of_the_small_scene():
    cfg = dem.load_plate_drag_config(str(ROOT / "configs/plate_drag_small.yaml"))
    assert cfg.drag.tool == "plate" and cfg.drag.depth > 0 and cfg.drag.speed > 0
    assert cfg.scene.bed.falling.count > 0
    cost = dem.estimate_cost(cfg.scene)
    assert cost["particles"] == cfg.scene.bed.falling.count and 0 < cost["dt"] <= cost["stable_step_limit"]


def test_a_drag_that_cannot_give_its_measures_is_refused(tmp_path):
    text = TINY.read_text().replace("depth_mm: 12", "depth_mm: 120")
    bad = tmp_path / "deep.yaml"
    bad.write_text(text.replace("../../meshes/", str(ROOT / "meshes") + "/"))
    with pytest.raises(dem.Error) as e:
        dem.load_plate_drag_config(str(bad))
    assert "deep.yaml:" in str(e.value) and "depth" in str(e.value)


def test_run_plate_drag_returns_the_summary(tmp_path):
    cfg = dem.load_plate_drag_config(str(TINY))
    s = dem.run_plate_drag(cfg, str(tmp_path / "run"), threads=1)
    summary = json.loads((tmp_path / "run/summary.json").read_text())
    assert s["particles"] == summary["particles"] > 0
    assert s["mean_drag"] is None or math.isfinite(s["mean_drag"])
    assert (s["mean_drag"] is None) == ("mean_drag_N" in s["invalid"])
    assert len(s["phi_f"]) == 3
    again = dem.run_plate_drag(cfg, str(tmp_path / "run"))
    assert again["already_finished"]
