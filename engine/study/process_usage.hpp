#pragma once
// What this process has used so far: CPU time (all its threads) and peak resident memory, for
// a run's cost in its summary.
namespace dem {

// CPU seconds of the whole process (every thread) so far; 0 where the clock is not available.
double processCpuSeconds();

// Peak resident memory of this process, bytes: VmHWM from /proc/self/status, else getrusage.
double peakMemoryBytes();

}  // namespace dem
