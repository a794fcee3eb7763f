#!/usr/bin/env python3
"""Plots of the field analysis (engine/analysis/fields_probe.hpp) of one run: the engine
writes data, this draws it (matplotlib, numpy). Kobayakawa et al., Phys. Rev. E 98, 052907
(2018), Figs. 7-14.

    plot_fields.py FIELDS_DIR [--frame N] [--window FROM_MM TO_MM] [--out DIR]

FIELDS_DIR is the probe's folder (e.g. out/plate-drag-medium/fields). Writes into --out
(default FIELDS_DIR):
  section_xz_NNNN.png  vertical section through the plate centre: |v|/V, gamma_dot,
                       phi_local, Delta_phi (colour maps with colour bars, axes in mm, the
                       plate drawn); frame N (default: the last)
  section_xy_NNNN.png  the same in the horizontal section at mid plate depth
  spacetime.png        x against X along the centreline: |v|/V, gamma_dot, Delta_phi, with
                       the plate's leading face
  window_profile.png   Delta_phi (and |v|/V, gamma_dot) against x - X averaged over the X
                       window (the paper's Fig. 14), the band and flow region marked
and prints the shear band of shear_band.json.
"""
import argparse
import json
import os

# matplotlib and numpy, imported by main
np = plt = Rectangle = None


def read(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def section_plot(d, meta, frames, tag, index, out):
    data = read(os.path.join(d, "%s_%04d.csv" % (tag, index)))
    nx = int(meta["nx"])
    n1 = int(meta["nz_xz" if tag == "xz" else "ny_xy"])
    second = "z_m" if tag == "xz" else "y_m"
    x = data["x_m"].reshape(n1, nx) * 1e3
    y = data[second].reshape(n1, nx) * 1e3
    fr = frames[frames["index"] == index][0]
    panels = [("speed_over_V", "|v|/V", "viridis", None),
              ("gamma_dot_per_s", r"$\dot\gamma$ (1/s)", "magma", None),
              ("phi_local", r"$\phi_{local}$", "cividis", None),
              ("delta_phi", r"$\Delta\phi$", "RdBu_r", "sym")]
    fig, axes = plt.subplots(2, 2, figsize=(12, 6.5), constrained_layout=True)
    for ax, (col, label, cmap, norm) in zip(axes.flat, panels):
        v = data[col].reshape(n1, nx)
        inside = data["inside_tool"].reshape(n1, nx) > 0 if "inside_tool" in data.dtype.names else None
        v = np.ma.masked_invalid(v)
        if inside is not None:
            v = np.ma.masked_where(inside, v)
        kw = {}
        if norm == "sym":
            m = np.nanmax(np.abs(v.compressed())) if v.count() else 1.0
            kw = dict(vmin=-m, vmax=m)
        im = ax.pcolormesh(x, y, v, cmap=cmap, shading="nearest", **kw)
        fig.colorbar(im, ax=ax, label=label)
        lo = (fr["plate_x_lo_m"] * 1e3, (fr["plate_z_lo_m"] if tag == "xz" else fr["plate_y_lo_m"]) * 1e3)
        w = (fr["plate_x_hi_m"] - fr["plate_x_lo_m"]) * 1e3
        h = ((fr["plate_z_hi_m"] - fr["plate_z_lo_m"]) if tag == "xz"
             else (fr["plate_y_hi_m"] - fr["plate_y_lo_m"])) * 1e3
        if w > 0:
            ax.add_patch(Rectangle(lo, w, h, facecolor="0.6", edgecolor="k", lw=1))
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("z (mm)" if tag == "xz" else "y (mm)")
        ax.set_aspect("equal")
        ax.set_xlim(x.min(), x.max())
        ax.set_ylim(y.min(), y.max())
    where = ("y = %.1f mm" % (meta["line_y_m"] * 1e3)) if tag == "xz" else ("z = %.1f mm" % (meta["line_z_m"] * 1e3))
    fig.suptitle("%s section %s, X = %.1f mm, t = %.3f s" % (tag, where, fr["X_m"] * 1e3, fr["t_s"]))
    path = os.path.join(out, "section_%s_%04d.png" % (tag, index))
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def spacetime_plot(d, meta, out):
    c = read(os.path.join(d, "centreline.csv"))
    nx = int(meta["nx"])
    ns = len(c) // nx
    c = c[: ns * nx]
    x = c["x_m"].reshape(ns, nx) * 1e3
    X = c["X_m"].reshape(ns, nx) * 1e3
    front = (c["x_m"] - c["xi_m"]).reshape(ns, nx)[:, 0] * 1e3
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8), constrained_layout=True, sharey=True)
    for ax, (col, label, cmap) in zip(axes, [("speed_over_V", "|v|/V", "viridis"),
                                             ("gamma_dot_per_s", r"$\dot\gamma$ (1/s)", "magma"),
                                             ("delta_phi", r"$\Delta\phi$", "RdBu_r")]):
        v = np.ma.masked_invalid(c[col].reshape(ns, nx))
        kw = {}
        if col == "delta_phi":
            m = np.nanpercentile(np.abs(v.compressed()), 99) if v.count() else 1.0
            kw = dict(vmin=-m, vmax=m)
        im = ax.pcolormesh(x, X, v, cmap=cmap, shading="nearest", **kw)
        ax.plot(front, X[:, 0], "w--", lw=1, label="plate face")
        fig.colorbar(im, ax=ax, label=label)
        ax.set_xlabel("x (mm)")
    axes[0].set_ylabel("X (mm)")
    axes[0].legend(loc="upper left", fontsize=8)
    fig.suptitle("centreline at y = %.1f mm, z = %.1f mm (mid plate depth)"
                 % (meta["line_y_m"] * 1e3, meta["line_z_m"] * 1e3))
    path = os.path.join(out, "spacetime.png")
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def window_profile(d, meta, window):
    """xi and the window means: from window_profile.csv, or from centreline.csv for a window
    given on the command line (bins of the grid spacing, like the probe)."""
    if window is None and os.path.exists(os.path.join(d, "window_profile.csv")):
        w = read(os.path.join(d, "window_profile.csv"))
        return w["xi_m"], {k: w[k] for k in ("speed_over_V", "gamma_dot_per_s", "delta_phi", "phi_local")}
    c = read(os.path.join(d, "centreline.csv"))
    lo, hi = window if window is not None else meta["window_m"]
    if window is not None:
        lo, hi = lo * 1e-3, hi * 1e-3
    sel = (c["X_m"] >= lo) & (c["X_m"] <= hi)
    h = meta["spacing_m"]
    k = np.round(c["xi_m"][sel] / h).astype(int)
    ks = np.unique(k)
    prof = {}
    for col in ("speed_over_V", "gamma_dot_per_s", "delta_phi", "phi_local"):
        v = c[col][sel]
        prof[col] = np.array([np.nanmean(v[k == b]) if np.isfinite(v[k == b]).any() else np.nan for b in ks])
    return ks * h, prof


