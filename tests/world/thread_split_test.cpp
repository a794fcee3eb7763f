// The particle split that every loop of a step shares (core/thread_split.hpp), and the runs
// of one-sided candidates it gives each thread (contact/one_sided.hpp): each particle, and
// each candidate, on exactly one thread, in order; an even split wherever the plan is not for
// this team or these particles.
#include <catch2/catch.hpp>

#include <vector>

#include "contact/one_sided.hpp"
#include "core/thread_split.hpp"

using namespace dem;

TEST_CASE("a thread split gives the plan's runs to the plan's team, an even split otherwise",
          "[world][threads]") {
  ThreadSplit s;
  s.start = {0, 70, 100};
  CHECK(s.range(0, 2, 100) == std::pair<int64_t, int64_t>{0, 70});
  CHECK(s.range(1, 2, 100) == std::pair<int64_t, int64_t>{70, 100});
  // another team size, or other particles (added or removed since the plan): even
  CHECK(s.range(0, 3, 100) == std::pair<int64_t, int64_t>{0, 33});
  CHECK(s.range(2, 3, 100) == std::pair<int64_t, int64_t>{66, 100});
  CHECK(s.range(0, 2, 101) == std::pair<int64_t, int64_t>{0, 50});
  CHECK(s.range(1, 2, 101) == std::pair<int64_t, int64_t>{50, 101});
  CHECK(ThreadSplit{}.range(0, 1, 5) == std::pair<int64_t, int64_t>{0, 5});
}

TEST_CASE("particle runs of sorted candidates cover each candidate once, a particle's on one "
          "thread", "[world][threads]") {
  // candidates sorted by particle slot, some particles with several (several walls), some
  // with none; the split's cut (particle 5) falls on a particle with candidates
  const std::vector<int32_t> slot = {0, 0, 2, 3, 5, 5, 5, 6, 9, 9};
  ThreadSplit s;
  s.start = {0, 5, 10};
  const auto [a0, a1] = particleRun(slot, s, 0, 2, 10);
  const auto [b0, b1] = particleRun(slot, s, 1, 2, 10);
  CHECK(a0 == 0);
  CHECK(a1 == 4);  // particles 0-4: candidates [0, 4)
  CHECK(b0 == 4);
  CHECK(b1 == slot.size());
  // a cut where no particle has a candidate, and a team the split is not for (even over the
  // particles, so threads 0-2 take particles [0, 3), [3, 6), [6, 10))
  s.start = {0, 4, 10};
  CHECK(particleRun(slot, s, 0, 2, 10) == std::pair<std::size_t, std::size_t>{0, 4});
  CHECK(particleRun(slot, s, 0, 3, 10) == std::pair<std::size_t, std::size_t>{0, 3});
  CHECK(particleRun(slot, s, 1, 3, 10) == std::pair<std::size_t, std::size_t>{3, 7});
  CHECK(particleRun(slot, s, 2, 3, 10) == std::pair<std::size_t, std::size_t>{7, 10});
  // no candidates at all
  CHECK(particleRun({}, s, 1, 2, 10) == std::pair<std::size_t, std::size_t>{0, 0});
}
