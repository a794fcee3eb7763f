#!/usr/bin/env python3
"""The accuracy study's plot: |deviation| of each measure from the reference run against the
drag's cost (its particle-steps, which the machine's load does not change; the reference's
measured speed converts them to wall time), one curve per swept setting, the noise floor as a
band.

    /usr/bin/python3 tools/plot_accuracy.py STUDY_DIR [--out PNG] [--speed RATE --speed-source TEXT]

Reads STUDY_DIR/study.csv and study.json (written by dem_accuracy_study) and writes
STUDY_DIR/accuracy.png unless --out says otherwise. Needs matplotlib (Debian's
python3-matplotlib: run it with /usr/bin/python3).
"""
import argparse
import csv
import json
import math
import os

plt = None  # matplotlib.pyplot, imported by main

MEASURES = [
    ("mean_drag_N", "<F_D>", True),
    ("sigma_drag_N", "sigma_F", True),
    ("fmax_over_f10", "F_max / F_D(yield)", True),
    ("phi_f", "phi_f (mean of the ranges)", False),
]


def num(s):
    try:
        v = float(s)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


def work(r):
    """the drag's particle-steps: its cost, free of the machine's load"""
    p, n = num(r["particles"]), num(r["steps"])
    return p * n if p and n else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study_dir", help="the study's output folder (study.csv, study.json)")
    ap.add_argument("--out", help="the picture (default STUDY_DIR/accuracy.png)")
    ap.add_argument("--speed", type=float, help="particle-steps/s for the wall-time note (default: the reference run's)")
    ap.add_argument("--speed-source", default="", help="where --speed was measured")
    a = ap.parse_args()
    # matplotlib after the command line, so that --help answers without it
    global plt
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    with open(os.path.join(a.study_dir, "study.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(a.study_dir, "study.json")) as f:
        meta = json.load(f)
    ref = next((r for r in rows if r["is_reference"] == "1"), None)
    settings = []
    for r in rows:
        if r["setting"] != "reference" and r["setting"] not in settings:
            settings.append(r["setting"])
    fig, axes = plt.subplots(2, 2, figsize=(12, 9))
    thr = meta.get("error_threshold_spreads") or 2.0
    for ax, (key, label, rel) in zip(axes.flat, MEASURES):
        spread = meta.get("noise_spread_" + key)
        refv = meta.get("reference_" + key)
        scale = 100.0 / abs(refv) if rel and refv else 1.0
        unit = "% of the reference" if rel and refv else "absolute"
        if spread is not None:
            ax.axhspan(0, spread * scale, color="0.85", label="noise spread (1 sigma, %d packings)" % meta["noise_repeats"])
            ax.axhline(thr * spread * scale, color="0.5", ls="--", lw=1, label="error threshold (%g sigma)" % thr)
        # the noise repeats themselves
        reps = [r for r in rows if r["setting"] == "reference" and r["is_reference"] != "1"]
        xs = [work(r) for r in reps]
        ys = [abs(num(r["dev_" + key]) or 0.0) * scale for r in reps]
        if reps:
            ax.plot(xs, ys, "k+", ms=9, label="other packings (reference settings)")
        for s in settings:
            pts = [r for r in rows if r["setting"] == s]
            if ref is not None:
                pts = pts + [ref]
            pts.sort(key=lambda r: work(r) or 0.0)
            x = [work(r) for r in pts]
            y = [abs(num(r["dev_" + key]) or 0.0) * scale for r in pts]
            (line,) = ax.plot(x, y, "o-", label=s)
            for r, xi, yi in zip(pts, x, y):
                if r is ref:
                    continue
                ax.annotate(r["value"], (xi, yi), textcoords="offset points", xytext=(4, 3), fontsize=7,
                            color=line.get_color())
        if ref is not None:
            ax.plot([work(ref)], [0.0], "k*", ms=12, label="reference run")
        ax.set_xscale("log")
        if spread:  # linear up to the error threshold, logarithmic beyond (rotation off is far out)
            ax.set_yscale("symlog", linthresh=thr * spread * scale)
        ax.set_ylim(bottom=0)
        ax.set_xlabel("drag cost (particle-steps)")
        ax.set_ylabel("|deviation of %s| (%s)" % (label, unit))
        ax.set_title(label)
        ax.grid(True, which="both", alpha=0.3)
    axes.flat[0].legend(fontsize=7, loc="upper left")
    speed, source = a.speed, a.speed_source
    if not speed and ref is not None and num(ref.get("particle_steps_per_cpu_s")) and num(ref.get("threads")):
        speed = num(ref["particle_steps_per_cpu_s"]) * num(ref["threads"])
        source = source or "the reference's rate per CPU-second x its %d threads" % num(ref["threads"])
    elif not speed and ref is not None:
        speed = num(ref["particle_steps_per_s"])
        source = source or "the reference's measured speed on one core"
    fig.suptitle("Accuracy against cost: %s, one setting at a time from the reference%s" % (
        meta.get("scene", ""),
        "\n(wall time = particle-steps / %.3g, %s)" % (speed, source) if speed else ""))
    fig.tight_layout()
    out = a.out or os.path.join(a.study_dir, "accuracy.png")
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main()
