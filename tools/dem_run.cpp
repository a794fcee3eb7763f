// dem_run: runs one scene file. Prepares (or reuses) the bed, runs the scene's duration with
// its outputs and leaves final.ckpt and summary.json in the output folder.
//
//   dem_run SCENE.yaml [--out DIR] [--resume] [--overwrite] [--threads N] [--quiet]
//
// Exit status 0 on success, 1 on any error (the message goes to stderr), 2 on bad usage, 3
// when stopped with a checkpoint (Ctrl-C or SIGTERM: the same command resumes the run).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "cli_help.hpp"
#include "cli_number.hpp"
#include "dem/model.hpp"
#include "dem/scene.hpp"
#include "dem/stop_request.hpp"
#include "dem/run.hpp"

namespace {

const dem::cli::Program kProgram{
    "dem_run",
    "usage: dem_run SCENE.yaml [--out DIR] [--resume] [--overwrite] [--threads N] [--quiet]\n"
    "Runs one scene: prepares (or reuses) the bed, runs the scene's duration with its outputs\n"
    "and leaves final.ckpt and summary.json in the output folder.\n"
    "  --out DIR      output folder (default: the scene's output.directory)\n"
    "  --resume       continue from DIR/run.ckpt; a finished run is left as it is\n"
    "  --overwrite    replace a finished run in DIR\n"
    "  --threads N    OpenMP threads (results do not depend on N)\n"
    "  --quiet        no settings, estimate or progress on stderr\n"
    "  -h, --help     this text\n"
    "  --version      the program, the engine's source commit and the build type\n"
    "Exit status 0 on success, 1 on an error, 2 on bad usage, 3 when stopped with a checkpoint\n"
    "(Ctrl-C or SIGTERM: the same command resumes the run).\n"};

std::string bytes(double b) {
  char s[32];
  if (b >= 1e9)
    std::snprintf(s, sizeof s, "%.2f GB", b / 1e9);
  else
    std::snprintf(s, sizeof s, "%.1f MB", b / 1e6);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  dem::installStopOnSignals();
  std::string scene;
  dem::RunOptions opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (const auto rc = dem::cli::standardOption(kProgram, a)) return *rc;
    auto value = [&](const char* flag) -> const char* {
      if (i + 1 >= argc) std::exit(dem::cli::missingValue(kProgram, flag));
      return argv[++i];
    };
    if (a == "--out") {
      opt.outDir = value("--out");
    } else if (a == "--resume") {
      opt.resume = true;
    } else if (a == "--overwrite") {
      opt.overwrite = true;
    } else if (a == "--threads") {
      const auto n = dem::cli::wholeNumberOption("dem_run", "--threads", value("--threads"), 1,
                                                 dem::cli::kMaxThreads);
      if (!n) return 2;
      opt.threads = int(*n);
    } else if (a == "--quiet") {
      opt.quiet = true;
    } else if (const auto rc = dem::cli::fileArgument(kProgram, a, scene, "scene file")) {
      return *rc;
    }
  }
  if (scene.empty()) return dem::cli::badUsage(kProgram);

  auto loaded = dem::loadScene(scene);
  if (!loaded) {
    std::fprintf(stderr, "dem_run: %s\n", loaded.error().message.c_str());
    return 1;
  }
  const dem::Scene& sc = *loaded;
  if (!opt.quiet) {
    // what this scene changes, and what it will cost, before any time is spent
    std::fprintf(stderr, "dem_run: scene %s\n", scene.c_str());
    for (const std::string& line : dem::nonDefaultSettings(sc))
      std::fprintf(stderr, "  %s\n", line.c_str());
    auto cost = dem::estimateCost(sc);
    if (!cost) {
      std::fprintf(stderr, "dem_run: %s\n", cost.error().message.c_str());
      return 1;
    }
    if (cost->particles > 0)
      std::fprintf(stderr,
                   "estimate: %lld particles, dt %.4g s (%.3g of the contact time %.4g s; "
                   "stability limit %.4g s), %lld run steps + up to %lld preparation steps, "
                   "about %s\n",
                   static_cast<long long>(cost->particles), cost->dt,
                   cost->dt / cost->contactTime, cost->contactTime, cost->stableStepLimit,
                   static_cast<long long>(cost->runSteps),
                   static_cast<long long>(cost->prepareStepsMax),
                   bytes(cost->memoryBytes).c_str());
    else
      std::fprintf(stderr, "estimate: particles and step follow from the bed file\n");
  }

  auto report = dem::runScene(sc, opt);
  if (!report) {
    std::fprintf(stderr, "dem_run: %s\n", report.error().message.c_str());
    return 1;
  }
  const dem::RunReport& r = *report;
  if (r.alreadyFinished) {
    std::printf("%s: finished earlier (summary.json kept)\n", r.outDir.c_str());
    return 0;
  }
  if (r.stoppedOnRequest || r.bedInterrupted) {
    std::printf("%s: stopped with a checkpoint; run the same command to resume\n",
                r.outDir.c_str());
    return 3;
  }
  std::printf("%s: %lld particles, phi0 %.4f, Z %.2f, %lld steps of %.4g s, %.1f s wall, "
              "%.3g particle-steps/s%s\n",
              r.outDir.c_str(), static_cast<long long>(r.particles), r.phi0, r.coordination,
              static_cast<long long>(r.steps), r.dt, r.wallTime, r.particleStepsPerSecond,
              r.resumed ? " (resumed)" : "");
  return 0;
}
