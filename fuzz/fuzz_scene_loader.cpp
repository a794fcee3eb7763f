// libFuzzer target: the YAML scene loader (loadModelFromString). Any input must give a Model
// or an Error value: never a crash, an abort, an uncaught exception or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <string>

#include "dem/model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto m = dem::loadModelFromString(text, "fuzz.yaml");
  // an error must say something
  if (!m.ok() && m.error().message.empty()) __builtin_trap();
  return 0;
}
