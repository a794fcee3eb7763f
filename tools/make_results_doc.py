#!/usr/bin/env python3
"""Writes docs/results.md from the plate-drag outputs: the scaled scenes' numbers beside the
paper's (Kobayakawa et al. 2018, brief section 5). Every number in the page comes from a
summary.json or sweep file that dem_plate_drag wrote; the text says which.

    make_results_doc.py [--small-run DIR] [--small-sweep DIR] [--medium-sweep DIR] [--out docs/results.md]
"""
import argparse
import csv
import json
import os
import shutil


def load_json(p):
    with open(p) as f:
        return json.load(f)


def num(fmt, v):
    """A measure as the page prints it: the number, or n/a where summary.json has it null
    (its reason beside it) or a CSV cell is empty."""
    return fmt % float(v) if v not in (None, "") else "n/a"


def rows(p):
    with open(p, newline="") as f:
        return list(csv.DictReader(f))


def run_section(name, d, figdir):
    s = load_json(os.path.join(d, "summary.json"))
    out = ["## %s: one drag (`%s`)" % (name, d), ""]
    out.append("| quantity | this scene | paper |")
    out.append("|---|---|---|")
    out.append("| particles | %d | 33,312,117 (largest run) |" % s["particles"])
    out.append("| phi_0 | %s | 0.586-0.638 |" % num("%.4f", s["phi0"]))
    out.append("| Z | %s | rises with phi_0 |" % num("%.2f", s["Z"]))
    out.append("| <F_D> (N) | %s | (depends on scale) |" % num("%.4g", s["mean_drag_N"]))
    out.append("| sigma_F/<F_D> | %s | jumps for phi_0 - phi_c > 0.03 |" % num("%.3f", s["sigma_over_mean"]))
    out.append("| F_max/F_D(yield) | %s | 1 below phi_c, > 1 above |" % num("%.3f", s["fmax_over_f10"]))
    out.append("| phi_f (three x ranges) | %s | compaction below phi_c, dilation above |"
               % ", ".join(num("%.4f", v) for v in s["phi_f"]))
    out.append("| wall time (s) | %.0f | 10 days on 1296 cores |" % s["wall_time_s"])
    out.append("| particle-steps/s (drag) | %s | about 1.1e5 per core |" % num("%.3g", s["particle_steps_per_s"]))
    out.append("")
    for png in ("drag.png", "surface.png"):
        if os.path.exists(os.path.join(d, png)):
            dst = "%s_%s" % (name.lower().replace(" ", "_"), png)
            shutil.copy(os.path.join(d, png), os.path.join(figdir, dst))
            out.append("![%s](figures/%s)" % (png, dst))
    out.append("")
    return out


