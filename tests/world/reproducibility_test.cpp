// Reproducibility of a settling box with every effect on (gravity, rotation, friction,
// rolling, walls):
//  - 1 and 2 OpenMP threads give bit-identical particle arrays (memcmp, slot order included);
//  - 2N steps equal N steps + saveCheckpoint + loadCheckpoint + N steps, bit for bit.
#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numeric>
#include <random>
#include <sstream>

#include "dem/packing.hpp"
#include "dem/world.hpp"
#include "scenes/falling_column.hpp"
#include "scenes/glass_box.hpp"
#include "world/state_bytes.hpp"
#include "world/world_core.hpp"

using namespace dem;

namespace {

// 2000 spheres (d = 0.9-1.1 mm) on a jittered lattice (spacing 1.12 mm) with random velocities and spins,
// falling onto the floor of a 13 x 13 mm box and onto each other.
std::shared_ptr<const Model> settlingModel() {
  return scenes::fallingColumnModel();
}

void fill(World& w) { scenes::fillFallingColumn(w, 2024, true); }

// The two worlds' particle arrays (memcmp, slot order included) and contact history (by
// ids) are the same, bit for bit.
void checkSameState(const World& a, const World& b) {
  const auto x = test::bytesBySlot(a.particles()), y = test::bytesBySlot(b.particles());
  REQUIRE(x.size() == y.size());
  CHECK(std::memcmp(x.data(), y.data(), x.size()) == 0);
  CHECK(coreOf(a).historyByIds() == coreOf(b).historyByIds());
}

constexpr int64_t kSteps = 3000;

// The settling box of model m, filled and run kSteps steps on `threads` OpenMP threads
// (left set to that count); `setUp` sets the pair buffer's switches first (a code path that
// must not change a value).
World settledOn(const std::shared_ptr<const Model>& m, int threads,
                const std::function<void(WorldCore&)>& setUp = {}) {
  omp_set_num_threads(threads);
  REQUIRE(omp_get_max_threads() == threads);
  World w(m);
  if (setUp) setUp(coreOf(w));
  fill(w);
  REQUIRE(w.resolveTimeStep().ok());
  REQUIRE(w.step(kSteps).ok());
  return w;
}

}  // namespace

TEST_CASE("a settling box is bit-identical with 1 and 2 OpenMP threads", "[world][determinism]") {
  auto m = settlingModel();
  const int saved = omp_get_max_threads();
  World one = settledOn(m, 1);
  World two = settledOn(m, 2);
  omp_set_num_threads(saved);
  const WorldStats s = one.stats();
  std::printf("determinism: %zu particles, %lld steps, %zu contacts, %zu wall contacts, "
              "%lld list builds\n",
              s.particles, (long long)s.step, s.contacts, s.wallContacts,
              (long long)coreOf(one).list.builds);
  REQUIRE(s.contacts > 300);  // a real granular scene, not a dilute gas
  REQUIRE(s.wallContacts > 50);
  REQUIRE(coreOf(one).list.builds > 3);
  checkSameState(one, two);
}

// The double-precision pair results are a kernel of their own: the same bits on any thread
// count, and not the single-precision kernel's bits (the switch reaches the kernel), while
// the bed settles to the same state within what a rounding amplified by 3000 steps of a
// granular collapse allows: the mean height to 1% of a diameter.
TEST_CASE("double-precision pair results are bit-identical with 1 and 2 threads, and differ "
          "from single only by rounding", "[world][determinism][precision]") {
  auto base = settlingModel();
  auto dbl = std::make_shared<Model>(*base);
  dbl->precision.pairResults = PairResultPrecision::Double;
  auto sgl = std::make_shared<Model>(*base);
  sgl->precision.pairResults = PairResultPrecision::Single;
  const int saved = omp_get_max_threads();
  World one = settledOn(dbl, 1);
  World two = settledOn(dbl, 2);
  World single = settledOn(sgl, 1);
  omp_set_num_threads(saved);
  checkSameState(one, two);
  const auto x = test::bytesBySlot(one.particles()), y = test::bytesBySlot(single.particles());
  CHECK((x.size() != y.size() || std::memcmp(x.data(), y.data(), x.size()) != 0));
  const auto meanHeight = [](const World& w) {
    double z = 0.0;
    for (double v : w.particles().z) z += v;
    return z / double(w.particles().size());
  };
  std::printf("pair results double vs single after %lld steps: mean height %.6e vs %.6e m\n",
              (long long)kSteps, meanHeight(one), meanHeight(single));
  CHECK(std::fabs(meanHeight(one) - meanHeight(single)) < 0.01 * 1e-3);
}

