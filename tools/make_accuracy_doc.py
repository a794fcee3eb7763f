#!/usr/bin/env python3
"""docs/accuracy.md from the accuracy study's outputs (dem_accuracy_study).

    /usr/bin/python3 tools/make_accuracy_doc.py [--study OUT_DIR] --data docs/accuracy_data/small \
        --out docs/accuracy.md

--study copies study.csv, study.json and accuracy.png from a study's output folder into --data
first (the commit-ready copy); the page is then written from --data alone, so it can be
regenerated from the repository. Every number on the page comes from those files.
"""
import argparse
import csv
import json
import math
import os
import shlex
import shutil

MEASURES = [
    ("mean_drag_N", "<F_D>", True),
    ("sigma_drag_N", "sigma_F", True),
    ("fmax_over_f10", "F_max/F_D(yield)", True),
    ("phi_f", "phi_f", False),
]
SETTING_WORDS = {
    "dt_fraction": "time step (fraction of the contact time t_c)",
    "kn": "normal stiffness k_n, N/m (k_t scaled with it)",
    "size_scale": "particle size (diameters x this, count / this^3)",
    "skin_fraction": "Verlet skin (fraction of the smallest diameter)",
    "effects_off": "optional effect switched off",
    "pair_results": "precision of the pair results (through the reference bed)",
}


BLOCKS = {
    # plate_drag_estimate.cpp: the block the estimate of a point was timed on (study.csv
    # calibration_block; points estimated before it had a name used the moving lattice)
    "moving_fcc": "a lattice of particles moving at the drag speed, without the plate, walls or "
                  "gravity, which has fewer lasting contacts than a bed and ran faster than a real "
                  "drag (for the medium scene 2.2e7-2.8e7 particle-steps/s on 2 threads, where "
                  "its drag ran at 1.0e7-1.6e7)",
    "rest_layers": "a bed at rest of about the scene's size (square layers in lasting contact "
                   "between four walls; no plate, gravity or rebuilds), which ran 1.0-1.7 times "
                   "as fast as real drags beside it (bench/estimate_check.sh)",
}


def block_of(row):
    return row.get("calibration_block") or "moving_fcc"


def block_words(rows):
    names = sorted(set(block_of(r) for r in rows))
    if len(names) == 1:
        return BLOCKS.get(names[0], names[0])
    return "; ".join("%s (%d points)" % (BLOCKS.get(n, n), sum(1 for r in rows if block_of(r) == n))
                     for n in names)


def builds_words(rows):
    """Which builds ran the points and prepared their beds (summary.json engine_version)."""
    ran = [r.get("engine_version") or "" for r in rows]
    beds = [r.get("bed_engine_version") or "" for r in rows]
    known = sorted(set(v for v in ran + beds if v and v != "not recorded"))
    unknown = sum(1 for v in ran if not v)
    if not known:
        return ("not recorded (the points ran before results recorded their build); results of "
                "different builds differ by round-off, which a drag amplifies like a new packing")
    words = "%d build%s (%s) ran the points and prepared their beds" % (
        len(known), "" if len(known) == 1 else "s", ", ".join("`%s`" % v for v in known))
    if unknown:
        words += "; %d point%s ran before builds were recorded" % (unknown, "" if unknown == 1 else "s")
    return words


def num(s):
    try:
        v = float(s)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


def g(v, digits=3):
    return "n/a" if v is None else ("%." + str(digits) + "g") % v


def label(r):
    s, v = r["setting"], r["value"]
    if s == "dt_fraction":
        return "dt = %s t_c" % v
    if s == "kn":
        return "k_n = %s N/m" % v
    if s == "size_scale":
        return "particles %sx the reference diameter" % v
    if s == "skin_fraction":
        return "skin = %s d_min" % v
    if s == "effects_off":
        return "%s off" % v
    return "packing seed %s" % v


def work(r):
    p, n = num(r["particles"]), num(r["steps"])
    return p * n if p and n else None


def cost_words(f, wall):
    """f: the drag's particle-steps over the reference's; wall: the same for measured wall time"""
    w = " (measured wall time %.2gx)" % wall if wall else ""
    if f is None:
        return "at an unknown cost"
    if f >= 1.05:
        return "costs %.2gx the reference's work%s" % (f, w)
    if f <= 0.95:
        return "saves %.2gx of the reference's work%s" % (1.0 / f, w)
    return "does the reference's work%s" % w


