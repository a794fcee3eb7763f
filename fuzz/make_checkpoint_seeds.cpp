// Writes seed checkpoints for fuzz_checkpoint (bodies only: without the magic and the
// checksum, which the harness adds): a few beads in the fuzz scene at a few moments.
//   make_checkpoint_seeds OUTDIR
#include <cstdio>
#include <fstream>
#include <string>

#include "dem/world.hpp"
#include "fuzz_models.hpp"
#include "io/binary_io.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_checkpoint_seeds OUTDIR\n");
    return 2;
  }
  const std::string out = argv[1];
  auto model = dem::fuzz::checkpointModel();
  int k = 0;
  for (int n : {1, 2, 8}) {
    dem::World w(model);
    for (int i = 0; i < n; ++i)
      w.addParticle(dem::Vec3(1e-3 + 0.9e-3 * (i % 3), 1e-3 + 0.9e-3 * (i / 3 % 3), 0.6e-3 + 0.3e-3 * i),
                    0.5e-3, 0, dem::Vec3(0.01 * i, 0, 0));
    if (!w.resolveTimeStep().ok()) return 1;
    for (int steps : {0, 500}) {
      if (!w.step(steps).ok()) return 1;
      const std::string tmp = out + "/full.ckpt";
      if (!w.saveCheckpoint(tmp).ok()) return 1;
      auto b = dem::io::readFile(tmp);
      std::remove(tmp.c_str());
      if (!b.ok()) return 1;
      const std::string body = b->substr(8, b->size() - 16);
      std::ofstream(out + "/seed" + std::to_string(k++) + ".bin", std::ios::binary) << body;
    }
  }
  std::printf("make_checkpoint_seeds: %d seeds in %s\n", k, out.c_str());
  return 0;
}