// The sums skip the in-pairs out of contact when few pairs touch (PairForceBuffer::
// sparseBelow), in a kernel of their own: the settling box, which starts with no contact and
// ends packed, in the sparse kernel always, in the dense one always, and as the engine
// chooses, on 1 and 2 threads: the same bytes.
TEST_CASE("the sparse and the dense pair kernels give the same bytes", "[world][determinism]") {
  auto m = settlingModel();
  const int saved = omp_get_max_threads();
  const int threads = GENERATE(1, 2);
  omp_set_num_threads(threads);
  World sparse(m), dense(m), chosen(m);
  coreOf(sparse).pairBuffer.sparseBelow = 2.0;  // (more than every pair touching)
  coreOf(dense).pairBuffer.sparseBelow = 0.0;
  for (World* w : {&sparse, &dense, &chosen}) {
    fill(*w);
    REQUIRE(w->resolveTimeStep().ok());
    REQUIRE(w->step(kSteps).ok());
  }
  omp_set_num_threads(saved);
  // each evaluation but the first of each list in the sparse kernel, none in the dense one;
  // the engine's choice took it in most steps of the falling box (about a tenth of its pairs
  // touch at the end), never in a list's first evaluation
  const int64_t builds = coreOf(sparse).list.builds;
  CHECK(coreOf(sparse).pairBuffer.sparseEvaluations == kSteps + 1 - builds);
  CHECK(coreOf(dense).pairBuffer.sparseEvaluations == 0);
  const int64_t chosenSparse = coreOf(chosen).pairBuffer.sparseEvaluations;
  CHECK(chosenSparse > kSteps / 2);
  CHECK(chosenSparse <= kSteps + 1 - coreOf(chosen).list.builds);  // (+1: the first forces)
  REQUIRE(sparse.stats().contacts > 300);
  checkSameState(sparse, dense);
  checkSameState(chosen, dense);
}

// The law loads a block's last history as a run where the block's contacts read consecutive
// slots, and gathers it otherwise (PairForceBuffer::historyRuns): the settling box, whose
// contacts form, break and move between steps, with the runs and with every block gathered,
// on 1 and 2 threads: the same bytes, and both ways taken in the first.
TEST_CASE("the law's history read as runs or gathered gives the same bytes",
          "[world][determinism]") {
  auto m = settlingModel();
  const int saved = omp_get_max_threads();
  const int threads = GENERATE(1, 2);
  const World runs = settledOn(m, threads);
  const World gathered =
      settledOn(m, threads, [](WorldCore& c) { c.pairBuffer.historyRuns = false; });
  omp_set_num_threads(saved);
  const PairForceBuffer& r = coreOf(runs).pairBuffer;
  const PairForceBuffer& g = coreOf(gathered).pairBuffer;
  std::printf("history blocks (%d threads): %lld runs, %lld gathered\n", threads,
              (long long)r.historyRunBlocks, (long long)r.historyGatherBlocks);
  CHECK(r.historyRunBlocks > r.historyGatherBlocks / 4);
  CHECK(r.historyGatherBlocks > 0);
  CHECK(g.historyRunBlocks == 0);
  // (on 2 threads the chunks, and so the blocks, follow the threads' measured paces)
  if (threads == 1) CHECK(g.historyGatherBlocks == r.historyRunBlocks + r.historyGatherBlocks);
  REQUIRE(runs.stats().contacts > 300);
  checkSameState(runs, gathered);
}