def shift_words(r, thr):
    if all(num(r["dev_" + key]) is not None and abs(num(r["dev_" + key])) < 1e-12 for key, _, _ in MEASURES):
        return "gives the reference run's forces to the last digit (the setting changes the cost only)"
    rel = num(r["rel_dev_mean_drag_N"])
    z = num(r["z_mean_drag_N"])
    s = "moves <F_D> by %+.1f%% (%s noise spreads)" % (100 * rel, g(z, 2)) if rel is not None else "moves <F_D> by an unknown amount"
    if z is not None:
        s += ", %s" % ("less than the packing noise" if z <= 1 else
                       "within the error threshold" if z <= thr else "beyond the packing noise")
    over = []
    for key, name, _ in MEASURES:
        zk = num(r["z_" + key])
        if zk is not None and zk > thr:
            over.append("%s (%s spreads)" % (name, g(zk, 2)))
    if over:
        s += "; above the noise floor: " + ", ".join(over)
    else:
        s += "; every measure within the noise floor"
    return s


def skin_bed_words(r, ref):
    """The skin changes the cost, never the physics (pair_forces.hpp: what is summed and in
    which order does not depend on the list), so a skin point run by the reference's build
    reproduces it bit for bit. When its bed differs from the reference's, say so: its
    deviations are then a new packing's, not the skin's."""
    if num(r["phi0"]) is None or num(ref["phi0"]) is None or num(r["phi0"]) == num(ref["phi0"]):
        return ""
    rb, fb = r.get("bed_engine_version") or "", ref.get("bed_engine_version") or ""
    known = rb and fb and "not recorded" not in (rb, fb)
    if known and rb == fb:
        why = ("both were prepared by build `%s`, so the skin changed the bed: a defect to look "
               "into" % rb)
    elif known:
        why = "they were prepared by different builds (`%s` and the reference's `%s`)" % (rb, fb)
    else:
        why = ("most likely they were prepared by different builds, which were not recorded then "
               "(with one build a skin point reproduces the reference to the last digit: "
               "tests/study/accuracy_study_test.cpp)")
    return ("The skin changes no physics, yet this point's bed differs from the reference's "
            "(phi_0 %s against %s): %s. Its deviations are those of a new packing, not of the skin."
            % (g(num(r["phi0"]), 5), g(num(ref["phi0"]), 5), why))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--study", help="a study's output folder to copy into --data first")
    ap.add_argument("--data", required=True, help="the study's commit-ready copy the page is written from")
    ap.add_argument("--out", required=True, help="the page (docs/accuracy.md)")
    ap.add_argument("--how-run", default="one core per point, at most two points at a time, on a 2-core "
                    "machine shared with other jobs that kept its load well above two",
                    help="how the points ran, for the wall-time caveat")
    ap.add_argument("--speed", type=float,
                    help="particle-steps/s that turns work into wall time (default: the reference run's)")
    ap.add_argument("--speed-source", default="",
                    help="where --speed was measured (the command), printed beside it")
    ap.add_argument("--run-command", default="nice -n 5 build/tools/dem_accuracy_study %s --jobs 2 --threads 1",
                    help="the study's command line for the Reproducing section (%%s: the study file)")
    ap.add_argument("--builds-note", default="",
                    help="a sentence after the Builds line (e.g. which builds compute the same)")
    a = ap.parse_args()
    # the options beyond --study/--data/--out, repeated in the Reproducing section's command
    a.doc_options = "".join(" --%s %s" % (k.replace("_", "-"), shlex.quote(str(v))) for k, v in
                            (("how_run", a.how_run if a.how_run != ap.get_default("how_run") else None),
                             ("speed", a.speed), ("speed_source", a.speed_source or None),
                             ("run_command", a.run_command if a.run_command != ap.get_default("run_command") else None),
                             ("builds_note", a.builds_note or None))
                            if v is not None)
    if a.study:
        os.makedirs(a.data, exist_ok=True)
        for f in ("study.csv", "study.json", "accuracy.png"):
            if os.path.exists(os.path.join(a.study, f)):
                shutil.copyfile(os.path.join(a.study, f), os.path.join(a.data, f))
    with open(os.path.join(a.data, "study.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(a.data, "study.json")) as f:
        meta = json.load(f)
    ref = next((r for r in rows if r["is_reference"] == "1"), None)
    small = meta.get("scene") == "plate-drag-small"
    # the speed that turns work into wall time: --speed, else the reference's CPU-time rate
    # times its threads (what it runs at on cores of its own), else its wall-clock rate (a
    # study.csv written before dem_accuracy_study recorded CPU time has no such column)
    if not a.speed and ref is not None and num(ref.get("particle_steps_per_cpu_s")) and num(ref.get("threads")):
        a.speed = num(ref["particle_steps_per_cpu_s"]) * num(ref["threads"])
        a.speed_source = ("the reference run's particle-steps per CPU-second times its %d threads: the time it "
                          "was stopped or waiting for a core does not count" % num(ref["threads"]))
    thr = meta.get("error_threshold_spreads", 2.0)
    n = meta.get("noise_repeats", 0)
    rel_data = os.path.relpath(a.data, os.path.dirname(os.path.abspath(a.out)) or ".")
    ref_drag = num(ref["drag_wall_s"]) if ref else None
    ref_steps = num(ref["steps"]) if ref else None
    ref_work = work(ref) if ref else None
    kn_pts = [r for r in rows if r["setting"] == "kn" and num(r["max_overlap_over_d"]) is not None]
    soft = ""
    if kn_pts:
        r = min(kn_pts, key=lambda r: num(r["kn_N_per_m"]))
        soft = ("; at the softest k_n studied, %s N/m, the largest overlap during the drag is %s d"
                % (r["value"], g(num(r["max_overlap_over_d"]))))

    L = []
    missing_points = str(meta.get("missing") or "").split()
    L.append("# Accuracy against cost: the plate-drag settings%s%s" % (
        "" if small else " (%s)" % meta.get("scene"),
        ", in progress: %d of %d points" % (len(rows), len(rows) + len(missing_points)) if missing_points else ""))
    L.append("")
    L.append("Generated by `tools/make_accuracy_doc.py` from the outputs of `dem_accuracy_study` kept in "
             "`%s/`; do not edit by hand. The study: from a reference scene, one numerical "
             "setting at a time is changed, and each point's cost and its deviation from the reference run "
             "are measured; a deviation is called an error only when it exceeds the spread of repeats with "
             "other random packings." % rel_data)
    L.append("")
    L.append("## What was run")
    L.append("")
    L.append("- Scene: `%s` (%s), study file `%s`." % (meta.get("scene_file"), meta.get("scene"), meta.get("study_file")))
    L.append("- Reference settings: dt = %s t_c, k_n = %s N/m, D50 = %s mm, skin = %s d_min, rotation %s, rolling %s, "
             "pair results %s. What the precision of the pair results costs and moves is measured on its own, "
             "single against double through one bed, in [precision.md](precision.md)."
             % (g(meta.get("reference_dt_fraction")), g(meta.get("reference_kn_N_per_m")),
                g(1e3 * meta.get("reference_d50_m", 0)), g(meta.get("reference_skin_fraction")),
                "on" if meta.get("reference_rotation") else "off", "on" if meta.get("reference_rolling") else "off",
                meta.get("reference_pair_results", "not recorded in study.json")))
    win = meta.get("steady_window_m", [None, None])
    L.append("- Every point drags the plate %s mm (steady window %s-%s mm, initial yield 0-%s mm, phi_f over "
             "the x ranges %s mm behind the start) and runs without the field probe; the windows are the same for "
             "every point, so the points compare with each other, not with docs/results.md's longer drag."
             % (g(1e3 * meta["drag_distance_m"]), g(1e3 * win[0]), g(1e3 * win[1]), g(1e3 * meta["yield_distance_m"]),
                ", ".join("%s-%s" % (g(1e3 * x), g(1e3 * y)) for x, y in zip(meta["phi_f_ranges_m"][0::2], meta["phi_f_ranges_m"][1::2]))))
    seeds = [int(x) for x in meta.get("noise_seeds", [])]
    ran = sorted(int(r["seed"]) for r in rows if r["setting"] == "reference")
    left = [x for x in seeds if x not in ran]
    seed_words = ", ".join(str(x) for x in ran) + ("; seed%s %s not finished" % (
        "" if len(left) == 1 else "s", ", ".join(str(x) for x in left)) if left else "")
    L.append("- Noise floor: the reference settings repeated with %d bed seeds (%s); the spread is the sample "
             "standard deviation (n - 1) of each measure over them. A point's deviation is its value minus the "
             "reference run's (the first seed); it is called an error when it exceeds %s spreads (the "
             "difference of two independent packings alone has a spread of sqrt(2) spreads, so a one-spread "
             "threshold would call about half of the pure-noise differences errors)."
             % (n, seed_words, g(thr)))
    L.append("- The time-step and k_n points %s. The particle-size, skin and effect points prepare their "
             "own bed with the reference seed, so their deviations include the packing noise that the changed "
             "setting brings into the bed."
             % ("drag through the reference run's prepared bed (`PlateDragOptions::bedDir`): the bed is the "
                "same packing, only the drag's setting changes. A bed settled at the reference k_n carries that "
                "k_n's overlaps; after loading, the drag's own time step is applied and the plate rests for the "
                "scene's relax_time before it moves, which lets the overlaps settle to the new k_n%s"
                % soft if meta.get("reuse_bed") else
                "prepare their own bed like the others (reuse_bed: false)"))
    L.append("- Particle size: diameters scaled in the same container, the count divided by the scale cubed so "
             "the bed keeps its depth; the plate's depth and the container stay the same in mm, so the bed is "
             "that many more (or fewer) diameters deep.")
    L.append("- The largest stable step is the largest two-digit fraction of t_c that the engine accepts "
             "(its stability limit is %s t_c: `World::setTimeStep` refuses more)." % g(meta.get("largest_stable_dt_fraction")))
    L.append("- Cost: the drag's work, particles x steps, which the machine's load does not change; "
             "%s turns it into wall time. The measured wall times (%s) are listed too, but they move with the "
             "load by more than most settings move the work: compare them only roughly. The skin changes the cost per step, not the steps: its effect is "
             "in the measured particle-steps/s, within that load noise. `wall_s` adds the bed preparation where "
             "the point prepared one; `drag_wall_s` is the drag alone."
             % ("a speed of %s particle-steps/s (%s)" % (g(a.speed), a.speed_source) if a.speed
                else "the reference run's measured speed", a.how_run))
    L.append("- Maximum overlap: sampled every 50 steps during the drag over particle pairs, walls and the "
             "plate, divided by the mean diameter. Peak memory: the resident high-water mark (VmHWM) of the "
             "process that ran the point.")
    L.append("- Builds: %s.%s" % (builds_words(rows), " " + a.builds_note if a.builds_note else ""))
    kept = [r["point"] for r in rows if r.get("source") == "kept"]
    if kept:
        L.append("- Kept rows: %d point%s (%s) come from this table as an earlier collect kept it, their "
                 "folders being gone; their settings, cost and measures are as measured then, and their "
                 "deviations are computed again against this reference run and noise floor "
                 "(`dem_accuracy_study --collect --keep`). A kept point that dragged through the reference "
                 "bed is kept only if that bed is this reference run's." % (
                     len(kept), "" if len(kept) == 1 else "s", ", ".join(kept)))
    refused = [x for x in str(meta.get("refused_kept") or "").split("; ") if x]
    if meta.get("missing"):
        L.append("- **Not finished**: %d of %d points, %s (the study resumes them when run again)%s."
                 % (len(missing_points), len(missing_points) + len(rows), ", ".join(missing_points),
                    "; kept rows refused: " + "; ".join(refused) if refused else ""))
    L.append("")

    L.append("## Reading")
    L.append("")
    if ref is not None:
        L.append("Reference run: <F_D> = %s N, sigma_F = %s N, F_max/F_D(yield) = %s, phi_f = %s, "
                 "%s particles, %s drag steps in %s s (%s particle-steps/s), peak memory %s MB, maximum overlap %s d."
                 % (g(num(ref["mean_drag_N"]), 4), g(num(ref["sigma_drag_N"])), g(num(ref["fmax_over_f10"])),
                    g(num(ref["phi_f"])), ref["particles"], ref["steps"], g(ref_drag), g(num(ref["particle_steps_per_s"])),
                    g((num(ref["peak_memory_bytes"]) or 0) / 1e6), g(num(ref["max_overlap_over_d"]))))
        if a.speed:
            L.append("")
            L.append("Wall time from work on this page uses %s particle-steps/s (%s), not the reference "
                     "run's own rate above." % (g(a.speed), a.speed_source))
        L.append("")
        spreads = []
        for key, name, rel in MEASURES:
            s = meta.get("noise_spread_" + key)
            rv = meta.get("reference_" + key)
            if s is None:
                spreads.append("%s: not measured" % name)
            elif rel and rv:
                spreads.append("%s %s (%.1f%%)" % (name, g(s), 100 * s / abs(rv)))
            else:
                spreads.append("%s %s" % (name, g(s)))
        L.append("Packing noise (%d packings, one spread): %s." % (n, "; ".join(spreads)))
        L.append("")
        # a reference run outside every other packing's range in a measure: deviations in it
        # from the reference measure the reference run as much as the setting
        others = [r for r in rows if r["setting"] == "reference" and r is not ref]
        paired = [r for r in rows if r["setting"] in ("dt_fraction", "kn") and r.get("bed_reused") == "1"]
        for key, name, rel in MEASURES:
            vals = [num(r[key]) for r in others if num(r[key]) is not None]
            rv = num(ref[key])
            spread = meta.get("noise_spread_" + key)
            if len(vals) < 2 or rv is None or not spread or min(vals) <= rv <= max(vals):
                continue
            mean = sum(vals) / len(vals)
            # outside the others' range by chance is likely with few packings (2 of 3 with
            # three); 1.5 spreads from their mean is not
            if abs(rv - mean) <= 1.5 * spread:
                continue
            side = "above" if rv > max(vals) else "below"
            other = "below" if side == "above" else "above"
            toward = lambda d: d is not None and d != 0 and (d < 0) == (side == "above")
            devs = [num(r["dev_" + key]) for r in paired]
            same = sum(1 for d in devs if toward(d))
            text = ("The reference run's %s, %s, lies %s every other packing's (%s to %s), %.1f "
                    "noise spreads from their mean: a deviation in it from the reference measures the "
                    "reference run as much as the setting."
                    % (name, g(rv), side, g(min(vals)), g(max(vals)), abs(rv - mean) / spread))
            dts = sorted((r for r in paired if r["setting"] == "dt_fraction"), key=lambda r: num(r["value"]))
            if len(devs) >= 3 and same >= 0.75 * len(devs):
                finest = ""
                if dts and toward(num(dts[0]["dev_" + key])):
                    finest = " (the finest time step, dt = %s t_c, among them)" % dts[0]["value"]
                text += (" %d of the %d time-step and k_n points, which drag through the reference "
                         "run's own bed, come out %s it%s: a paired run through the same bed does not "
                         "remove this measure's scatter, so read its errors with that in mind."
                         % (same, len(devs), other, finest))
            elif devs:
                text += (" Of the %d time-step and k_n points, which drag through its bed, %d come out "
                         "%s it." % (len(devs), same, other))
            L.append(text)
            L.append("")
    for setting in ["dt_fraction", "kn", "size_scale", "skin_fraction", "effects_off"]:
        pts = [r for r in rows if r["setting"] == setting]
        if not pts:
            continue
        pts.sort(key=lambda r: num(r["value"]) if num(r["value"]) is not None else 0)
        L.append("**%s**" % (SETTING_WORDS[setting][0].upper() + SETTING_WORDS[setting][1:]))
        L.append("")
        for r in pts:
            f = work(r) / ref_work if ref_work and work(r) else None
            wall = num(r["drag_wall_s"]) / ref_drag if ref_drag and num(r["drag_wall_s"]) else None
            steps = num(r["steps"]) / ref_steps if ref_steps and num(r["steps"]) else None
            extra = " (%.2gx the reference's steps, %s particles)" % (steps, r["particles"]) if steps else ""
            L.append("- %s%s %s and %s." % (label(r), extra, cost_words(f, wall), shift_words(r, thr)))
            if setting == "skin_fraction" and ref is not None:
                note = skin_bed_words(r, ref)
                if note:
                    L.append("  %s" % note)
        what = "time step" if setting == "dt_fraction" else "k_n"
        cheaper = [r for r in pts if ref_work and work(r) and work(r) < ref_work]
        ok = [r for r in cheaper if r["error"] == "0"]
        if setting in ("dt_fraction", "kn") and ok:
            cheapest = min(ok, key=lambda r: work(r))
            L.append("- The cheapest %s with every measure within the error threshold: %s, which %s." % (
                what, label(cheapest), cost_words(work(cheapest) / ref_work, None)))
        elif setting in ("dt_fraction", "kn") and cheaper:
            L.append("- No %s cheaper than the reference keeps every measure within the error threshold." % what)
        L.append("")
    # A point whose setting is within 5% of the reference's and drags the reference's own bed
    # measures, in effect, how far one bed's drag diverges from a tiny change (a 4% time step,
    # say): a measure it moves by more than the threshold has more chaotic divergence than the
    # packings spread, and that measure's "errors" at the other shared-bed points are not
    # resolved by this noise floor.
    probes = []
    if ref is not None:
        for r in rows:
            if r["setting"] not in ("dt_fraction", "kn") or r.get("bed_reused") != "1":
                continue
            col = "dt_fraction" if r["setting"] == "dt_fraction" else "kn_N_per_m"
            v, rv = num(r[col]), num(ref[col])
            if v and rv and abs(v / rv - 1) <= 0.05:
                probes.append(r)
    for r in probes:
        col = "dt_fraction" if r["setting"] == "dt_fraction" else "kn_N_per_m"
        moved = [(name, num(r["z_" + key])) for key, name, _ in MEASURES
                 if num(r["z_" + key]) is not None and num(r["z_" + key]) > thr]
        change = "%+.0f%%" % (100 * (num(r[col]) / num(ref[col]) - 1))
        if moved:
            L.append("**Chaotic divergence**: %s changes its setting by only %s from the reference's, on the "
                     "reference's own bed, yet moves %s. For %s the divergence of one bed's drag under a tiny "
                     "change is at least the spread of %d packings, so this noise floor underestimates their "
                     "noise: their deviations at the other time-step and k_n points mean something only where "
                     "they clearly exceed this point's%s."
                     % (label(r), change,
                        ", ".join("%s by %s spreads" % (nm, g(z, 2)) for nm, z in moved),
                        " and ".join(nm for nm, _ in moved), n,
                        "; <F_D>'s verdicts are not affected" if all(nm != "<F_D>" for nm, _ in moved) else ""))
        else:
            L.append("**Chaotic divergence**: %s changes its setting by only %s from the reference's, on the "
                     "reference's own bed, and moves every measure by less than the threshold: the packing "
                     "spread covers one bed's divergence under a small change." % (label(r), change))
        L.append("")
    ratios = [num(r["wall_over_estimate"]) for r in rows if num(r["wall_over_estimate"])]
    if ratios:
        L.append("**The cost estimate** (`dem_plate_drag` prints the same one; `point.json` of each point) "
                 "against the measured wall time: measured / estimated between %s and %s over the %d points. "
                 "On this shared machine the load changed by several times between a point's estimate and "
                 "its run, so the ratio mixes the estimator's error with the load; the back-to-back check "
                 "is `bench/estimate_check.sh --study` (the unit test's tiny study, run with nothing "
                 "else busy). The estimate counts the bed's preparation at its longest (settle plus the full "
                 "relax limit), and calibrates its speed on %s." % (g(min(ratios), 2), g(max(ratios), 2),
                                                                   len(ratios), block_words(rows)))
        L.append("")
    ov = [(num(r["max_overlap_over_d"]), r) for r in rows if num(r["max_overlap_over_d"]) is not None]
    if ov:
        hi = max(ov, key=lambda t: t[0])
        L.append("**Overlap**: the largest overlap of any point is %s d (%s); at the reference it is %s d."
                 % (g(hi[0]), label(hi[1]), g(num(ref["max_overlap_over_d"])) if ref else "n/a"))
        L.append("")

    L.append("## All points")
    L.append("")
    L.append("| point | bed | particles | work / reference | drag wall (s) | total wall (s) | measured / estimate | particle-steps/s | "
             "peak memory (MB) | max overlap / d | <F_D> (N) | dev <F_D> | sigma_F dev | F_max/F_D dev | phi_f dev | error |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")

    def dev(r, key, rel):
        d = num(r["rel_dev_" + key]) if rel else num(r["dev_" + key])
        z = num(r["z_" + key])
        if d is None:
            return "n/a"
        return ("%+.1f%%" % (100 * d) if rel else "%+.4f" % d) + (" (%s)" % g(z, 2) if z is not None else "")

    for r in rows:
        L.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["point"] + (" (kept)" if r.get("source") == "kept" else ""), "reference" if r["bed_reused"] == "1" else "own", r["particles"],
            g(work(r) / ref_work if ref_work and work(r) else None, 2), g(num(r["drag_wall_s"])),
            g(num(r["wall_s"])), g(num(r["wall_over_estimate"]), 2), g(num(r["particle_steps_per_s"])),
            g((num(r["peak_memory_bytes"]) or 0) / 1e6), g(num(r["max_overlap_over_d"])), g(num(r["mean_drag_N"]), 4),
            dev(r, "mean_drag_N", True), dev(r, "sigma_drag_N", True), dev(r, "fmax_over_f10", True),
            dev(r, "phi_f", False), {"1": "**yes**", "0": "no"}.get(r["error"], "(noise)")))
    L.append("")
    L.append("Deviations are from the reference run, in percent (phi_f: absolute), with the number of noise "
             "spreads in brackets.%s" % (" (kept): the row as an earlier collect kept it, its deviations "
                                         "computed again." if kept else ""))
    L.append("")
    if os.path.exists(os.path.join(a.data, "accuracy.png")):
        L.append("![accuracy against cost](%s/accuracy.png)" % rel_data)
        L.append("")
    L.append("## Caveats")
    L.append("")
    if small:
        L.append("- phi_f in the small scene is not trustworthy as a physical number (docs/results.md: the pile "
                 "the plate pushes reaches the container's end wall); its deviations still say how much a setting "
                 "moves it.")
    L.append("- With only %d packings the spread itself is uncertain: the relative standard error of a sample "
             "standard deviation from n values is about 1/sqrt(2 (n - 1)), here %.0f%%; a deviation near the "
             "threshold is not decisive." % (n, 100 / math.sqrt(2 * (n - 1)))
             if n and n > 1 else "- Fewer than two noise repeats finished: no deviation can be called an error.")
    L.append("- The time-step and k_n points share the reference bed, so their deviations are the setting's "
             "effect on one packing plus the chaotic divergence of the drag; the size, skin and effect points "
             "also carry a new packing.")
    L.append("")
    L.append("## Reproducing%s" % (", and the medium scene" if small else ""))
    L.append("")
    L.append("```sh")
    L.append(a.run_command % meta.get("study_file"))
    if kept:
        L.append("build/tools/dem_accuracy_study %s --out <its output folder> --collect --keep %s/study.csv"
                 % (meta.get("study_file"), "docs/" + rel_data))
    L.append("/usr/bin/python3 tools/make_accuracy_doc.py --study <its output folder> --data %s --out %s%s"
             % ("docs/" + rel_data, "docs/" + os.path.basename(a.out), a.doc_options))
    L.append("```")
    L.append("")
    if small:
        L.append("The same study on the medium scene is `configs/accuracy_medium.yaml`, in "
                 "[accuracy_medium.md](accuracy_medium.md) (every point drags 60 mm). Its 20 points are at most "
                 "4.8e11 particle-steps (`--list`), about 13 hours of this machine's two cores, so it runs over "
                 "several sessions: the study resumes its unfinished points from their checkpoints, and Ctrl-C "
                 "stops it with them.")
        L.append("")
    with open(a.out, "w") as f:
        f.write("\n".join(L))
    print("wrote", a.out)


if __name__ == "__main__":
    main()
