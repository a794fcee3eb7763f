// dem_accuracy_study: the accuracy study of the plate drag (docs/accuracy.md).
//
//   dem_accuracy_study STUDY.yaml [--jobs N] [--threads N] [--out DIR] [--list] [--collect]
//                      [--keep STUDY.csv] [--point NAME] [--no-plots] [--quiet]
//
// Runs every point of the study (the noise repeats first, then the swept settings from the
// cheapest up), each in its own process and folder (<out>/<point>/, its log in log.txt), at
// most --jobs at a time, then writes <out>/study.csv, study.json and accuracy.png. Started
// again, it keeps the finished points and resumes the others. --list prints the points and
// their rough cost; --collect only rewrites the tables and the plot from the points there;
// --keep takes the rows of points whose folders are gone from a study.csv kept earlier (in
// docs/, say), with their deviations computed again against this reference and noise floor
// (collectAccuracyStudy says which kept rows it refuses); --point runs one point in this
// process (what each child does). Ctrl-C (SIGINT or SIGTERM
// to the process group) stops the running points with their checkpoints and starts no more:
// exit status 3, and the same command resumes.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cli_help.hpp"
#include "data_dir.hpp"
#include "cli_number.hpp"
#include "dem/stop_request.hpp"
#include "dem/studies/accuracy_study.hpp"

namespace fs = std::filesystem;