namespace {

// A bed of at least kPrefetchMinParticles takes the pair forces' large-bed path: the
// prefetch of the far in-pair results (PairForceBuffer::farPair, listed by the gather plan)
// and, on 1 thread too, of the partners' state (2 threads prefetch those at any size). A
// prefetch changes no value, and the far-pair lists are per
// thread of the plan: 1 and 2 threads must still give the same bytes. 34,560 spheres on a
// touching lattice (spacing = mean diameter) pressed down by strong gravity: contacts from
// the first step, and rebuilds, so the plans are made again from new contacts.
World pressedLattice(int threads) {
  constexpr int nx = 48, ny = 36, nz = 20;
  constexpr double a = 1.0e-3;
  const auto m = scenes::glassBoxModel(Vec3(nx * a, ny * a, 2 * nz * a), -2000.0, 2);
  omp_set_num_threads(threads);
  REQUIRE(omp_get_max_threads() == threads);
  World w(m);
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        w.addParticle((Vec3(i, j, k) + Vec3::Constant(0.5)) * a, 0.5 * a * (1 + 0.02 * u(rng)), 0,
                      0.05 * Vec3(u(rng), u(rng), u(rng)));
  REQUIRE(w.resolveTimeStep().ok());
  REQUIRE(w.step(150).ok());
  return w;
}

}  // namespace

TEST_CASE("a bed on the large-bed (prefetching) path is bit-identical with 1 and 2 threads",
          "[world][determinism]") {
  const int saved = omp_get_max_threads();
  World one = pressedLattice(1);
  World two = pressedLattice(2);
  omp_set_num_threads(saved);
  const WorldStats s = one.stats();
  REQUIRE(s.particles >= std::size_t(dem::kPrefetchMinParticles));
  REQUIRE(s.contacts > s.particles);  // a dense bed, not a gas
  REQUIRE(coreOf(one).list.builds > 1);
  // the far-pair lists were made, on both teams (a Morton curve over 68 chunks jumps)
  CHECK(!coreOf(one).pairBuffer.plan.farPair.empty());
  CHECK(!coreOf(two).pairBuffer.plan.farPair.empty());
  checkSameState(one, two);
}

// The pair forces split the particles between threads by each thread's measured pace
// (PairForceBuffer::threadPace), so the split of a run depends on the machine's timing. It
// must never change a result: skewed paces, forced before every step (so every plan made
// after a rebuild uses them), give the 1-thread bytes.
TEST_CASE("the pair forces' thread split changes nothing, bit for bit, however skewed",
          "[world][determinism]") {
  auto m = settlingModel();
  const int saved = omp_get_max_threads();
  World one = settledOn(m, 1);
  omp_set_num_threads(2);
  for (const std::vector<double> pace : {std::vector<double>{3.5, 0.3}, {0.3, 3.5}}) {
    World two(m);
    fill(two);
    REQUIRE(two.resolveTimeStep().ok());
    for (int64_t s = 0; s < kSteps; ++s) {
      coreOf(two).pairBuffer.plan.threadPace = pace;
      REQUIRE(two.step().ok());
    }
    // the skew moved the split: the first thread's share of the chunks is far from half
    const std::vector<int32_t>& tc = coreOf(two).pairBuffer.plan.threadChunk;
    REQUIRE(tc.size() == 3);
    const double first = double(tc[1]) / double(tc[2]);
    CHECK((pace[0] > 1.0 ? first > 0.7 : first < 0.3));
    CHECK(coreOf(two).list.builds > 3);  // plans made again, from other contacts
    // the integration and the walls follow the same skewed cut (core/thread_split.hpp)
    const std::vector<int64_t>& cut = coreOf(two).pairBuffer.plan.split.start;
    REQUIRE(cut.size() == 3);
    CHECK(cut[1] == coreOf(two).pairBuffer.plan.chunkStart[std::size_t(tc[1])]);
    CHECK(cut[2] == int64_t(two.particles().size()));
    checkSameState(one, two);
  }
  omp_set_num_threads(saved);
}

// World::step(n) does each step's first half (half-kick, drift) at the end of the step before
// it, inside the pair forces' region, when no effect runs between the steps
// (world/step_pipeline.cpp): the same operations in one sweep instead of two. Stepping one call
// at a time never does; both must give the same bytes, on 1 and 2 threads.
TEST_CASE("n steps in one call, each begun by the step before, equal n calls of one step, bit "
          "for bit", "[world][determinism]") {
  auto m = settlingModel();
  const int saved = omp_get_max_threads();
  const int threads = GENERATE(1, 2);
  omp_set_num_threads(threads);
  World fused(m), single(m);
  for (World* w : {&fused, &single}) {
    fill(*w);
    REQUIRE(w->resolveTimeStep().ok());
  }
  constexpr int64_t kCalls = 3, kStepsPerCall = kSteps / 3;
  for (int64_t c = 0; c < kCalls; ++c) REQUIRE(fused.step(kStepsPerCall).ok());
  for (int64_t s = 0; s < kCalls * kStepsPerCall; ++s) REQUIRE(single.step(1).ok());
  omp_set_num_threads(saved);
  // every step of a call but its last was begun ahead, none of the single steps
  CHECK(coreOf(fused).pipeline().stepsBegunAhead == kCalls * (kStepsPerCall - 1));
  CHECK(coreOf(single).pipeline().stepsBegunAhead == 0);
  CHECK(coreOf(fused).list.builds > 3);  // rebuilds happened in between
  REQUIRE(fused.stats().contacts > 300);
  checkSameState(fused, single);
}

