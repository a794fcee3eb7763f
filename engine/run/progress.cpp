#include "run/progress.hpp"

#include <algorithm>
#include <cmath>

#include <unistd.h>

namespace dem {

namespace {
// 3725 s -> "1h02m", 65 s -> "1m05s", 4.2 s -> "4s"
std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char b[32];
  const long t = std::lround(s);
  if (t >= 3600)
    std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  else if (t >= 60)
    std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(b, sizeof b, "%lds", t);
  return b;
}
}  // namespace

Progress::Progress(double interval, bool quiet, std::FILE* out)
    : interval_(interval), enabled_(!quiet && interval > 0.0 && out), tty_(false), out_(out) {
  if (enabled_) tty_ = ::isatty(::fileno(out_)) != 0;
}

Progress::~Progress() { finishPhase(); }

void Progress::startPhase(const std::string& phase, double total) {
  finishPhase();
  phase_ = phase;
  total_ = total;
  phaseStart_ = last_ = Clock::now();
  stepAtStart_ = -1;
}

std::string Progress::formatLine(const std::string& phase, int64_t step, double t, double total,
                                 double stepsPerSecond, double eta, int width) {
  const double f = total > 0.0 ? std::min(1.0, std::max(0.0, t / total)) : 0.0;
  const int filled = int(std::floor(f * width));
  std::string bar(std::size_t(filled), '#');
  bar.append(std::size_t(width - filled), '.');
  char b[256];
  std::snprintf(b, sizeof b, "%-6s [%s] %5.1f%%  step %lld  t %.4g/%.4g s  %.3g steps/s  ETA %s",
                phase.c_str(), bar.c_str(), 100.0 * f, static_cast<long long>(step), t, total,
                stepsPerSecond, duration(eta).c_str());
  return b;
}

double Progress::etaSeconds(double elapsed, double t0, double t, double total) {
  if (!(total > t)) return 0.0;
  if (!(t > t0) || !(elapsed > 0.0)) return -1.0;  // no progress yet: unknown ("?")
  // from the phase's mean simulated-time rate since it was first seen
  return elapsed * (total - t) / (t - t0);
}

void Progress::update(int64_t step, double t, double extra, const char* extraName) {
  if (!enabled_) return;
  const Clock::time_point now = Clock::now();
  if (stepAtStart_ < 0) {  // the phase's first report sets the rate's origin
    stepAtStart_ = stepAtLast_ = step;
    tAtStart_ = t;
    last_ = phaseStart_ = now;
    return;
  }
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < interval_) return;
  const double elapsed = std::chrono::duration<double>(now - phaseStart_).count();
  const double rate = elapsed > 0.0 ? double(step - stepAtStart_) / elapsed : 0.0;
  const double eta = etaSeconds(elapsed, tAtStart_, t, total_);
  std::string line = formatLine(phase_, step, t, total_, rate, eta);
  if (extraName && extra >= 0.0) {
    char b[64];
    std::snprintf(b, sizeof b, "  %s %.3g", extraName, extra);
    line += b;
  }
  if (tty_) {
    std::fprintf(out_, "\r%s\033[K", line.c_str());
    pending_ = true;
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
  last_ = now;
  stepAtLast_ = step;
}

void Progress::finishPhase() {
  if (pending_ && out_) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
  pending_ = false;
}

}  // namespace dem
