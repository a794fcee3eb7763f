// The sweep of a plate drag (dem/studies/plate_drag.hpp): every packing in its own folder, then the
// fits of the paper's Figs. 3, 5 and 6 and phi_c.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "analysis/drag_series.hpp"
#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "dem/studies/plate_drag.hpp"

namespace dem {

namespace fs = std::filesystem;

Result<SweepResult> runPlateDragSweep(const PlateDragConfig& cfg, const PlateDragOptions& opt) {
  SweepResult out;
  if (cfg.sweep.empty()) return Error{cfg.file + ": sweep.packings: the scene lists no packings to sweep"};
  const std::string dir = opt.outDir.empty() ? cfg.scene.output.directory : opt.outDir;
  std::vector<std::size_t> order;
  for (int k : opt.packings) {
    if (k < 0 || std::size_t(k) >= cfg.sweep.size())
      return Error{cfg.file + ": sweep.packings: packing " + std::to_string(k) +
                   " was asked for, but the scene lists packings 0 to " +
                   std::to_string(cfg.sweep.size() - 1)};
    order.push_back(std::size_t(k));
  }
  const bool partial = !order.empty();
  if (!partial)
    for (std::size_t k = 0; k < cfg.sweep.size(); ++k) order.push_back(k);
  std::vector<std::size_t> done;  // the packings in the fit
  for (std::size_t k : order) {
    PlateDragOptions o = opt;
    o.outDir = (fs::path(dir) / ("packing_" + std::to_string(k))).string();
    if (opt.collectOnly && !fs::exists(fs::path(o.outDir) / "summary.json")) {
      out.missing.push_back(int(k));
      continue;
    }
    done.push_back(k);
    if (!opt.quiet)
      std::fprintf(stderr, "dem: packing %zu of %zu (mu_s0 %g, mu_r0 %g)\n", k + 1,
                   cfg.sweep.size(), cfg.sweep[k].muS0, cfg.sweep[k].muR0);
    auto r = runPlateDrag(cfg, o, &cfg.sweep[k]);
    if (!r) return r.error();
    out.runs.push_back(*r);
    if (r->interrupted) {
      out.interrupted = true;
      return out;
    }
  }
  if (partial) return out;  // the fit needs every packing: the full sweep writes it
  // Figs. 3, 5, 6: phi_f - phi_0, <F_D> and Z against phi_0, with their fitted lines
  std::vector<double> phi0, dphi, drag, Z;
  std::ostringstream csv;
  csv.precision(10);
  csv << "packing,mu_s0,mu_r0,seed,phi0,Z,mean_drag_N,sigma_over_mean,fmax_over_f10";
  for (std::size_t k = 0; k < cfg.drag.phiRanges.size(); ++k) csv << ",phi_f_" << k;
  csv << ",phi_f_mean,phi_f_fit,phi_f_counted_fit\n";
  // phi_c from phi_f counted too, when every packing in the fit has it
  bool allCounted = !out.runs.empty();
  for (const PlateDragResult& r : out.runs) allCounted = allCounted && !r.phiFCounted.empty();
  std::vector<double> dphiCounted;
  for (std::size_t q = 0; q < out.runs.size(); ++q) {
    const PlateDragResult& r = out.runs[q];
    const std::size_t k = done[q];
    double mean = 0.0;
    for (double f : r.phiF) mean += f;
    mean /= std::max<std::size_t>(1, r.phiF.size());
    // phi_c is fitted to the last x range, the farthest from the start: in a scaled scene the
    // pile the plate pushes ahead holds much of the first ranges' material, which the surface
    // mass balance cannot see (docs/results.md)
    const double last = r.phiF.empty() ? 0.0 : r.phiF.back();
    phi0.push_back(r.phi0);
    dphi.push_back(last - r.phi0);
    drag.push_back(r.meanDrag);
    Z.push_back(r.Z);
    csv << k << ',' << cfg.sweep[k].muS0 << ',' << cfg.sweep[k].muR0 << ',' << cfg.sweep[k].seed
        << ',' << r.phi0 << ',' << r.Z << ',' << r.meanDrag << ',' << r.sigmaOverMean << ','
        << r.fmaxOverF10;
    for (double f : r.phiF) csv << ',' << f;
    csv << ',' << mean << ',' << last << ',';
    if (!r.phiFCounted.empty()) csv << r.phiFCounted.back();
    csv << '\n';
    if (allCounted) dphiCounted.push_back(r.phiFCounted.back() - r.phi0);
  }
  const LineFit fd = fitLine(phi0, dphi), ff = fitLine(phi0, drag), fz = fitLine(phi0, Z);
  out.phiC = fd.zero;
  out.phiCErr = fd.sZero;
  auto fitJson = [](const LineFit& f) {
    io::JsonWriter j;
    j.number("a", f.a);
    j.number("b", f.b);
    j.number("a_err", f.sa);
    j.number("b_err", f.sb);
    j.integer("n", f.n);
    return j;
  };
  io::JsonWriter j;
  std::vector<int64_t> missing(out.missing.begin(), out.missing.end());
  j.integers("missing_packings", missing);  // collectOnly: not in the fit (not finished)
  j.number("phi_c", fd.zero);
  j.number("phi_c_err", fd.sZero);
  j.object("dphi_fit", fitJson(fd));
  if (allCounted) {
    const LineFit fc = fitLine(phi0, dphiCounted);
    j.number("phi_c_counted", fc.zero);
    j.number("phi_c_counted_err", fc.sZero);
    j.object("dphi_counted_fit", fitJson(fc));
  }
  j.object("drag_fit", fitJson(ff));
  j.object("Z_fit", fitJson(fz));
  std::error_code mk;
  fs::create_directories(dir, mk);  // a collect before any packing ran
  if (Status s = io::writeFileAtomic((fs::path(dir) / "sweep.csv").string(), csv.str()); !s) return s.error();
  if (Status s = io::writeFileAtomic((fs::path(dir) / "sweep_fit.json").string(), j.text()); !s) return s.error();
  return out;
}

}  // namespace dem
