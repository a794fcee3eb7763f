#include "dem/stop_request.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace dem {

namespace {

// lock-free, so the handler may set it (async-signal-safe)
std::atomic<bool> gStop{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void onStopSignal(int sig) {
  gStop.store(true, std::memory_order_relaxed);
  std::signal(sig, SIG_DFL);  // the next one ends the process
  // write(2) is async-signal-safe; stdio is not
  static const char msg[] =
      "\ndem: stopping after this step with a checkpoint (run again to resume; signal again "
      "to quit now)\n";
  const ssize_t ignored = ::write(2, msg, sizeof msg - 1);
  (void)ignored;
}

}  // namespace

void installStopOnSignals() {
  for (int sig : {SIGINT, SIGTERM}) {
    // a signal the launcher ignores stays ignored (a background job's SIGINT, nohup)
    struct sigaction now {};
    if (sigaction(sig, nullptr, &now) == 0 && now.sa_handler == SIG_IGN) continue;
    std::signal(sig, onStopSignal);
  }
}

bool stopRequested() { return gStop.load(std::memory_order_relaxed); }
void requestStop() { gStop.store(true, std::memory_order_relaxed); }
void clearStopRequest() { gStop.store(false, std::memory_order_relaxed); }

}  // namespace dem