// On a bed that fits in the caches, only the chunks with a partner in the other thread's run
// prefetch their partners' state (contact/pair_forces.cpp): the plan marks exactly those
// chunks, and a chunk away from the cut is not marked.
TEST_CASE("a 2-thread plan marks the chunks whose pairs reach into the other thread's run",
          "[world][threads]") {
  auto m = settlingModel();
  const int saved = omp_get_max_threads();
  World two = settledOn(m, 2);
  omp_set_num_threads(saved);
  const PairPlan& b = coreOf(two).pairBuffer.plan;
  const NeighborList& nl = coreOf(two).list;
  REQUIRE(b.planThreads == 2);
  const std::size_t nc = b.chunkStart.size() - 1;
  REQUIRE(nc >= 4);
  REQUIRE(b.chunkCrosses.size() == nc);
  const auto chunkOf = [&](int32_t i) {
    return std::size_t(std::upper_bound(b.chunkStart.begin(), b.chunkStart.end(), i) -
                       b.chunkStart.begin()) - 1;
  };
  const auto threadOf = [&](std::size_t c) { return c < std::size_t(b.threadChunk[1]) ? 0 : 1; };
  std::vector<uint8_t> crosses(nc, 0);
  nl.forEachPair([&](std::size_t, int32_t i, int32_t j) {
    crosses[chunkOf(i)] |= uint8_t(threadOf(chunkOf(i)) != threadOf(chunkOf(j)));
  });
  CHECK(std::vector<uint8_t>(b.chunkCrosses) == crosses);
  INFO("chunks " << nc << ", cut at chunk " << b.threadChunk[1]);
  CHECK(std::count(crosses.begin(), crosses.end(), 1) >= 1);  // the chunks at the cut
  CHECK(std::count(crosses.begin(), crosses.end(), 0) >= 1);  // a chunk away from it
}

// The contact history of a step is kept where the thread that evaluated the contact wrote
// it (contact/pair_history.hpp). When the thread count changes between steps, the thread
// split moves, and chunks read their last history from another thread's block, or from two
// (the copy path of lastHistoryOf): still the same numbers.
TEST_CASE("changing the thread count between steps changes nothing, bit for bit",
          "[world][determinism][history]") {
  auto m = settlingModel();
  const int saved = omp_get_max_threads();
  World steady = settledOn(m, 1);
  World switching(m);
  fill(switching);
  REQUIRE(switching.resolveTimeStep().ok());
  for (int64_t done = 0; done < kSteps; done += 150) {
    omp_set_num_threads(int(done / 150 % 2) + 1);  // 1, 2, 1, 2, ...
    REQUIRE(switching.step(150).ok());
  }
  omp_set_num_threads(saved);
  REQUIRE(steady.stats().contacts > 300);
  checkSameState(steady, switching);
}

TEST_CASE("2N steps equal N steps, a checkpoint save and load, and N steps, bit for bit",
          "[world][restart]") {
  auto m = settlingModel();
  const std::filesystem::path dir = std::filesystem::path(DEM_BINARY_DIR) / "tests" / "tmp";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "restart_identity.ckpt").string();

  World straight(m);
  fill(straight);
  REQUIRE(straight.resolveTimeStep().ok());
  REQUIRE(straight.step(kSteps).ok());
  REQUIRE(straight.saveCheckpoint(file).ok());
  // the saved state has tangential and rolling history, at pairs and at walls
  bool pairHistory = false;
  for (double v : coreOf(straight).historyByIds().data) pairHistory |= v != 0.0;
  REQUIRE(pairHistory);
  REQUIRE(straight.stats().wallContacts > 0);
  REQUIRE(straight.step(kSteps).ok());

  Result<World> loaded = World::loadCheckpoint(m, file);
  REQUIRE(loaded.ok());
  World& resumed = *loaded;
  CHECK(resumed.stepCount() == kSteps);
  REQUIRE(resumed.step(kSteps).ok());

  CHECK(resumed.stepCount() == straight.stepCount());
  CHECK(resumed.time() == straight.time());
  CHECK(resumed.dt() == straight.dt());
  // compared by id: the load-time rebuild may sort particles at another step
  CHECK(test::bytesById(resumed.particles()) == test::bytesById(straight.particles()));
  std::filesystem::remove(file);
}

