// libFuzzer target: the checkpoint reader (World::loadCheckpoint). The input is a checkpoint's
// body: the harness adds the magic and a valid checksum, so the fuzzer gets past them and
// reaches the reader's own checks (inputs whose first byte is 0xff are used raw instead, to
// test the header and checksum paths). Never a crash, an abort or a sanitizer report.
// With DEM_FUZZ_STEP=1 a checkpoint that loads is also stepped twice (whatever the reader
// accepts should be safe to run); off by default, since it fuzzes the step rather than the
// reader. A loaded particle with a huge finite velocity is what stepping finds: CellGrid::build
// clamps the cell count in double before it becomes an int, so such a particle widens the
// cells instead of overflowing (neighbor/cell_grid.cpp).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "dem/world.hpp"
#include "fuzz_models.hpp"
#include "io/binary_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const auto model = dem::fuzz::checkpointModel();
  std::string bytes;
  if (size > 0 && data[0] == 0xff) {
    bytes.assign(reinterpret_cast<const char*>(data + 1), size - 1);
  } else {
    bytes = "DEMCKPT1";
    bytes.append(reinterpret_cast<const char*>(data), size);
    const uint64_t sum = dem::io::fnv1a64(bytes.data(), bytes.size());
    bytes.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  }
  const char* dir = std::getenv("TMPDIR");
  const std::string path =
      std::string(dir ? dir : "/tmp") + "/dem_fuzz_ckpt_" + std::to_string(::getpid());
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
  auto w = dem::World::loadCheckpoint(model, path);
  std::remove(path.c_str());
  if (!w.ok()) {
    if (w.error().message.empty()) __builtin_trap();
    return 0;
  }
  static const bool stepIt = std::getenv("DEM_FUZZ_STEP") != nullptr;
  if (stepIt) (void)w->step(2);  // may fail (an Error), must not crash
  return 0;
}
