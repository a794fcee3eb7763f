// dem_plate_drag: the plate-drag benchmark of Kobayakawa et al. (2018) from a YAML scene.
//
//   dem_plate_drag SCENE.yaml [--out DIR] [--sweep] [--estimate] [--threads N]
//                  [--overwrite] [--no-resume] [--no-plots] [--quiet] [--accuracy STUDY.csv]
//                  [--packings K,L,...] [--wall-limit SECONDS] [--collect] [--bed DIR]
//                  [--warnings-as-errors]
//
// A scene whose drag cannot give its measures (a tip below the floor, a window without
// samples: study/plate_drag_checks.hpp) is refused before anything runs, naming the key;
// one that is merely unusual (a fast drag) is run with a warning, which
// --warnings-as-errors refuses instead. A measure that could not be computed is printed
// "n/a (reason)", as summary.json has it null with its reason.
//
// Prints the scene's cost estimate and where its settings sit on the accuracy study's
// results (docs/accuracy.md; of the studies shipped in docs/accuracy_data/*/, the one made on
// this scene or else on the nearest bed size, or the one --accuracy names), warning where the
// study measured a deviation above the noise floor or did not study the value. Then prepares
// the bed (once; reused later), drags the plate and writes drag.csv, surface profiles,
// summary.json and plots into the output folder.
// --sweep runs every packing of the scene's sweep: section and fits phi_c. --estimate stops
// after the estimate. An interrupted run resumes from its last checkpoint when started again;
// Ctrl-C (or SIGTERM) stops it with a checkpoint first, exit status 3, as --wall-limit does.
// --packings K,L runs only those packings of the sweep (to split it across processes or
// machines) and writes no fit; a later full --sweep reads them back and fits phi_c.
// --collect runs nothing: it fits the sweep's finished packings and lists the others as
// missing in sweep_fit.json. --wall-limit S stops at the first checkpoint after S wall-clock
// seconds, in the bed's preparation (bed.falling.checkpoint_interval) or in the drag
// (plate_drag.checkpoint_interval), with exit code 3; the same command again resumes it.
// --bed DIR drags through the bed prepared in DIR (another run's bed/ folder) instead of
// preparing one: the scene must be the bed's own but for its tools and drag (bed.json's
// fingerprint), so the variants of a tool-shape study all meet the same packing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_help.hpp"
#include "cli_number.hpp"
#include "data_dir.hpp"
#include "dem/stop_request.hpp"
#include "dem/studies/accuracy_study.hpp"
#include "dem/studies/plate_drag.hpp"