TEST_CASE("a version 1 checkpoint (with the inverse inertia stored) loads and continues the run",
          "[world][restart]") {
  // written by the engine of commit e633ed4 (format version 1) for the 20-sphere column of
  // the settling model after 4000 steps; the CSV beside it is where that engine got to 1000
  // steps later
  const std::string data = std::string(DEM_SOURCE_DIR) + "/tests/world/data/";
  Result<World> loaded = World::loadCheckpoint(settlingModel(), data + "checkpoint_v1.ckpt");
  REQUIRE(loaded.ok());
  World& w = *loaded;
  const ParticleState& p = w.particles();
  REQUIRE(p.size() == 20);
  CHECK(w.stepCount() == 4000);
  bool pairHistory = false;  // the file carries pair history: read past the particle columns
  for (double v : coreOf(w).historyByIds().data) pairHistory |= v != 0.0;
  CHECK(pairHistory);
  REQUIRE(w.step(1000).ok());
  std::ifstream in(data + "checkpoint_v1_plus1000.csv");
  REQUIRE(in);
  std::string line;
  std::getline(in, line);  // the comment
  std::getline(in, line);  // the header
  std::vector<std::size_t> slot(20);
  for (std::size_t i = 0; i < 20; ++i) slot[std::size_t(p.id[i])] = i;
  double worstX = 0, worstW = 0;
  int rows = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    double v[7];
    char comma;
    row >> v[0];
    for (int q = 1; q < 7; ++q) row >> comma >> v[q];
    REQUIRE(row);
    const std::size_t i = slot[std::size_t(v[0])];
    worstX = std::max({worstX, std::fabs(p.x[i] - v[1]), std::fabs(p.y[i] - v[2]),
                       std::fabs(p.z[i] - v[3])});
    worstW = std::max({worstW, std::fabs(p.wx[i] - v[4]), std::fabs(p.wy[i] - v[5]),
                       std::fabs(p.wz[i] - v[6])});
    ++rows;
  }
  CHECK(rows == 20);
  // the two runs differ in the rounding of 1000 steps' pair results (double then, single
  // now) and of the derived inertia: 1e-12 m and 1e-5 rad/s measured, where a column read
  // out of place would be off by millimetres and hundreds of rad/s
  std::printf("version 1 checkpoint, 1000 steps on, against the engine that wrote it: max "
              "|dx| %.2e m, max |dw| %.2e rad/s\n", worstX, worstW);
  CHECK(worstX < 1e-9);
  CHECK(worstW < 1e-2);
}

TEST_CASE("bed measures are sums in id order: the same, bit for bit, in any slot order",
          "[world][determinism]") {
  // a restart or a re-sort at another step leaves the particles in another slot order; phi_0
  // and the mean diameter must not see it (a resumed plate drag reports them beside the
  // uninterrupted run's)
  World w(settlingModel());
  fill(w);
  REQUIRE(w.resolveTimeStep().ok());
  REQUIRE(w.step(2000).ok());
  Aabb box;
  box.lo = Vec3::Zero();
  box.hi = Vec3(13e-3, 13e-3, 40e-3);
  const PackingStats a = measurePacking(w, box, 2e-3);
  const double dA = w.particles().meanDiameter();
  ParticleState& p = coreOf(w).particles;
  std::vector<int32_t> order(p.size());
  std::iota(order.rbegin(), order.rend(), 0);  // reversed
  std::mt19937 rng(3);
  std::shuffle(order.begin(), order.begin() + std::ptrdiff_t(order.size() / 2), rng);
  p.permute(order);
  coreOf(w).invalidate();
  const PackingStats b = measurePacking(w, box, 2e-3);
  CHECK(a.phi > 0.3);  // a bed formed
  CHECK(std::memcmp(&a.phi, &b.phi, sizeof(double)) == 0);
  CHECK(std::memcmp(&a.phiUnderSurface, &b.phiUnderSurface, sizeof(double)) == 0);
  CHECK(std::memcmp(&a.surface, &b.surface, sizeof(double)) == 0);
  const double dB = w.particles().meanDiameter();
  CHECK(std::memcmp(&dA, &dB, sizeof(double)) == 0);
}

