// A tool's force CSV (ToolSpec::report): its rows are the impulse-consistent means of the
// wrench, a run resumed from a checkpoint writes the same bytes as one never interrupted, and
// no file at the path is changed before the run that replaces it begins.
#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "scenes/tool_scenes.hpp"
#include "tool/mesh_files.hpp"

using namespace dem;

namespace {

constexpr double kDt = 2e-6;
constexpr double kRate = 5000.0;  // Hz: a row every 100 steps

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void spit(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The ramping sheet through a few hundred particles poured on it, reporting to `csv`.
ToolSpec sheet(const std::string& csv) {
  ToolSpec a = scenes::rampingSheet();
  a.report.csv = csv;
  a.report.rate = kRate;
  return a;
}

void pour(World& w) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 300; ++k)
    w.addParticle(Vec3(0.012 * u(rng), 0.012 * u(rng), 0.01 + 0.004 * (k / 50) + 0.001 * u(rng)),
                  7e-4 + 1e-4 * u(rng), 0, Vec3(0, 0, -0.3));
}

std::vector<std::vector<double>> rows(const std::string& text, std::string* header) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, *header);
  std::vector<std::vector<double>> out;
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::istringstream cells(line);
    std::string c;
    while (std::getline(cells, c, ',')) r.push_back(std::stod(c));
    out.push_back(r);
  }
  return out;
}

}  // namespace

TEST_CASE("a tool's CSV holds a row every 1/rate s, the mean wrench over its window",
          "[tool][report]") {
  const std::string csv = test::scratchDir("report") + "/means.csv";
  std::filesystem::remove(csv);
  auto m = scenes::toolModel(true, true, true);
  World w(m);
  pour(w);
  Result<ToolId> t = addTool(w, sheet(csv));
  REQUIRE(t.ok());
  REQUIRE(w.setTimeStep(kDt).ok());
  REQUIRE(w.step(400).ok());  // the particles reach the sheet
  std::string header;
  const std::size_t before = rows(slurp(csv), &header).size();
  REQUIRE(before == 4);
  resetToolMean(w, *t);
  REQUIRE(w.step(1200).ok());
  const ToolWrench mean = toolMeanWrench(w, *t);
  const auto r = rows(slurp(csv), &header);
  CHECK(header.rfind("time_s,point_x_m,point_y_m,point_z_m,fx_N,fy_N,fz_N,", 0) == 0);
  REQUIRE(r.size() == 16);  // 1600 steps, a row every 100
  double largest = 0.0;
  Vec3 sum = Vec3::Zero();
  for (std::size_t k = 0; k < r.size(); ++k) {
    REQUIRE(r[k].size() == 16);
    CHECK(r[k][0] == Approx(double(k + 1) * 100 * kDt).epsilon(1e-12));
    if (k >= before) sum += Vec3(r[k][4], r[k][5], r[k][6]);
    largest = std::max(largest, Vec3(r[k][4], r[k][5], r[k][6]).norm());
  }
  // the windows are equal, so the rows' mean after the reset is the run's mean over it (each
  // row printed to 10 digits)
  REQUIRE(largest > 0.0);  // the sheet carries particles
  CHECK((sum / double(r.size() - before) - mean.world.force).norm() < 1e-8 * largest);
}

TEST_CASE("a tool's CSV continues from a checkpoint to the bytes of an uninterrupted run, and "
          "an earlier file is untouched until the run that replaces it begins",
          "[tool][report][checkpoint]") {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  const std::string dir = test::scratchDir("report");
  const std::string straight = dir + "/straight.csv", cut = dir + "/cut.csv";
  const std::string ckpt = dir + "/report.ckpt";
  auto m = scenes::toolModel(true, true, true);
  {
    std::filesystem::remove(straight);
    World w(m);
    pour(w);
    REQUIRE(addTool(w, sheet(straight)).ok());
    REQUIRE(w.setTimeStep(kDt).ok());
    REQUIRE(w.step(1650).ok());
  }
  // an earlier run's file at the path: opening the report keeps it, the first step replaces it
  spit(cut, "an earlier run's rows\n");
  {
    World w(m);
    pour(w);
    REQUIRE(addTool(w, sheet(cut)).ok());
    CHECK(slurp(cut) == "an earlier run's rows\n");
    REQUIRE(w.setTimeStep(kDt).ok());
    REQUIRE(w.step(850).ok());
    REQUIRE(w.saveCheckpoint(ckpt).ok());
    REQUIRE(w.step(300).ok());  // rows past the checkpoint, as a run stopped later leaves them
  }
  const std::string atStop = slurp(cut);
  REQUIRE(atStop.size() > slurp(straight).size() / 2);
  // loading re-adds the tool, which opens its report on the file: nothing may be lost before
  // the saved length is known
  Result<World> w = World::loadCheckpoint(m, ckpt, [&](World& x) {
    REQUIRE(addTool(x, sheet(cut)).ok());
    CHECK(slurp(cut) == atStop);
  });
  REQUIRE(w.ok());
  REQUIRE(w->step(800).ok());
  CHECK(slurp(cut) == slurp(straight));
  omp_set_num_threads(threads);
}