namespace {

const dem::cli::Program kProgram{
    "dem_plate_drag",
    "usage: dem_plate_drag SCENE.yaml [options]\n"
    "The plate drag of Kobayakawa et al. (2018) from a YAML scene: prints the cost estimate and\n"
    "where the settings sit on the accuracy study, prepares the bed (once), drags the plate and\n"
    "writes drag.csv, surface profiles, summary.json and plots into the output folder.\n"
    "  --out DIR             output folder (default: the scene's output.directory)\n"
    "  --sweep               run the scene's packings and fit phi_c (the paper's Figs. 3, 5, 6)\n"
    "  --estimate            print particles, steps, memory and projected time without running\n"
    "  --packings K,L,...    run only those packings of the sweep (split a sweep across\n"
    "                        processes or machines); no fit\n"
    "  --collect             fit the finished packings without running anything\n"
    "  --wall-limit SECONDS  stop at the first checkpoint after SECONDS, in the bed's\n"
    "                        preparation or the drag (exit code 3; the same command resumes it)\n"
    "  --bed DIR             drag through another run's prepared bed (its bed/ folder)\n"
    "  --accuracy STUDY.csv  place the scene on this study (default: the studies in\n"
    "                        docs/accuracy_data/*/ of the source tree, or of share/dem once\n"
    "                        installed; DEM_DATA_DIR=FOLDER names another)\n"
    "  --warnings-as-errors  refuse a scene the checks only warn of (a drag faster than\n"
    "                        quasi-static, a steady window inside the ramp)\n"
    "  --threads N           OpenMP threads\n"
    "  --overwrite           redo a finished run\n"
    "  --no-resume           start again rather than continue from a checkpoint\n"
    "  --no-plots            no plots (drag.png, surface.png, the sweep's figures)\n"
    "  --quiet               no progress lines or notes on stderr\n"
    "  -h, --help            this text\n"
    "  --version             the program, the engine's source commit and the build type\n"
    "Exit status 0 on success, 1 on an error, 2 on bad usage, 3 when stopped with a checkpoint\n"
    "(--wall-limit, Ctrl-C or SIGTERM: the same command resumes the run).\n"};

// The plots come from matplotlib through tools/plot_plate_drag.py in the data folder
// (data_dir.hpp); a missing script or matplotlib costs the pictures, never the data.
void plot(const char* what, const std::string& dir) {
  namespace fs = std::filesystem;
  std::string missing;
  const fs::path p = dem::cli::dataFile("tools/plot_plate_drag.py", &missing);
  if (!missing.empty()) {
    std::fprintf(stderr, "dem_plate_drag: %s; no plots (the data files are complete)\n",
                 missing.c_str());
    return;
  }
  // Debian's python3 (with python3-matplotlib) before whatever python3 is first on PATH
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = py + " '" + p.string() + "' " + what + " '" + dir + "'";
  if (std::system(cmd.c_str()) != 0)
    std::fprintf(stderr, "dem_plate_drag: plotting failed (is python3-matplotlib installed?); "
                         "the data files are complete\n");
}

// The studies in the data folder's docs/accuracy_data/*/study.csv, in name order; the one
// given with --accuracy instead.
std::vector<std::string> studyFiles(const std::string& given) {
  namespace fs = std::filesystem;
  if (!given.empty()) return {given};
  const fs::path dir = dem::cli::dataFile("docs/accuracy_data", nullptr);
  std::vector<std::string> out;
  std::error_code ec;
  if (fs::is_directory(dir, ec))
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
      if (fs::exists(e.path() / "study.csv", ec)) out.push_back((e.path() / "study.csv").string());
  std::sort(out.begin(), out.end());
  return out;
}

// Where the scene's settings sit on the study: one line each; never silent.
void placeOnStudy(const dem::PlateDragConfig& cfg, const dem::BedSizes& bed,
                  const std::vector<std::string>& studies) {
  auto choice = dem::chooseAccuracyStudy(cfg.scene.model->name, bed.count, studies);
  if (!choice) {
    std::printf("accuracy     not placed: %s (tools/dem_accuracy_study makes the study)\n",
                choice.error().message.c_str());
    return;
  }
  auto notes = dem::placeOnAccuracyStudy(cfg, bed, choice->path);
  if (!notes) {
    std::printf("accuracy     not placed: %s (tools/dem_accuracy_study makes the study)\n",
                notes.error().message.c_str());
    return;
  }
  bool first = true;
  for (const dem::AccuracyNote& n : *notes) {
    std::printf("%s %s\n", n.warning ? "WARNING     " : first ? "accuracy    " : "            ",
                n.text.c_str());
    if (first && studies.size() > 1) std::printf("             chosen: %s\n", choice->why.c_str());
    first = false;
  }
}

// A measure as printed: the number, or "n/a (reason)" where it could not be computed.
std::string measure(const dem::PlateDragResult& r, const char* key, double v, const char* fmt) {
  if (std::isfinite(v)) {
    char b[64];
    std::snprintf(b, sizeof b, fmt, v);
    return b;
  }
  auto it = r.invalid.find(key);
  return "n/a (" + (it != r.invalid.end() ? it->second : std::string("not computed")) + ")";
}

// "0,2,3" -> {0, 2, 3}; false for anything else (empty items, signs, letters).
bool parsePackings(const std::string& text, std::vector<int>& out) {
  out.clear();
  std::size_t i = 0;
  while (i <= text.size()) {
    std::size_t j = text.find(',', i);
    if (j == std::string::npos) j = text.size();
    const std::string item = text.substr(i, j - i);
    if (item.empty() || item.size() > 6 || item.find_first_not_of("0123456789") != std::string::npos)
      return false;
    out.push_back(std::stoi(item));
    i = j + 1;
  }
  return !out.empty();
}

}  // namespace