def sweep_section(name, d, figdir):
    fit = load_json(os.path.join(d, "sweep_fit.json"))
    r = rows(os.path.join(d, "sweep.csv"))
    out = ["## %s: packing sweep (`%s`)" % (name, d), ""]
    direct = {x["packing"]: behind_plate(os.path.join(d, "packing_%s" % x["packing"])) for x in r}
    has_direct = all(v is not None for v in direct.values())
    head = "| mu_s0 | mu_r0 | phi_0 | Z | <F_D> (N) | sigma/<F_D> | F_max/F_D(yield) | phi_f - phi_0 (last range) |"
    # phi_f_counted: the balance with each section's particle volume counted (newer runs)
    counted = lambda x: x.get("phi_f_counted_fit") or ""
    has_counted = any(counted(x) for x in r)
    if has_counted:
        head += " phi_f counted - phi_0 |"
    if has_direct:
        head += " phi_local - phi_0 behind the plate (ranges 1, 2, 3) | Delta_phi there (last range) |"
    out.append(head)
    out.append("|---" * (head.count("|") - 1) + "|")
    for x in r:
        dphi = (float(x["phi_f_fit"]) - float(x["phi0"])) if x["phi_f_fit"] and x["phi0"] else None
        line = "| %s | %s | %s | %s | %s | %s | %s | %s |" % (
            x["mu_s0"], x["mu_r0"], num("%.4f", x["phi0"]), num("%.2f", x["Z"]),
            num("%.4g", x["mean_drag_N"]), num("%.3f", x["sigma_over_mean"]),
            num("%.3f", x["fmax_over_f10"]), num("%+.4f", dphi))
        if has_counted:
            line += (" %+.4f |" % (float(counted(x)) - float(x["phi0"]))) if counted(x) else " (not counted) |"
        if has_direct:
            ph, dp, n = direct[x["packing"]]
            line += " %s | %+.4f |" % (", ".join("%+.4f" % (v - float(x["phi0"])) for v in ph),
                                       dp[-1])
        out.append(line)
    out.append("")
    if fit.get("missing_packings"):
        out.append("- Packings %s of the scene's sweep had not finished when this page was made; "
                   "the fits use the %d that had (`dem_plate_drag --collect`)." % (
                       ", ".join(str(k) for k in fit["missing_packings"]), len(r)))
    # the packings with both measured (an n/a cell is empty)
    both = [x for x in r if x["phi0"] and x["mean_drag_N"]] or r[:1]
    phi = [float(x["phi0"] or "nan") for x in both]
    drag = [float(x["mean_drag_N"] or "nan") for x in both]
    lo, hi = min(range(len(phi)), key=lambda i: phi[i]), max(range(len(phi)), key=lambda i: phi[i])
    rise_phi = (phi[hi] - phi[lo]) / phi[lo] * 100
    rise_drag = (drag[hi] - drag[lo]) / drag[lo] * 100 if drag[lo] else float("nan")
    err = ("+- " + num("%.4f", fit["phi_c_err"])) if fit["dphi_fit"]["n"] > 2 else "(two beds: no error estimate)"
    out.append("- phi_c (zero crossing of the fit of phi_f - phi_0 against phi_0): **%s %s** "
               "(paper DEM 0.593 +- 0.001, experiments 0.603)." % (num("%.4f", fit["phi_c"]), err))
    if fit.get("phi_c_invalid_reason"):
        out.append("  phi_c is n/a: %s." % fit["phi_c_invalid_reason"])
    if "phi_c_counted" in fit:
        out.append("- phi_c from phi_f counted (the same balance with each section's particle "
                   "volume counted before and after, `phi_f_counted`): **%s %s**." % (
                       num("%.4f", fit["phi_c_counted"]), ("+- " + num("%.4f", fit["phi_c_counted_err"]))
                       if fit["dphi_counted_fit"]["n"] > 2 else "(two beds: no error estimate)"))
    elif has_counted:
        out.append("- phi_f counted (`phi_f_counted`: the balance with each section's particle "
                   "volume counted before and after) exists only for the packings run since it "
                   "was added; phi_c is not fitted to it until every packing has it.")
    out.append("- <F_D> against phi_0: slope %.3g N per unit phi_0; from the loosest to the densest "
               "bed phi_0 rises %.1f%% and <F_D> %.1f%% (paper: 9%% and 49%%)." % (
                   fit["drag_fit"]["b"], rise_phi, rise_drag))
    out.append("- Z against phi_0: slope %.3g (paper: Z rises with phi_0)." % fit["Z_fit"]["b"])
    if has_direct and len(r) >= 2:
        # the direct phi_f - phi_0: phi_local after the drag in the swept layer behind the
        # plate, minus the bed's phi_0, per phi_f range; its zero crossing is phi_c
        phi = [float(x["phi0"]) for x in r]
        nr = len(direct[r[0]["packing"]][0])
        out.append("- phi_c from the packing measured directly behind the plate (`behind_plate` "
                   "in tools/make_results_doc.py: phi_local, R = 4 D50 with exact lens volumes, "
                   "after the drag in the swept layer of the vertical section through the plate "
                   "centre, minus the bed's phi_0), the zero crossing of its fit against phi_0 "
                   "in each phi_f range:")
        for i in range(nr):
            dd = [direct[x["packing"]][0][i] - float(x["phi0"]) for x in r]
            a, b, z, sz = line_fit(phi, dd)
            signs = ("changes sign across the sweep" if min(dd) < 0.0 < max(dd)
                     else "does not change sign")
            out.append("  - range %d: **%.4f %s** (slope %.3g; phi_local - phi_0 from %+.4f to "
                       "%+.4f, %s)" % (
                           i + 1, z, "+- %.4f" % sz if len(r) > 2 else "(two beds: no error)",
                           b, min(dd), max(dd), signs))
    out.append("")
    for png in ("fig3_phi_f.png", "fig5_drag_Z.png", "fig6_yield.png"):
        if os.path.exists(os.path.join(d, png)):
            dst = "%s_%s" % (name.lower().replace(" ", "_"), png)
            shutil.copy(os.path.join(d, png), os.path.join(figdir, dst))
            out.append("![%s](figures/%s)" % (png, dst))
    out.append("")
    return out