def window_plot(d, meta, window, out):
    xi, p = window_profile(d, meta, window)
    if len(xi) == 0:
        return None
    band = {}
    if os.path.exists(os.path.join(d, "shear_band.json")):
        band = json.load(open(os.path.join(d, "shear_band.json")))
    fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    ax.plot(xi * 1e3, p["delta_phi"], "k-", label=r"$\Delta\phi$")
    ax.axhline(0.0, color="0.7", lw=0.8)
    ax.set_xlabel("x - X (mm, from the plate face)")
    ax.set_ylabel(r"$\Delta\phi$")
    ax2 = ax.twinx()
    ax2.plot(xi * 1e3, p["speed_over_V"], "C0-", lw=1, label="|v|/V")
    g = p["gamma_dot_per_s"]
    gmax = np.nanmax(g) if np.isfinite(g).any() else 1.0
    gmax = gmax if gmax > 0 else 1.0
    ax2.plot(xi * 1e3, g / gmax, "C3-", lw=1, label=r"$\dot\gamma/\dot\gamma_{max}$")
    ax2.set_ylabel(r"|v|/V, $\dot\gamma/\dot\gamma_{max}$")
    ax2.set_ylim(0, 1.1)
    if band.get("band_found"):
        ax.axvspan(band["band_left_m"] * 1e3, band["band_right_m"] * 1e3, color="C3", alpha=0.12,
                   label="band FWHM")
    if band.get("flow_extent_m", 0) > 0:
        ax.axvline(band["flow_extent_m"] * 1e3, color="C0", ls="--", lw=1, label="flow region end")
    ax.set_xlim(max(xi.min() * 1e3, -10), xi.max() * 1e3)
    lo, hi = (window if window is not None else [v * 1e3 for v in meta["window_m"]])
    ax.set_title("centreline averaged over X = %.0f-%.0f mm" % (lo, hi))
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="lower right")
    path = os.path.join(out, "window_profile.png")
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", metavar="FIELDS_DIR", help="the field probe's folder")
    ap.add_argument("--frame", type=int, default=-1, help="the sections' frame (default: the last)")
    ap.add_argument("--window", type=float, nargs=2, metavar=("FROM_MM", "TO_MM"),
                    help="the X window of the averaged profile")
    ap.add_argument("--out", help="the pictures' folder (default FIELDS_DIR)")
    a = ap.parse_args()
    # matplotlib after the command line, so that --help answers without it
    global np, plt, Rectangle
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.patches import Rectangle
    out = a.out or a.dir
    os.makedirs(out, exist_ok=True)
    meta = json.load(open(os.path.join(a.dir, "fields.json")))
    frames = np.atleast_1d(read(os.path.join(a.dir, "frames.csv")))
    index = int(frames["index"][a.frame])
    made = [section_plot(a.dir, meta, frames, t, index, out) for t in ("xz", "xy")]
    made.append(spacetime_plot(a.dir, meta, out))
    made.append(window_plot(a.dir, meta, a.window, out))
    for m in made:
        if m:
            print("wrote", m)
    bj = os.path.join(a.dir, "shear_band.json")
    if os.path.exists(bj):
        b = json.load(open(bj))
        d50 = b.get("d50_m", meta["d50_m"])
        if b.get("band_found"):
            print("shear band (window average): peak at x - X = %.1f mm, FWHM %.1f mm = %.1f D50, "
                  "phi_local in band %.3f, flow region to %.1f mm"
                  % (b["band_position_m"] * 1e3, b["band_fwhm_m"] * 1e3, b["band_fwhm_m"] / d50,
                     b["phi_band"], b["flow_extent_m"] * 1e3))
        else:
            print("no shear band in the window-averaged profile (flow region to %.1f mm)"
                  % (b["flow_extent_m"] * 1e3))
        print("per sample: %d of %d with a band, position %.1f +- %.1f mm, FWHM %.1f +- %.1f mm"
              % (b["samples_with_band"], b["samples_in_window"], b["sample_band_position_mean_m"] * 1e3,
                 b["sample_band_position_std_m"] * 1e3, b["sample_band_fwhm_mean_m"] * 1e3,
                 b["sample_band_fwhm_std_m"] * 1e3))


if __name__ == "__main__":
    main()
