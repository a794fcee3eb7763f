// A World decomposed over MPI ranks (dem/mpi.hpp) steps the same bits as the same World in
// one process: a box of 1,152 polydisperse beads thrown about under gravity (friction,
// rolling, walls), stepped while beads cross the slabs' boundaries, its state gathered by id
// every 500 steps and compared byte for byte (positions, velocities, spins, forces, torques)
// with the single-process World's, on 1 and 2 OpenMP threads a rank; and the refusals: too
// many ranks for the container, an effect that does not run decomposed. Run by ctest under
// mpirun with 1 to 4 ranks; exits 1 on any failure.
#include <mpi.h>
#include <omp.h>

#include <cstdio>
#include <memory>
#include <string>
#include <set>
#include <vector>

#include "dem/mpi.hpp"
#include "dem/world.hpp"
#include "scenes/bead_box.hpp"
#include "world/state_bytes.hpp"

using namespace dem;

namespace {

// 24 x 6 x 12 mm: four slabs of 6 mm hold the cutoff (a largest diameter of 1.05 mm plus
// the skin) several times over
const Aabb kBox{Vec3::Zero(), Vec3(24e-3, 6e-3, 12e-3)};

World makeBed() {
  World w(scenes::beadModel(1e5, 0.5, kBox));
  // 16 x 4 x 18 beads of 0.5 mm (+-5%) 1.4 mm apart, up to 0.5 m/s each way: they fly
  // across the slabs and settle in heaps
  scenes::latticeBed(w, 16, 4, 18, 0.5e-3, 1.4e-3, Vec3(0.3e-3, 0.3e-3, 0.3e-3), 0.1e-3, 0.5, 35);
  if (!w.resolveTimeStep().ok()) std::abort();
  return w;
}

// the slab (of `ranks` equal ones along x) each bead is in, by id
std::vector<int> slabsOf(const ParticleState& p, int ranks) {
  std::vector<int> s(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int k = int(p.x[i] / (kBox.hi.x() / ranks));
    s[std::size_t(p.id[i])] = std::min(std::max(k, 0), ranks - 1);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int failures = 0;
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    // the single-process World on rank 0 alone (the others would only repeat it)
    World serial = makeBed(), split = makeBed();
    if (Status s = decompose(split, MPI_COMM_WORLD); !s) {
      if (rank == 0) std::printf("decompose: %s\n", s.error().message.c_str());
      ++failures;
      break;
    }
    if (decompose(split, MPI_COMM_WORLD).ok()) {  // a second time: refused, nothing changed
      if (rank == 0) std::printf("a World decomposed twice was not refused\n");
      ++failures;
    }
    const std::vector<int> startSlab = slabsOf(serial.particles(), ranks);  // (before a step)
    int crossed = 0;
    // 2,000 steps on one thread a rank, 1,000 on two (hybrid)
    for (int block = 1; block <= (threads == 1 ? 4 : 2); ++block) {
      if ((rank == 0 && !serial.step(500).ok()) || !split.step(500).ok()) {
        if (rank == 0) std::printf("threads %d: a step failed\n", threads);
        ++failures;
        break;
      }
      const ParticleState all = gatherParticles(split, MPI_COMM_WORLD, 0);
      if (rank != 0) continue;
      const bool same = all.size() == serial.particleCount() &&
                        test::bytesById(all) == test::bytesById(serial.particles());
      const std::vector<int> now = slabsOf(serial.particles(), ranks);
      crossed = 0;
      for (std::size_t k = 0; k < now.size(); ++k) crossed += now[k] != startSlab[k];
      std::printf("ranks %d, threads %d, step %lld: %zu beads gathered, %s; %d beads in another "
                  "slab than at the start; this rank %zu own, %zu ghosts, %lld rebuilds\n",
                  ranks, threads, (long long)split.stepCount(), all.size(),
                  same ? "the same bytes as one process" : "DIFFERENT from one process", crossed,
                  split.ownedCount(), split.particleCount() - split.ownedCount(),
                  (long long)split.neighborStats().rebuilds);
      if (!same) ++failures;
    }
    // the beads did cross (else the test would not test migration)
    if (rank == 0 && ranks > 1 && crossed < 10) {
      std::printf("only %d beads changed slab: the scene does not exercise migration\n", crossed);
      ++failures;
    }
  }
  // refusals, the same on every rank: slabs narrower than the cutoff (a 1.6 mm box in x for
  // beads of 1 mm and 2 ranks or more), and an effect that runs on one rank only
  {
    World narrow(scenes::beadModel(1e5, 0.5, Aabb{Vec3::Zero(), Vec3(1.6e-3, 6e-3, 6e-3)}));
    narrow.addParticle(Vec3(0.8e-3, 3e-3, 3e-3), 0.5e-3, 0);
    const Status s = decompose(narrow, MPI_COMM_WORLD);
    const bool refused = !s.ok() && s.error().message.find("narrower than the cutoff") !=
                                        std::string::npos;
    if (ranks > 1 && !refused) {
      std::printf("a slab narrower than the cutoff was not refused\n");
      ++failures;
    }
    if (ranks == 1 && !s.ok()) {
      std::printf("one rank refused: %s\n", s.error().message.c_str());
      ++failures;
    }
  }
  {
    struct Probe : Effect {
      std::string name() const override { return "probe"; }
      uint32_t phases() const override { return kPhaseEndOfStep; }
    };
    World w = makeBed();
    w.addEffect(std::make_unique<Probe>());
    const Status s = decompose(w, MPI_COMM_WORLD);
    if (s.ok() || s.error().message.find("effect 'probe' does not run decomposed") ==
                      std::string::npos) {
      std::printf("an effect that does not run decomposed was not refused\n");
      ++failures;
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, &failures, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  MPI_Finalize();
  return failures == 0 ? 0 : 1;
}