int main(int argc, char** argv) {
  dem::installStopOnSignals();
  if (argc < 2) return dem::cli::badUsage(kProgram);
  std::string scene, out, accuracy;
  bool sweep = false, estimateOnly = false, plots = true;
  dem::PlateDragOptions opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (const auto rc = dem::cli::standardOption(kProgram, a)) return *rc;
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--sweep") sweep = true;
    else if (a == "--estimate") estimateOnly = true;
    else if (a == "--threads" && i + 1 < argc) {
      const auto n = dem::cli::wholeNumberOption("dem_plate_drag", "--threads", argv[++i], 1,
                                                 dem::cli::kMaxThreads);
      if (!n) return 2;
      opt.threads = int(*n);
    }
    else if (a == "--overwrite") opt.overwrite = true;
    else if (a == "--no-resume") opt.resume = false;
    else if (a == "--no-plots") plots = false;
    else if (a == "--quiet") opt.quiet = true;
    else if (a == "--warnings-as-errors") opt.warningsAreErrors = true;
    else if (a == "--accuracy" && i + 1 < argc) accuracy = argv[++i];
    else if (a == "--bed" && i + 1 < argc) opt.bedDir = argv[++i];
    else if (a == "--collect") {
      opt.collectOnly = true;
      sweep = true;
    } else if (a == "--wall-limit" && i + 1 < argc) {
      char* end = nullptr;
      opt.wallLimit = std::strtod(argv[++i], &end);
      if (end == argv[i] || *end != '\0' || !(opt.wallLimit >= 0.0)) {
        std::fprintf(stderr, "dem_plate_drag: --wall-limit '%s': expected seconds >= 0\n", argv[i]);
        return 2;
      }
    } else if (a == "--packings" && i + 1 < argc) {
      if (!parsePackings(argv[++i], opt.packings)) {
        std::fprintf(stderr, "dem_plate_drag: --packings '%s': expected packing indices "
                     "separated by commas, e.g. 0,2\n", argv[i]);
        return 2;
      }
      sweep = true;
    }
    else if (a == "--out" || a == "--threads" || a == "--accuracy" || a == "--wall-limit" ||
             a == "--packings" || a == "--bed")  // (the last argument: its value is missing)
      return dem::cli::missingValue(kProgram, a);
    else if (const auto rc = dem::cli::fileArgument(kProgram, a, scene, "scene file"))
      return *rc;
  }
  if (scene.empty()) return dem::cli::badUsage(kProgram);
  if (!opt.bedDir.empty()) {
    // one prepared bed, several scenes that differ in their tools (a tool-shape study); a
    // sweep prepares a bed per packing
    if (sweep) {
      std::fprintf(stderr, "dem_plate_drag: --bed: a sweep prepares one bed per packing; drag "
                           "a single scene through a prepared bed (without --sweep, --packings "
                           "or --collect)\n");
      return 2;
    }
    namespace fs = std::filesystem;
    const fs::path bedDir(opt.bedDir);
    if (!fs::exists(bedDir / "bed.ckpt") || !fs::exists(bedDir / "bed.json")) {
      std::fprintf(stderr, "dem_plate_drag: --bed %s: expected a prepared bed (bed.ckpt and "
                           "bed.json, as in another run's bed/ folder)\n", opt.bedDir.c_str());
      return 2;
    }
    opt.bedDirSameScene = true;
  }
  auto cfg = dem::loadPlateDragConfig(scene);
  if (!cfg) {
    std::fprintf(stderr, "dem_plate_drag: %s\n", cfg.error().message.c_str());
    return 1;
  }
  // what the checks warn of (the errors refused the scene above), or refuse with the flag
  for (const std::string& w : cfg->warnings)
    std::fprintf(stderr, "dem_plate_drag: warning: %s\n", w.c_str());
  if (opt.warningsAreErrors && !cfg->warnings.empty()) {
    std::fprintf(stderr, "dem_plate_drag: refused: %zu warning(s), and --warnings-as-errors\n",
                 cfg->warnings.size());
    return 1;
  }
  opt.outDir = out;
  // the estimate's calibration run costs seconds; collecting runs nothing
  if (!opt.collectOnly) {
    auto est = dem::estimatePlateDrag(*cfg, opt.threads, opt.bedDir);
    if (!est) {
      std::fprintf(stderr, "dem_plate_drag: %s\n", est.error().message.c_str());
      return 1;
    }
    const dem::PlateDragEstimate& e = *est;
    std::printf("scene        %s\n", scene.c_str());
    std::printf("particles    %lld\n", (long long)e.particles);
    std::printf("time step    %.4g s\n", e.dt);
    const char* perPacking = cfg->sweep.empty() || !sweep ? "" : " (per packing)";
    if (!opt.bedDir.empty())
      std::printf("steps        %lld to drag; the bed is the one prepared in %s\n",
                  (long long)e.dragSteps, opt.bedDir.c_str());
    else if (cfg->scene.bed.source == dem::BedSpec::Source::File)
      std::printf("steps        %lld to drag%s; the bed is read from %s (D50 %.4g mm)\n",
                  (long long)e.dragSteps, perPacking, cfg->scene.bed.file.path.c_str(),
                  e.bed.dMedian * 1e3);
    else
      std::printf("steps        at most %lld to prepare the bed, %lld to drag%s\n",
                  (long long)e.prepareSteps, (long long)e.dragSteps, perPacking);
    // the engine's state; a checkpoint's write holds about as much again (1e5 particles:
    // state 498 B, write 521 B per particle; docs/performance.md, Checkpoints)
    std::printf("memory       about %.3g MB of engine state; up to about twice that while a "
                "checkpoint is written, plus the program's own\n", e.memoryBytes / 1e6);
    std::printf("speed        %.3g particle-steps/s measured here on a calibration block "
                "(a bed at rest of %lld particles)\n",
                e.measuredParticleStepsPerSecond, (long long)e.calibrationParticles);
    const double packings = double(std::max<std::size_t>(1, cfg->sweep.size()));
    const double runs = !sweep                  ? 1.0
                        : !opt.packings.empty() ? double(opt.packings.size())
                                                : packings;
    // (the estimate covers every packing of a sweep; through a prepared bed, the one drag)
    const double perRun = e.projectedSeconds / packings;
    const double projected = !opt.bedDir.empty() ? e.projectedSeconds : perRun * runs;
    // the steps are an upper bound (the bed's relaxation at its limit), the speed is not:
    // side by side with the block, real drags ran at 0.70-1.00 of its speed (small scene, 1
    // and 2 threads) and 0.59 (medium, 2 threads); the block has no plate, no rebuilds and
    // a regular lattice's neighbours (plate_drag_estimate.cpp, bench/estimate_check.sh)
    std::printf("projected    %.3g s (%.3g h) of wall time; the block runs faster than a real "
                "drag, which can take up to about 1.7 times this\n", projected, projected / 3600);
    // the tool: its share of the projection, timed on its own mesh, and its fineness
    const dem::ToolCostEstimate& t = e.tool;
    if (t.calibrated)
      std::printf("tool         '%s', %zu triangles (mean edge %.3g mm): %.3g s of it (%.2g ms per "
                  "drag step, timed on its own mesh in a block of %lld particles%s)\n",
                  t.name.c_str(), t.triangles, t.meanEdge * 1e3, e.toolSeconds, t.secondsPerStep * 1e3,
                  (long long)t.blockParticles,
                  t.widthScale > 1.0 ? ", a slice of its width, scaled up" : "");
    if (t.tooFine) {
      std::printf("warning      tool '%s': %.0f triangles per particle footprint (pi r^2, median "
                  "r %.3g mm): finer than the particles can feel, this tessellation changes "
                  "nothing but the cost; ",
                  t.name.c_str(), t.perFootprint, 0.5 * e.bed.dMedian * 1e3);
      if (std::isfinite(t.sameForcesEdge))
        std::printf("triangles of about %.3g mm (about %.0f of them) give the same forces (their "
                    "facets depart less than 1e-3 d from its %.3g mm curvature)\n",
                    t.sameForcesEdge * 1e3, t.sameForcesTriangles, t.curvatureRadius * 1e3);
      else
        std::printf("its faces are flat: any triangles that keep its edges give the same forces "
                    "(two per rectangular face)\n");
    }
    placeOnStudy(*cfg, e.bed, studyFiles(accuracy));
  }
  std::fflush(stdout);
  if (estimateOnly) return 0;

  if (sweep) {
    auto r = dem::runPlateDragSweep(*cfg, opt);
    if (!r) {
      std::fprintf(stderr, "dem_plate_drag: %s\n", r.error().message.c_str());
      return 1;
    }
    const std::string dir = out.empty() ? cfg->scene.output.directory : out;
    if (r->interrupted) {
      std::printf("stopped with a checkpoint in %s; run the same command to resume\n",
                  r->runs.back().outDir.c_str());
      return 3;
    }
    if (opt.packings.empty() && std::isfinite(r->phiC)) {
      char err[32];
      std::snprintf(err, sizeof err, "%.4f", r->phiCErr);
      const std::string e = std::isfinite(r->phiCErr) ? err : "n/a (" + r->phiCInvalid + ")";
      std::printf("phi_c        %.4f +- %s (%zu packings%s)\n", r->phiC, e.c_str(), r->runs.size(),
                  r->missing.empty() ? "" : "; some not finished: see sweep_fit.json");
    } else if (opt.packings.empty())
      std::printf("phi_c        n/a (%s)\n", r->phiCInvalid.c_str());
    else
      std::printf("partial sweep: %zu packings done; run --sweep without --packings to fit phi_c\n",
                  r->runs.size());
    if (plots) {
      for (std::size_t k = 0; k < r->runs.size(); ++k) plot("run", r->runs[k].outDir);
      if (opt.packings.empty()) plot("sweep", dir);
    }
    return 0;
  }
  auto r = dem::runPlateDrag(*cfg, opt);
  if (!r) {
    std::fprintf(stderr, "dem_plate_drag: %s\n", r.error().message.c_str());
    return 1;
  }
  if (r->interrupted) {
    std::printf("stopped with a checkpoint in %s; run the same command to resume\n",
                r->outDir.c_str());
    return 3;
  }
  std::printf("phi_0 %s  Z %s  <F_D> %s  sigma/<F_D> %s  F_max/F_D(yield) %s\n",
              measure(*r, "phi0", r->phi0, "%.4f").c_str(), measure(*r, "Z", r->Z, "%.2f").c_str(),
              measure(*r, "mean_drag_N", r->meanDrag, "%.4g N").c_str(),
              measure(*r, "sigma_over_mean", r->sigmaOverMean, "%.3f").c_str(),
              measure(*r, "fmax_over_f10", r->fmaxOverF10, "%.3f").c_str());
  for (std::size_t k = 0; k < r->phiF.size(); ++k)
    std::printf("phi_f[%zu]     %s\n", k,
                measure(*r, ("phi_f_" + std::to_string(k)).c_str(), r->phiF[k], "%.4f").c_str());
  std::printf("output       %s (%.1f s, %s particle-steps/s)\n", r->outDir.c_str(), r->wallTime,
              measure(*r, "particle_steps_per_s", r->particleStepsPerSecond, "%.3g").c_str());
  if (plots) plot("run", r->outDir);
  return 0;
}
