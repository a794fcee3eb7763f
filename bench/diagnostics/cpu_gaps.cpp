// Gaps in a loop that only reads the clock, on the core it is pinned to: the time the
// machine takes the core away (interrupts, and on a VM the hypervisor, which the guest's
// own counters do not show). Every gap longer than 3 us over 2 s is counted.
//   g++ -O2 bench/diagnostics/cpu_gaps.cpp -o /tmp/cpu_gaps && taskset -c 0 /tmp/cpu_gaps
// Run it with nothing else on the machine. docs/performance.md#noise.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

int main() {
  using Clock = std::chrono::steady_clock;
  constexpr double kMinGap = 3e-6, kSeconds = 2.0;
  std::vector<double> gaps;
  const Clock::time_point start = Clock::now();
  Clock::time_point last = start;
  for (;;) {
    const Clock::time_point now = Clock::now();
    const double d = std::chrono::duration<double>(now - last).count();
    if (d > kMinGap) gaps.push_back(d);
    last = now;
    if (std::chrono::duration<double>(now - start).count() > kSeconds) break;
  }
  std::sort(gaps.begin(), gaps.end());
  double total = 0.0;
  for (double g : gaps) total += g;
  const auto at = [&](double q) {
    return gaps.empty() ? 0.0 : 1e6 * gaps[std::size_t(q * double(gaps.size() - 1))];
  };
  std::printf("gaps > 3 us: %zu in %.0f s (%.1f a second), %.2f ms in all (%.2f%% of the time); "
              "median %.1f us, 90th percentile %.1f us, longest %.1f us\n",
              gaps.size(), kSeconds, double(gaps.size()) / kSeconds, total * 1e3,
              100.0 * total / kSeconds, at(0.5), at(0.9), at(1.0));
}
