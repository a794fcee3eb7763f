#pragma once
// A progress line for long runs on stderr: phase, step, simulated time, steps per second,
// ETA and a bar. Throttled to one update per `interval` wall-clock seconds. On a terminal the
// line is redrawn in place; otherwise (a log file, a batch job) one plain line is printed
// per interval, so logs stay short and readable.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace dem {

class Progress {
 public:
  // interval: wall-clock s between lines; 0 or quiet: silent. out defaults to stderr; a
  // terminal is detected with isatty.
  Progress(double interval, bool quiet, std::FILE* out = stderr);
  ~Progress();

  // Starts a phase ("settle", "relax", "run") that goes from 0 to `total` (simulated s).
  void startPhase(const std::string& phase, double total);
  // Reports the phase's position: steps done so far (the world's counter), simulated time in
  // the phase (s). Prints only when the interval has passed since the last line.
  void update(int64_t step, double t, double extra = -1.0, const char* extraName = nullptr);
  // Ends the current line (a terminal's redrawn line gets its newline).
  void finishPhase();

  // The text of one line (exposed for tests): bar of `width` characters.
  static std::string formatLine(const std::string& phase, int64_t step, double t, double total,
                                double stepsPerSecond, double etaSeconds, int width = 24);
  // Seconds left when the phase was first seen at simulated time t0, is at t after `elapsed`
  // wall-clock seconds, and ends at total. The rate counts only this call's progress, so a
  // run resumed halfway does not claim the first half was done in no time.
  static double etaSeconds(double elapsed, double t0, double t, double total);

  bool enabled() const { return enabled_; }

 private:
  using Clock = std::chrono::steady_clock;
  double interval_;
  bool enabled_, tty_;
  std::FILE* out_;
  std::string phase_;
  double total_ = 0.0;
  Clock::time_point phaseStart_, last_;
  int64_t stepAtStart_ = -1, stepAtLast_ = 0;
  double tAtStart_ = 0.0;
  bool pending_ = false;  // a redrawn line without its newline
};

}  // namespace dem