namespace {

// The exit status of a point (and of the study) stopped with its checkpoint on request.
constexpr int kStoppedExit = 3;

const dem::cli::Program kProgram{
    "dem_accuracy_study",
    "usage: dem_accuracy_study STUDY.yaml [options]\n"
    "The accuracy study of the plate drag (docs/accuracy.md): runs every point of the study,\n"
    "each in its own process and folder, then writes study.csv, study.json and accuracy.png.\n"
    "Started again, it keeps the finished points and resumes the others.\n"
    "  --jobs N          points run at a time (default 1)\n"
    "  --threads N       OpenMP threads of each point (default 1)\n"
    "  --out DIR         output folder (default: the study's output)\n"
    "  --list            print the points and their rough cost, run nothing\n"
    "  --collect         only rewrite the tables and the plot from the points there\n"
    "  --keep STUDY.csv  with --collect: take the rows of points whose folders are gone from\n"
    "                    a study.csv kept earlier\n"
    "  --point NAME      run that one point in this process (what each child does)\n"
    "  --no-plots        no accuracy.png (tools/plot_accuracy.py)\n"
    "  --quiet           no line per finished point (a failed one still has its line); with\n"
    "                    --point, no progress lines\n"
    "  -h, --help        this text\n"
    "  --version         the program, the engine's source commit and the build type\n"
    "Exit status 0 when every point finished, 1 on an error or a failed point, 2 on bad usage,\n"
    "3 when stopped with checkpoints (Ctrl-C or SIGTERM: the same command resumes).\n"};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string selfExe(const char* argv0) {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::absolute(argv0).string() : p.string();
}

// tools/plot_accuracy.py in the data folder (data_dir.hpp); a missing script or matplotlib
// costs the picture, never the tables
void plot(const std::string& dir) {
  std::string missing;
  const fs::path p = dem::cli::dataFile("tools/plot_accuracy.py", &missing);
  if (!missing.empty()) {
    std::fprintf(stderr, "dem_accuracy_study: %s; no plot (study.csv and study.json are "
                         "complete)\n", missing.c_str());
    return;
  }
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  if (std::system((py + " " + quote(p.string()) + " " + quote(dir)).c_str()) != 0)
    std::fprintf(stderr, "dem_accuracy_study: plotting failed (is python3-matplotlib "
                         "installed?); study.csv and study.json are complete\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return dem::cli::badUsage(kProgram);
  dem::installStopOnSignals();
  std::string file, out, only, keep;
  int jobs = 1, threads = 1;
  bool list = false, collectOnly = false, plots = true, quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (const auto rc = dem::cli::standardOption(kProgram, a)) return *rc;
    if ((a == "--jobs" || a == "--threads") && i + 1 < argc) {
      const auto n = dem::cli::wholeNumberOption("dem_accuracy_study", a.c_str(), argv[++i], 1,
                                                 dem::cli::kMaxThreads);
      if (!n) return 2;
      (a == "--jobs" ? jobs : threads) = int(*n);
    }
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--point" && i + 1 < argc) only = argv[++i];
    else if (a == "--keep" && i + 1 < argc) keep = argv[++i];
    else if (a == "--list") list = true;
    else if (a == "--collect") collectOnly = true;
    else if (a == "--no-plots") plots = false;
    else if (a == "--quiet") quiet = true;
    else if (a == "--jobs" || a == "--threads" || a == "--out" || a == "--point" || a == "--keep")
      return dem::cli::missingValue(kProgram, a);  // (the last argument)
    else if (const auto rc = dem::cli::fileArgument(kProgram, a, file, "study file"))
      return *rc;
  }
  if (file.empty()) return dem::cli::badUsage(kProgram);
  if (!keep.empty() && !collectOnly) {
    // a run would start the kept points again, having no folders for them
    std::fprintf(stderr, "dem_accuracy_study: --keep goes with --collect (run the points, then "
                         "collect them with the kept rows)\n");
    return 2;
  }
  auto loaded = dem::loadAccuracyStudy(file);
  if (!loaded) {
    std::fprintf(stderr, "dem_accuracy_study: %s\n", loaded.error().message.c_str());
    return 1;
  }
  dem::AccuracyStudy& study = *loaded;
  if (!out.empty()) study.outDir = out;

  // one point, in this process
  if (!only.empty()) {
    for (const dem::AccuracyPoint& p : study.points) {
      if (p.name != only) continue;
      auto r = dem::runAccuracyPoint(study, p, threads, quiet);
      if (!r) {
        std::fprintf(stderr, "dem_accuracy_study: %s\n", r.error().message.c_str());
        return 1;
      }
      return r->interrupted ? kStoppedExit : 0;
    }
    std::fprintf(stderr, "dem_accuracy_study: no point named '%s' (--list shows them)\n", only.c_str());
    return 1;
  }

  // the order: noise repeats first (the reference run's bed is reused by later points), then
  // the swept points from the cheapest up, so an interrupted study has the most points
  std::vector<const dem::AccuracyPoint*> order;
  std::vector<std::pair<double, const dem::AccuracyPoint*>> swept;
  for (const dem::AccuracyPoint& p : study.points) {
    if (p.setting == "reference") order.push_back(&p);
    else swept.push_back({dem::pointCost(study, p), &p});
  }
  std::stable_sort(swept.begin(), swept.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& s : swept) order.push_back(s.second);
  if (list) {
    for (const dem::AccuracyPoint* p : order)
      std::printf("%-28s %-14s %-10s seed %llu  %s  %.3g particle-steps\n", p->name.c_str(),
                  p->setting.c_str(), p->value.c_str(), (unsigned long long)p->seed,
                  p->reuseBed ? "reference bed" : "own bed      ", dem::pointCost(study, *p));
    return 0;
  }

  bool failed = false;
  std::atomic<bool> stopped{false};  // a point stopped with its checkpoint: start no more
  if (!collectOnly) {
    const std::string exe = selfExe(argv[0]);
    const dem::AccuracyPoint& ref = dem::referencePoint(study);
    const fs::path refSummary = fs::path(dem::pointDir(study, ref)) / "summary.json";
    std::mutex mu;
    std::vector<bool> taken(order.size(), false);
    std::atomic<bool> refFailed{false};
    std::size_t done = 0;
    const auto t0 = std::chrono::steady_clock::now();
    auto worker = [&]() {
      for (;;) {
        int pick = -1;
        if (stopped || dem::stopRequested()) return;
        {
          std::lock_guard<std::mutex> lock(mu);
          bool left = false;
          for (std::size_t k = 0; k < order.size(); ++k) {
            if (taken[k]) continue;
            left = true;
            // a point that drags through the reference bed waits for the reference run
            if (order[k]->reuseBed && !fs::exists(refSummary) && !refFailed) continue;
            taken[k] = true;
            pick = int(k);
            break;
          }
          if (!left) return;
        }
        if (pick < 0) {
          std::this_thread::sleep_for(std::chrono::seconds(1));
          continue;
        }
        const dem::AccuracyPoint& p = *order[pick];
        const std::string dir = dem::pointDir(study, p);
        std::error_code ec;
        fs::create_directories(dir, ec);
        const auto ts = std::chrono::steady_clock::now();
        int rc = 1;
        if (p.reuseBed && refFailed) {
          std::fprintf(stderr, "dem_accuracy_study: %s skipped: the reference run failed\n", p.name.c_str());
        } else {
          // the log is appended to, never truncated: a resumed point keeps the log of its
          // earlier parts (and a finished one its whole log), each part under a line that
          // says when it started
          {
            const std::time_t now = std::time(nullptr);
            std::tm utc{};
            gmtime_r(&now, &utc);  // the workers run side by side: not gmtime's shared buffer
            char when[32];
            std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &utc);
            std::ofstream(dir + "/log.txt", std::ios::app)
                << "---- dem_accuracy_study: " << p.name << ", run started " << when << "\n";
          }
          const std::string cmd = quote(exe) + " " + quote(file) + " --point " + quote(p.name) +
                                  " --threads " + std::to_string(threads) + " --out " +
                                  quote(study.outDir) + " >> " + quote(dir + "/log.txt") + " 2>&1";
          rc = std::system(cmd.c_str());
        }
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
        std::lock_guard<std::mutex> lock(mu);
        if (rc != -1 && WIFEXITED(rc) && WEXITSTATUS(rc) == kStoppedExit) {
          std::fprintf(stderr, "dem_accuracy_study: %s stopped with its checkpoint after %.0f s\n",
                       p.name.c_str(), s);
          stopped = true;
          continue;
        }
        ++done;
        if (rc != 0) {
          failed = true;
          if (&p == &ref) refFailed = true;
        }
        if (!quiet || rc != 0)
          std::fprintf(stderr, "dem_accuracy_study: [%zu/%zu] %s %s in %.0f s (%.0f s since start)%s\n",
                       done, order.size(), p.name.c_str(), rc == 0 ? "done" : "FAILED", s,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                       rc == 0 ? "" : (", see " + dir + "/log.txt").c_str());
      }
    };
    std::vector<std::thread> pool;
    for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }

  auto sum = dem::collectAccuracyStudy(study, keep);
  if (!sum) {
    std::fprintf(stderr, "dem_accuracy_study: %s\n", sum.error().message.c_str());
    return 1;
  }
  std::printf("study        %s: %d of %zu points finished, noise from %d repeats\n",
              study.outDir.c_str(), sum->finished, study.points.size(), sum->noiseRepeats);
  if (!keep.empty()) std::printf("kept         %d points from %s\n", sum->kept, keep.c_str());
  for (const std::string& m : sum->refusedKept) std::printf("not kept     %s\n", m.c_str());
  for (const std::string& m : sum->missing) std::printf("missing      %s\n", m.c_str());
  std::printf("results      %s/study.csv, study.json\n", study.outDir.c_str());
  if (stopped || dem::stopRequested()) {
    std::printf("stopped      with checkpoints; run the same command to resume\n");
    std::fflush(stdout);
    return kStoppedExit;
  }
  std::fflush(stdout);
  if (plots) plot(study.outDir);
  return failed || !sum->missing.empty() ? 1 : 0;
}