def behind_plate(run_dir):
    """phi_local and Delta_phi (R = 4 D50, exact lens volumes) in the layer the plate swept,
    read from the last frame of the vertical section through the plate centre: points whose
    sphere lies inside the layer between the tip's level and the surface after the drag
    (surface_after.csv, the plate's lane), behind the plate's last position, averaged in each
    phi_f x range. A direct measure of the swept material's packing, for comparison with the
    surface mass balance (phi_f), which fails where the pile ahead of the plate carries the
    swept material. Returns (phi_local means, delta_phi means) or None without field data."""
    f = os.path.join(run_dir, "fields")
    if not os.path.exists(os.path.join(f, "fields.json")):
        return None
    meta = load_json(os.path.join(f, "fields.json"))
    summ = load_json(os.path.join(run_dir, "summary.json"))
    frames = rows(os.path.join(f, "frames.csv"))
    last = int(frames[-1]["index"])
    plate_lo = float(frames[-1]["plate_x_lo_m"])
    sec = rows(os.path.join(f, "xz_%04d.csv" % last))
    surf = rows(os.path.join(run_dir, "surface_after.csv"))
    sx = [float(r["x_m"]) for r in surf]
    sh = [float(r["h_m"]) for r in surf]
    R = meta["phi_radius_m"]
    tip = meta["plate_tip_z_m"]
    x0 = float(frames[0]["plate_x_lo_m"])
    rng = summ["phi_f_ranges_m"]
    ranges = [(rng[2 * i], rng[2 * i + 1]) for i in range(len(rng) // 2)]
    phi = [[] for _ in ranges]
    dphi = [[] for _ in ranges]
    for r in sec:
        x, z = float(r["x_m"]), float(r["z_m"])
        if x > plate_lo - R or int(float(r["inside_tool"])):
            continue
        k = min(range(len(sx)), key=lambda i: abs(sx[i] - x))
        if not (tip + R <= z <= sh[k] - R):
            continue
        for i, (a, b) in enumerate(ranges):
            if a <= x - x0 <= b:
                phi[i].append(float(r["phi_local"]))
                dphi[i].append(float(r["delta_phi"]))
    mean = lambda v: sum(v) / len(v) if v else float("nan")
    return [mean(v) for v in phi], [mean(v) for v in dphi], [len(v) for v in phi]


def line_fit(x, y):
    """Least-squares y = a + b x with standard errors, and the zero crossing -a/b with its
    error from the fit's covariance."""
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((v - mx) ** 2 for v in x)
    b = sum((x[i] - mx) * (y[i] - my) for i in range(n)) / sxx
    a = my - b * mx
    if n <= 2:
        return a, b, -a / b, float("nan")
    s2 = sum((y[i] - a - b * x[i]) ** 2 for i in range(n)) / (n - 2)
    va, vb, cab = s2 * (1.0 / n + mx * mx / sxx), s2 / sxx, -mx * s2 / sxx
    z = -a / b
    vz = (va + z * z * vb + 2 * z * cab) / (b * b)
    return a, b, z, vz ** 0.5


def fields_section(name, d, figdir):
    """The loosest and densest finished beds of a sweep: the shear band, the flow region,
    Delta_phi ahead of and behind the plate, and their figures, beside the paper's Figs. 7-14."""
    r = [x for x in rows(os.path.join(d, "sweep.csv"))]
    runs = []
    for x in r:
        rd = os.path.join(d, "packing_%s" % x["packing"])
        if os.path.exists(os.path.join(rd, "fields", "shear_band.json")):
            runs.append((float(x["phi0"]), x["packing"], rd))
    if len(runs) < 2:
        return []
    runs.sort()
    out = ["## %s: fields of the loosest and densest beds (Figs. 7-14)" % name, ""]
    out.append("Coarse-grained fields from the probe of `docs/fields.md` (Gaussian kernel of "
               "width 1 D50, phi_local in spheres of R = 4 D50 with exact lens volumes), window "
               "average over the steady window; `tools/plot_fields.py` drew the figures.")
    out.append("")
    out.append("| | loosest bed | densest bed | paper (loose / dense) |")
    out.append("|---|---|---|---|")
    S = [load_json(os.path.join(rd, "summary.json")) for _, _, rd in (runs[0], runs[-1])]
    d50 = load_json(os.path.join(runs[0][2], "fields", "fields.json"))["d50_m"]
    fmt_mm = lambda v: "%.1f mm" % (v * 1e3) if isinstance(v, (int, float)) and v == v else "none"
    out.append("| phi_0 | %.4f | %.4f | phi_0 - phi_c = -0.007 / +0.045 |" % (S[0]["phi0"], S[1]["phi0"]))
    out.append("| shear band in the window average | %s | %s | none / clear, from the tip to the surface |" % (
        "yes" if S[0]["shear_band_found"] else "no", "yes" if S[1]["shear_band_found"] else "no"))
    band = lambda k, key: S[k][key] if S[k]["shear_band_found"] else None
    out.append("| band peak, x - X | %s | %s | - / 54 mm (68 D50) |" % (
        fmt_mm(band(0, "shear_band_position_m")), fmt_mm(band(1, "shear_band_position_m"))))
    out.append("| band FWHM | %s | %s (%.1f D50) | - / about 10 mm (about 10 D50) |" % (
        fmt_mm(band(0, "shear_band_fwhm_m")), fmt_mm(band(1, "shear_band_fwhm_m")),
        S[1]["shear_band_fwhm_d50"]))
    out.append("| phi_local in the band | %s | %.3f | - / 0.580-0.590 |" % (
        "%.3f" % S[0]["shear_band_phi_local"] if S[0]["shear_band_found"] else "-",
        S[1]["shear_band_phi_local"]))
    out.append("| flow region, x - X | 0-%s | 0-%s | 0-70 mm / 0-68 mm |" % (
        fmt_mm(S[0]["flow_region_extent_m"]), fmt_mm(S[1]["flow_region_extent_m"])))
    for k, (phi0, pk, rd) in enumerate((runs[0], runs[-1])):
        wp = rows(os.path.join(rd, "fields", "window_profile.csv"))
        ext = S[k]["flow_region_extent_m"]
        ahead = [float(w["delta_phi"]) for w in wp if 0.25 * ext <= float(w["xi_m"]) <= ext]
        front = [float(w["delta_phi"]) for w in wp if ext < float(w["xi_m"]) <= 2.5 * ext]
        S[k]["_ahead"] = sum(ahead) / len(ahead) if ahead else float("nan")
        S[k]["_front"] = sum(front) / len(front) if front else float("nan")
    out.append("| Delta_phi in the flow region (x - X from 1/4 of it to its end) | %+.4f | %+.4f | compaction / dilation |" % (
        S[0]["_ahead"], S[1]["_ahead"]))
    out.append("| Delta_phi beyond it (to 2.5x its extent) | %+.4f | %+.4f | compacted front 70-180 mm / - |" % (
        S[0]["_front"], S[1]["_front"]))
    out.append("")
    for label, (phi0, pk, rd) in (("loosest", runs[0]), ("densest", runs[-1])):
        f = os.path.join(rd, "fields")
        for png in ("spacetime.png", "window_profile.png"):
            if os.path.exists(os.path.join(f, png)):
                dst = "%s_%s_%s" % (name.lower().replace(" ", "_"), label, png)
                shutil.copy(os.path.join(f, png), os.path.join(figdir, dst))
                out.append("![%s bed (phi_0 %.3f): %s](figures/%s)" % (label, phi0, png, dst))
        secs = sorted(p for p in os.listdir(f) if p.startswith("section_xz_") and p.endswith(".png"))
        if secs:
            dst = "%s_%s_%s" % (name.lower().replace(" ", "_"), label, "section_xz.png")
            shutil.copy(os.path.join(f, secs[-1]), os.path.join(figdir, dst))
            out.append("![%s bed: vertical section, last frame](figures/%s)" % (label, dst))
        out.append("")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--small-run", metavar="DIR", help="the small scene's drag (its output folder)")
    ap.add_argument("--small-sweep", metavar="DIR", help="the small scene's sweep (its output folder)")
    ap.add_argument("--medium-run", metavar="DIR", help="the medium scene's drag")
    ap.add_argument("--medium-sweep", metavar="DIR", help="the medium scene's sweep (with its fields)")
    ap.add_argument("--notes", help="a markdown file with the honest reading, appended")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "docs", "results.md"),
                    help="the page (default docs/results.md)")
    a = ap.parse_args()
    figdir = os.path.join(os.path.dirname(a.out), "figures")
    os.makedirs(figdir, exist_ok=True)
    out = ["# Plate-drag results against Kobayakawa et al. (2018)", "",
           "Generated by `tools/make_results_doc.py` from the outputs of `dem_plate_drag` kept in "
           "`docs/results_data/`; do not edit by hand. The paper's numbers are from "
           "`../shared/reference/plate-drag-study.md` section 5.",
           ""]
    if a.small_run:
        out += run_section("Small scene", a.small_run, figdir)
    if a.small_sweep:
        out += sweep_section("Small scene", a.small_sweep, figdir)
    if a.medium_run:
        out += run_section("Medium scene", a.medium_run, figdir)
    if a.medium_sweep:
        out += sweep_section("Medium scene", a.medium_sweep, figdir)
        out += fields_section("Medium scene", a.medium_sweep, figdir)
    if a.notes and os.path.exists(a.notes):
        out += open(a.notes).read().splitlines()
    with open(a.out, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
