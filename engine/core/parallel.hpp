#pragma once
// OpenMP loops run in parallel only above this many iterations: below it, waking threads
// costs more than the loop (a two-particle test, a small tool's candidates). Results never
// depend on it, since no loop's result depends on the thread count.
#include <cstdint>

namespace dem {
inline constexpr int64_t kParallelMin = 1024;
}  // namespace dem