TEST_CASE("the stats' contact energy sums in id order: the same, bit for bit, in any slot order",
          "[world][determinism]") {
  // the pair terms go by owner id and partner id; the wall candidates are collected in slot
  // order, so their terms must be put in id order too, or a restart moves the last bits.
  // Beads pressed into the floor and apart from each other: the energy is the wall terms'.
  auto m = std::make_shared<Model>(*settlingModel());
  m->neighbor.sortEvery = 0;  // keep the slot order this test sets
  World w(m);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) {
      const double r = 0.5e-3 * (1 + 0.1 * u(rng));
      // overlaps from 1e-8 to 1e-5 m: terms of many magnitudes, whose sum the order changes
      const double overlap = 1e-8 * std::pow(10.0, 3 * u(rng));
      w.addParticle(Vec3((i + 0.6) * 1.25e-3, (j + 0.6) * 1.25e-3, r - overlap), r, 0,
                    Vec3::Zero());
    }
  REQUIRE(w.resolveTimeStep().ok());
  REQUIRE(w.step(1).ok());
  const WorldStats a = w.stats();
  REQUIRE(a.wallContacts == 100);
  REQUIRE(a.contacts == 0);
  WorldCore& c = coreOf(w);
  c.removeParticlesIf(std::vector<char>(c.particles.size(), 0));  // carries the history out
  std::vector<int32_t> order(c.particles.size());
  std::iota(order.rbegin(), order.rend(), 0);  // reversed
  std::mt19937 shuffle(5);
  std::shuffle(order.begin(), order.begin() + std::ptrdiff_t(order.size() / 2), shuffle);
  c.particles.permute(order);
  c.rebuild();
  REQUIRE(c.listValid);
  const WorldStats b = w.stats();
  CHECK(b.wallContacts == 100);
  CHECK(std::memcmp(&a.elasticContact, &b.elasticContact, sizeof(double)) == 0);
  CHECK(std::memcmp(&a.kineticTranslational, &b.kineticTranslational, sizeof(double)) == 0);
}

// Each chunk's owned part (its walls' forces, the closing half-kick and the next drift) runs in
// the chunk loop once its particles are complete, or after the barrier where one of them is
// summed there (PairPlan::ownedChunk): the settling box, whose walls touch particles
// in both kinds of chunk, with the owned part in the loop and with all of it after the
// barrier, on 1 and 2 threads: the same bytes, and on 2 threads both ways taken.
TEST_CASE("the owned part in the chunk loop or after the barrier gives the same bytes",
          "[world][determinism]") {
  auto m = settlingModel();
  const int saved = omp_get_max_threads();
  const int threads = GENERATE(1, 2);
  const World inLoop = settledOn(m, threads);
  const World after =
      settledOn(m, threads, [](WorldCore& c) { c.pipeline().ownedInLoop = false; });
  omp_set_num_threads(saved);
  const StepPipeline& l = coreOf(inLoop).pipeline();
  const StepPipeline& a = coreOf(after).pipeline();
  std::printf("owned calls (%d threads): %lld in the loop, %lld after the barrier; %lld "
              "after it only\n",
              threads, (long long)l.ownedCallsInLoop, (long long)l.ownedCallsAfter,
              (long long)a.ownedCallsAfter);
  // the box's 2000 particles are 4 chunks: on 1 thread every chunk's part runs in the loop
  // (in one run), on 2 the chunks at the cut run theirs after the barrier
  CHECK(l.ownedCallsInLoop >= kSteps);
  if (threads == 1) CHECK(l.ownedCallsAfter == 0);
  if (threads == 2) CHECK(l.ownedCallsAfter >= kSteps);
  CHECK(a.ownedCallsInLoop == 0);
  CHECK(a.ownedCallsAfter >= kSteps);
  REQUIRE(inLoop.stats().contacts > 300);
  REQUIRE(inLoop.stats().wallContacts > 50);
  checkSameState(inLoop, after);
}
