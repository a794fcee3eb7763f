// The output effect writes snapshots, series rows and checkpoints at its configured step
// intervals, and the series rows are complete, finite and physically right.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "dem/world.hpp"
#include "io/binary_io.hpp"
#include "output/output_effect.hpp"
#include "output/series_writer.hpp"

using namespace dem;
namespace fs = std::filesystem;

namespace {

// particles in free flight (no gravity, far apart): the kinetic energy is known exactly
std::shared_ptr<Model> freeFlightModel() {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2500});
  PairParams pp;
  pp.kn = 1e4;
  pp.e = 0.9;
  m->materials.setPair(g, g, pp);
  m->timeStep.dt = 1e-6;
  return m;
}

std::string freshDir(const std::string& name) {
  const fs::path d = fs::path(DEM_BINARY_DIR) / "test-output" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<double> fields(const std::string& row) {
  std::vector<double> v;
  std::stringstream s(row);
  for (std::string f; std::getline(s, f, ',');) {
    char* end = nullptr;
    v.push_back(std::strtod(f.c_str(), &end));
    if (end != f.c_str() + f.size()) v.back() = NAN;  // not a whole number
  }
  return v;
}

int countFiles(const std::string& dir, const std::string& ext) {
  int n = 0;
  for (auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ext;
  return n;
}

}  // namespace

TEST_CASE("the output effect writes at its step intervals", "[output]") {
  OutputSpec spec;
  spec.vtuInterval = 10e-6;        // 10 steps
  spec.seriesInterval = 5e-6;      // 5 steps
  spec.checkpointInterval = 20e-6;  // 20 steps
  auto model = freeFlightModel();
  const std::string dir = freshDir("output_effect_intervals");
  World w(model);
  const double r = 0.5e-3;
  for (int k = 0; k < 6; ++k) w.addParticle(Vec3(0.01 * k, 0, 0), r, 0, Vec3(0.1 * (k + 1), 0, 0));
  REQUIRE(w.resolveTimeStep().ok());
  auto e = std::make_unique<output::OutputEffect>(dir, spec);
  output::OutputEffect* out = e.get();
  w.addEffect(std::move(e));
  const int64_t steps = 100;
  REQUIRE(out->begin(w, steps).ok());
  CHECK(out->vtuEvery() == 10);
  CHECK(out->seriesEvery() == 5);
  CHECK(out->checkpointEvery() == 20);
  REQUIRE(w.step(steps).ok());
  REQUIRE(out->status().ok());
  REQUIRE(out->finish().ok());

  // snapshots at steps 0, 10, ..., 100; the last step already had one
  CHECK(countFiles(dir, ".vtu") == 11);
  CHECK(out->snapshots() == 11);
  CHECK(fs::exists(fs::path(dir) / output::snapshotName(10)));
  // checkpoints at 20, 40, 60, 80: the last step is the host's final checkpoint
  CHECK(out->checkpointsWritten() == 4);
  CHECK(fs::exists(fs::path(dir) / output::kRunCheckpoint));
  // the collection lists the 11 snapshots with their times
  auto pvd = io::readFile((fs::path(dir) / output::kPvdFile).string());
  REQUIRE(pvd.ok());
  int entries = 0;
  for (std::size_t at = 0; (at = pvd->find("<DataSet ", at)) != std::string::npos; ++at) ++entries;
  CHECK(entries == 11);
  CHECK(pvd->find("file=\"particles_000010.vtu\"") != std::string::npos);

  // series rows at 0, 5, ..., 100: header + 21 rows, each complete and finite
  const auto rows = lines((fs::path(dir) / output::kSeriesFile).string());
  REQUIRE(rows.size() == 22);
  CHECK(rows[0] == output::seriesHeader());
  double ke = 0.0;
  for (int k = 0; k < 6; ++k)
    ke += 0.5 * 2500 * 4.0 / 3.0 * std::numbers::pi * r * r * r * std::pow(0.1 * (k + 1), 2);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    INFO(rows[i]);
    const auto f = fields(rows[i]);
    REQUIRE(f.size() == 9);
    for (double v : f) CHECK(std::isfinite(v));
    CHECK(f[1] == double(5 * (i - 1)));            // step
    CHECK(f[0] == Approx(5e-6 * (i - 1)).margin(1e-15));  // time
    CHECK(f[2] == Approx(ke).epsilon(1e-8));       // translational kinetic energy
    CHECK(f[3] == 0.0);
    CHECK(f[4] == 0.0);                            // no contacts
    CHECK(f[8] == Approx(0.6).epsilon(1e-9));      // max speed
  }
}

TEST_CASE("a resumed series is cut back to its checkpointed length", "[output]") {
  const std::string dir = freshDir("series_resume");
  const std::string path = dir + "/s.csv";
  output::SeriesWriter s;
  REQUIRE(s.create(path).ok());
  WorldStats st;
  st.step = 1;
  REQUIRE(s.append(st).ok());
  const uint64_t mark = s.bytes();
  st.step = 2;
  REQUIRE(s.append(st).ok());
  s.close();
  // a torn row as a crash might leave it
  { std::ofstream(path, std::ios::app) << "0.1,3,"; }
  output::SeriesWriter t;
  REQUIRE(t.resume(path, mark).ok());
  CHECK(t.rows() == 1);
  st.step = 7;
  REQUIRE(t.append(st).ok());
  t.close();
  const auto rows = lines(path);
  REQUIRE(rows.size() == 3);
  CHECK(fields(rows[1])[1] == 1.0);
  CHECK(fields(rows[2])[1] == 7.0);
  CHECK_FALSE(t.resume(dir + "/missing.csv", 10).ok());
  CHECK_FALSE(t.resume(path, 1 << 20).ok());
}
