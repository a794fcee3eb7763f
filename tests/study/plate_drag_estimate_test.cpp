// The cost estimate's calibration block (engine/study/plate_drag_estimate.cpp) is a bed at
// rest: its contacts neither open nor multiply while it is timed, and it has about a settled
// bed's coordination. A block that burst apart or kept colliding would time another problem
// than the drag it stands for (the earlier moving block measured up to 2x a drag's speed).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "dem/studies/plate_drag.hpp"

namespace {
const std::string kScene = std::string(DEM_SOURCE_DIR) + "/tests/study/tiny_scene.yaml";
}

TEST_CASE("the estimate's calibration block is a bed at rest whose contacts last") {
  auto cfg = dem::loadPlateDragConfig(kScene);
  REQUIRE(cfg.ok());
  auto e = dem::estimatePlateDrag(*cfg, 1);
  REQUIRE(e.ok());
  // the bed's sizes, from the scene's uniform 2.8-3.2 mm
  CHECK(e->bed.count == 700);
  CHECK(e->bed.dMedian == Approx(3.0e-3).epsilon(1e-12));
  // the scene has 700 particles: the block is at least 4,000, about a cube
  CHECK(e->calibrationParticles >= 4000);
  CHECK(e->calibrationParticles < 4500);
  const double n = double(e->calibrationParticles);
  const double zBefore = 2.0 * double(e->calibrationContactsBefore) / n;
  const double zAfter = 2.0 * double(e->calibrationContactsAfter) / n;
  INFO("Z before " << zBefore << ", after " << zAfter);
  // four in-layer neighbours inside, three or two at the walls (16 x 16 layers: 3.75)
  CHECK(zBefore > 3.5);
  CHECK(zBefore <= 4.0);
  CHECK(e->calibrationContactsAfter == e->calibrationContactsBefore);
  CHECK(e->measuredParticleStepsPerSecond > 0.0);
  CHECK(e->projectedSeconds > 0.0);
}

TEST_CASE("through a prepared bed the estimate is of one drag of the bed's particles") {
  auto cfg = dem::loadPlateDragConfig(kScene);
  REQUIRE(cfg.ok());
  auto own = dem::estimatePlateDrag(*cfg, 1);
  REQUIRE(own.ok());
  REQUIRE(own->prepareSteps > 0);
  // a bed folder whose bed.json says 1234 particles (the scene pours 700)
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(DEM_BINARY_DIR) / "estimate_prepared_bed";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "bed.json") << "{\n  \"particles\": 1234\n}\n";
  auto e = dem::estimatePlateDrag(*cfg, 1, dir.string());
  REQUIRE(e.ok());
  CHECK(e->particles == 1234);
  CHECK(e->prepareSteps == 0);
  CHECK(e->dragSteps == own->dragSteps);
  // one drag, with no preparation
  CHECK(e->particleSteps == Approx(1234.0 * double(e->dragSteps)).epsilon(1e-12));
  CHECK(e->memoryBytes == Approx(own->memoryBytes * 1234.0 / double(own->particles)));
  // a folder without a bed.json is an error naming it
  auto none = dem::estimatePlateDrag(*cfg, 1, (dir / "missing").string());
  REQUIRE_FALSE(none.ok());
  CHECK(none.error().message.find("bed.json") != std::string::npos);
}
