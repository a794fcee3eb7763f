#!/usr/bin/env python3
"""Plots of the plate-drag outputs (matplotlib). The engine writes data; this draws it.

    plot_plate_drag.py run RUN_DIR      drag.png (F_D against X, inset: first 10 mm or the
                                        scene's yield distance) and surface.png (profile
                                        before and after)
    plot_plate_drag.py sweep SWEEP_DIR  Figs. 3, 5, 6 of Kobayakawa et al. (2018) from sweep.csv
"""
import argparse
import csv
import json
import os

plt = None  # matplotlib.pyplot, imported by main


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(row for row in f if not row.startswith("#")))
    # an empty cell (a column some rows lack, e.g. phi_f_counted_fit of older runs, or a
    # measure that is n/a) is NaN; a column of text (sweep.csv's invalid) stays text
    def num(v):
        if v in ("", None):
            return float("nan")
        try:
            return float(v)
        except ValueError:
            return v
    return {k: [num(r[k]) for r in rows] for k in rows[0]} if rows else {}


def fmt(v, f):
    """A summary's measure as printed: the number, or n/a where it is null (its reason is
    beside it in summary.json)."""
    return f % v if v is not None else "n/a"


def val(v):
    """A summary's measure for a plot: NaN where it is null (matplotlib leaves it out)."""
    return v if v is not None else float("nan")


def plot_run(d):
    s = read_csv(os.path.join(d, "drag.csv"))
    summ = json.load(open(os.path.join(d, "summary.json")))
    X = [x * 1e3 for x in s["X_m"]]
    F = s["Fx_N"]
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(X, F, lw=0.8, color="k")
    a, b = summ["steady_window_m"]
    ax.axvspan(a * 1e3, b * 1e3, color="tab:blue", alpha=0.12, label="steady window")
    ax.axhline(val(summ["mean_drag_N"]), color="tab:blue", lw=1,
               label="<F_D> = %s N" % fmt(summ["mean_drag_N"], "%.3g"))
    ax.set_xlabel("X (mm)")
    ax.set_ylabel("F_D (N)")
    ax.set_title("phi_0 = %s, Z = %s" % (fmt(summ["phi0"], "%.3f"), fmt(summ["Z"], "%.2f")))
    ax.legend(loc="lower right", fontsize=8)
    y = summ.get("yield_distance_m", 0.010) * 1e3
    ins = ax.inset_axes([0.08, 0.55, 0.35, 0.38])
    k = [i for i, x in enumerate(X) if x <= y * 1.05]
    ins.plot([X[i] for i in k], [F[i] for i in k], color="k", lw=0.8, marker=".", ms=3)
    ins.axhline(val(summ["fmax_N"]), color="tab:red", lw=0.8)
    ins.set_title("first %.3g mm: F_max/F_D = %s" % (y, fmt(summ["fmax_over_f10"], "%.2f")), fontsize=7)
    ins.tick_params(labelsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "drag.png"), dpi=120)
    plt.close(fig)

    p0 = read_csv(os.path.join(d, "surface_before.csv"))
    p1 = read_csv(os.path.join(d, "surface_after.csv"))
    fig, ax = plt.subplots(figsize=(7, 3))
    ax.plot([x * 1e3 for x in p0["x_m"]], [h * 1e3 for h in p0["h_m"]], label="before")
    ax.plot([x * 1e3 for x in p1["x_m"]], [h * 1e3 for h in p1["h_m"]], label="after")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("surface height (mm)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "surface.png"), dpi=120)
    plt.close(fig)


def plot_sweep(d):
    s = read_csv(os.path.join(d, "sweep.csv"))
    fit = json.load(open(os.path.join(d, "sweep_fit.json")))
    phi0 = s["phi0"]
    dphi = [f - p for f, p in zip(s["phi_f_fit"], phi0)]  # the range phi_c is fitted to
    lo, hi = min(phi0), max(phi0)
    xs = [lo - 0.005, hi + 0.005]

    fig, ax = plt.subplots(figsize=(5, 4))  # Fig. 3
    ax.plot(phi0, dphi, "o")
    ax.plot(xs, [val(fit["dphi_fit"]["a"]) + val(fit["dphi_fit"]["b"]) * x for x in xs], "--")
    ax.axhline(0, color="gray", lw=0.5)
    ax.axvline(val(fit["phi_c"]), color="tab:red", lw=0.8)
    ax.set_xlabel("phi_0")
    ax.set_ylabel("phi_f - phi_0")
    ax.set_title("phi_c = %s +- %s" % (fmt(fit["phi_c"], "%.4f"), fmt(fit["phi_c_err"], "%.4f")))
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig3_phi_f.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5, 4))  # Fig. 5
    ax.plot(phi0, s["mean_drag_N"], "o", label="<F_D>")
    ax.plot(xs, [val(fit["drag_fit"]["a"]) + val(fit["drag_fit"]["b"]) * x for x in xs], "--")
    ax.set_xlabel("phi_0")
    ax.set_ylabel("<F_D> (N)")
    ax2 = ax.twinx()
    ax2.plot(phi0, s["Z"], "s", color="tab:orange", label="Z")
    ax2.set_ylabel("Z")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig5_drag_Z.png"), dpi=120)
    plt.close(fig)

    fig, axs = plt.subplots(1, 2, figsize=(8, 3.5))  # Fig. 6
    x = [p - val(fit["phi_c"]) for p in phi0]
    axs[0].plot(x, s["sigma_over_mean"], "o")
    axs[0].set_xlabel("phi_0 - phi_c")
    axs[0].set_ylabel("sigma_F / <F_D>")
    axs[1].plot(x, s["fmax_over_f10"], "o")
    axs[1].axhline(1, color="gray", lw=0.5)
    axs[1].set_xlabel("phi_0 - phi_c")
    axs[1].set_ylabel("F_max / F_D(10 mm)")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig6_yield.png"), dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=("run", "sweep"), help="one run's plots or a sweep's figures")
    ap.add_argument("dir", help="the run's or the sweep's output folder")
    a = ap.parse_args()
    # matplotlib after the command line, so that --help answers without it
    global plt
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    (plot_run if a.what == "run" else plot_sweep)(a.dir)


if __name__ == "__main__":
    main()
