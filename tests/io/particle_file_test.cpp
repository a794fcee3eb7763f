// The plain particle file: CSV and whitespace columns, comments and a header, errors that name
// the line and column, and a writer whose output reads back to the same doubles.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "dem/particle_file.hpp"
#include "dem/world.hpp"

using namespace dem;

namespace {

MaterialTable twoMaterials() {
  MaterialTable t;
  t.add({"glass", 2610});
  t.add({"wall", 0});
  return t;
}

std::shared_ptr<Model> boxModel() {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2610});
  m->materials.add({"steel", 7800});
  PairParams p;
  p.kn = 1e5;
  p.e = 0.9;
  m->materials.setPair(g, g, p);
  m->materials.setPair(g, 1, p);
  m->materials.setPair(1, 1, p);
  m->timeStep.dt = 1e-6;
  m->container = Aabb{Vec3(0, 0, 0), Vec3(0.01, 0.01, 0.01)};
  return m;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("a CSV file with a header, comments and velocities is read in SI", "[io]") {
  const MaterialTable t = twoMaterials();
  const std::string text =
      "# a bed\n"
      "x,y,z,radius,vx,vy,vz,material\n"
      "\n"
      "0.001, 0.002, 0.003, 0.0004, 0.1, -0.2, 0.3, glass   # trailing comment\n"
      "1e-3,2e-3,5e-3,4.5e-4,0,0,0,glass\n";
  auto r = io::parseParticleText(text, "bed.csv", t, -1);
  INFO((r.ok() ? std::string() : r.error().message));
  REQUIRE(r.ok());
  REQUIRE(r->size() == 2);
  const io::ParticleRecord& a = (*r)[0];
  CHECK(a.position == Vec3(0.001, 0.002, 0.003));
  CHECK(a.radius == 0.0004);
  CHECK(a.velocity == Vec3(0.1, -0.2, 0.3));
  CHECK(a.material == 0);
  CHECK(a.line == 4);
  CHECK((*r)[1].position.z() == 5e-3);
  CHECK((*r)[1].radius == 4.5e-4);
}

TEST_CASE("whitespace columns without a header take the bed's material", "[io]") {
  const MaterialTable t = twoMaterials();
  auto r = io::parseParticleText("0 0 0 0.001\n\t1  2 3\t0.002\n", "bed.txt", t, 0);
  REQUIRE(r.ok());
  REQUIRE(r->size() == 2);
  CHECK((*r)[1].position == Vec3(1, 2, 3));
  CHECK((*r)[1].radius == 0.002);
  CHECK((*r)[1].velocity == Vec3::Zero());
  CHECK((*r)[1].material == 0);
}

TEST_CASE("a bad line is reported with its file, number and column", "[io]") {
  const MaterialTable t = twoMaterials();
  auto bad = io::parseParticleText("# c\n0 0 0 0.001\n0 abc 0 0.001\n", "bed.txt", t, 0);
  REQUIRE_FALSE(bad.ok());
  CHECK(contains(bad.error().message, "bed.txt:3: column 2 (y): expected a finite number, got 'abc'"));
  auto cols = io::parseParticleText("0,0,0,0.001\n0,0,0\n", "bed.csv", t, 0);
  REQUIRE_FALSE(cols.ok());
  CHECK(contains(cols.error().message, "bed.csv:2: expected 4 columns as on line 1, got 3"));
  auto radius = io::parseParticleText("0 0 0 -0.001\n", "bed.txt", t, 0);
  REQUIRE_FALSE(radius.ok());
  CHECK(contains(radius.error().message, "bed.txt:1: column 4 (radius): expected a radius > 0"));
  auto mat = io::parseParticleText("0 0 0 0.001 steel\n", "bed.txt", t, 0);
  REQUIRE_FALSE(mat.ok());
  CHECK(contains(mat.error().message, "bed.txt:1: column 5 (material): expected a material name"));
  auto wall = io::parseParticleText("0 0 0 0.001 wall\n", "bed.txt", t, 0);
  REQUIRE_FALSE(wall.ok());
  CHECK(contains(wall.error().message, "expected a particle material"));
  auto header = io::parseParticleText("x,y,radius\n", "bed.csv", t, 0);
  REQUIRE_FALSE(header.ok());
  CHECK(contains(header.error().message, "bed.csv:1: expected a header"));
  auto noMat = io::parseParticleText("0 0 0 0.001\n", "bed.txt", t, -1);
  REQUIRE_FALSE(noMat.ok());
  CHECK(contains(noMat.error().message, "bed.txt:1: material: the file has no material column"));
}

TEST_CASE("the writer's file reads back to the same particles, in id order", "[io]") {
  auto m = boxModel();
  World w(m);
  // values with no short decimal form, to catch any loss of precision
  w.addParticle(Vec3(1.0 / 3.0 * 1e-2, 2e-3, 7e-3), 0.3e-3 + 1e-19, 1, Vec3(0.1 / 3.0, 0, -1));
  w.addParticle(Vec3(5e-3, 5e-3, 5e-3), 0.4e-3, 0, Vec3(0, 2.0 / 7.0, 0));
  const std::filesystem::path dir = std::filesystem::path(DEM_BINARY_DIR) / "tests" / "io_particle_tmp";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bed.csv").string();
  REQUIRE(io::writeParticleFile(path, w).ok());
  auto back = io::readParticleFile(path, m->materials, -1);
  INFO((back.ok() ? std::string() : back.error().message));
  REQUIRE(back.ok());
  REQUIRE(back->size() == 2);
  CHECK((*back)[0].position == Vec3(1.0 / 3.0 * 1e-2, 2e-3, 7e-3));
  CHECK((*back)[0].radius == 0.3e-3 + 1e-19);
  CHECK((*back)[0].velocity == Vec3(0.1 / 3.0, 0, -1));
  CHECK((*back)[0].material == 1);
  CHECK((*back)[1].velocity.y() == 2.0 / 7.0);
  CHECK((*back)[1].material == 0);

  // the file bed adds them to a fresh world
  World w2(m);
  FileBedSpec spec;
  spec.path = path;
  auto n = io::addParticlesFromFile(w2, spec);
  REQUIRE(n.ok());
  CHECK(*n == 2);
  CHECK(w2.particleCount() == 2);
  CHECK(w2.particles().x[0] == 1.0 / 3.0 * 1e-2);

  // a centre outside the container is refused with its line, and nothing is added
  std::ofstream(dir / "out.txt") << "0.005 0.005 0.005 0.0004\n0.005 0.005 0.02 0.0004\n";
  World w3(m);
  spec.path = (dir / "out.txt").string();
  spec.material = 0;
  auto outside = io::addParticlesFromFile(w3, spec);
  REQUIRE_FALSE(outside.ok());
  CHECK(contains(outside.error().message, "out.txt:2: x y z: expected a centre inside the container"));
  CHECK(w3.particleCount() == 0);
  // a missing file names the path
  spec.path = (dir / "missing.csv").string();
  auto missing = io::addParticlesFromFile(w3, spec);
  REQUIRE_FALSE(missing.ok());
  CHECK(contains(missing.error().message, "missing.csv: cannot open"));
}
