// The sweep of a plate drag (dem/studies/plate_drag.hpp): every packing in its own folder, then the
// fits of the paper's Figs. 3, 5 and 6 and phi_c.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "analysis/drag_series.hpp"
#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "dem/studies/plate_drag.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {

// A CSV cell: the number, or empty where the measure is n/a (the row's `invalid` column
// says why)
std::string cell(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

// The line through the packings whose x and y were both measured.
LineFit fitMeasured(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> fx, fy;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      fx.push_back(x[i]);
      fy.push_back(y[i]);
    }
  return fitLine(fx, fy);
}

// why a fit's zero crossing is n/a, or "" when it is a number
std::string fitInvalid(const LineFit& f) {
  if (f.n < 2) return "fewer than two packings with both values measured (" + std::to_string(f.n) + ")";
  if (f.b == 0.0) return "the fitted line is flat (every phi_0 the same, or no slope): no zero crossing";
  return "";
}

}  // namespace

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
  csv << ",phi_f_mean,phi_f_fit,phi_f_counted_fit,invalid\n";
  // phi_c from phi_f counted too, when every packing in the fit has it
  bool allCounted = !out.runs.empty();
  for (const PlateDragResult& r : out.runs) allCounted = allCounted && !r.phiFCounted.empty();
  std::vector<double> dphiCounted;
  for (std::size_t q = 0; q < out.runs.size(); ++q) {
    const PlateDragResult& r = out.runs[q];
    const std::size_t k = done[q];
    // the mean of the ranges that were measured (n/a when none was)
    double mean = 0.0;
    int measured = 0;
    for (double f : r.phiF)
      if (std::isfinite(f)) {
        mean += f;
        ++measured;
      }
    mean = measured ? mean / measured : std::nan("");
    // phi_c is fitted to the last x range, the farthest from the start: in a scaled scene the
    // pile the plate pushes ahead holds much of the first ranges' material, which the surface
    // mass balance cannot see (docs/results.md)
    const double last = r.phiF.empty() ? std::nan("") : r.phiF.back();
    phi0.push_back(r.phi0);
    dphi.push_back(last - r.phi0);
    drag.push_back(r.meanDrag);
    Z.push_back(r.Z);
    csv << k << ',' << cfg.sweep[k].muS0 << ',' << cfg.sweep[k].muR0 << ',' << cfg.sweep[k].seed
        << ',' << cell(r.phi0) << ',' << cell(r.Z) << ',' << cell(r.meanDrag) << ','
        << cell(r.sigmaOverMean) << ',' << cell(r.fmaxOverF10);
    for (double f : r.phiF) csv << ',' << cell(f);
    csv << ',' << cell(mean) << ',' << cell(last) << ',';
    if (!r.phiFCounted.empty()) csv << cell(r.phiFCounted.back());
    // the run's n/a measures with why (summary.json's *_invalid_reason); quoted, as the
    // reasons hold commas
    std::string why;
    for (const auto& [key, reason] : r.invalid) why += (why.empty() ? "" : "; ") + key + ": " + reason;
    for (char& c : why)
      if (c == '"') c = '\'';
    csv << ",\"" << why << "\"\n";
    if (allCounted) dphiCounted.push_back(r.phiFCounted.back() - r.phi0);
  }
  const LineFit fd = fitMeasured(phi0, dphi), ff = fitMeasured(phi0, drag), fz = fitMeasured(phi0, Z);
  const std::string phiCInvalid = fitInvalid(fd);
  out.phiC = phiCInvalid.empty() ? fd.zero : std::nan("");
  out.phiCErr = phiCInvalid.empty() && fd.n > 2 ? fd.sZero : std::nan("");
  out.phiCInvalid = phiCInvalid.empty() && fd.n <= 2 ? "" : phiCInvalid;
  // a line's coefficients need two packings, their errors three (null otherwise, with why)
  auto fitJson = [](const LineFit& f) {
    io::JsonWriter j;
    const double nan = std::nan("");
    j.number("a", f.n >= 2 ? f.a : nan);
    j.number("b", f.n >= 2 ? f.b : nan);
    j.number("a_err", f.n > 2 ? f.sa : nan);
    j.number("b_err", f.n > 2 ? f.sb : nan);
    j.integer("n", f.n);
    if (f.n <= 2)
      j.string("invalid_reason", f.n < 2 ? "fewer than two packings with both values measured"
                                         : "two packings: no residual, so no errors");
    return j;
  };
  io::JsonWriter j;
  std::vector<int64_t> missing(out.missing.begin(), out.missing.end());
  j.integers("missing_packings", missing);  // collectOnly: not in the fit (not finished)
  // a zero crossing, or null with why; its error needs three packings (a line through two
  // has no residual)
  auto zero = [&](const char* key, const LineFit& f) {
    const std::string why = fitInvalid(f);
    j.number(key, why.empty() ? f.zero : std::nan(""));
    if (!why.empty()) j.string((std::string(key) + "_invalid_reason").c_str(), why);
    const std::string err = std::string(key) + "_err";
    j.number(err.c_str(), why.empty() && f.n > 2 ? f.sZero : std::nan(""));
    if (!why.empty() || f.n <= 2)
      j.string((err + "_invalid_reason").c_str(),
               why.empty() ? "two packings: a line through two points has no residual to give an error" : why);
  };
  zero("phi_c", fd);
  j.object("dphi_fit", fitJson(fd));
  if (allCounted) {
    const LineFit fc = fitMeasured(phi0, dphiCounted);
    zero("phi_c_counted", fc);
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
