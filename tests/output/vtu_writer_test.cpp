// The .vtu snapshot is a well-formed VTK XML UnstructuredGrid whose appended blocks hold
// exactly N particles' data, in id order, and decode back to the particle arrays.
#include <catch2/catch.hpp>

#include <cstring>
#include <map>
#include <regex>
#include <string>

#include "output/vtu_writer.hpp"

using namespace dem;
using namespace dem::output;

namespace {

ParticleState someParticles(int n) {
  ParticleState p;
  for (int k = 0; k < n; ++k) {
    // ids in reverse slot order, so id order differs from slot order
    const std::size_t s = p.add(n - 1 - k, 0.1 * k, -0.2 * k, 0.3 + k, 1e-3 * (k + 1), 2600, k % 2);
    p.vx[s] = k;
    p.wz[s] = -k;
    p.fy[s] = 0.5 * k;
  }
  return p;
}

// attribute of an element's start tag
std::string attr(const std::string& tag, const std::string& name) {
  std::smatch m;
  std::regex re(" " + name + "=\"([^\"]*)\"");
  return std::regex_search(tag, m, re) ? m[1].str() : std::string("<missing>");
}

struct ParsedArray {
  std::string type, name;
  int components = 1;
  uint64_t offset = 0;
};

std::vector<ParsedArray> dataArrays(const std::string& xml) {
  std::vector<ParsedArray> out;
  std::regex re("<DataArray[^>]*>");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator(); ++it) {
    const std::string tag = it->str();
    ParsedArray a;
    a.type = attr(tag, "type");
    a.name = attr(tag, "Name");
    const std::string nc = attr(tag, "NumberOfComponents");
    a.components = nc == "<missing>" ? 1 : std::stoi(nc);
    const std::string off = attr(tag, "offset");
    a.offset = off == "<missing>" ? ~0ull : std::stoull(off);
    out.push_back(a);
  }
  return out;
}

std::size_t typeSize(const std::string& t) {
  if (t == "Float64" || t == "Int64" || t == "UInt64") return 8;
  if (t == "Int32" || t == "Float32") return 4;
  if (t == "UInt8") return 1;
  return 0;
}

}  // namespace

TEST_CASE("base64 follows RFC 4648, including padding", "[output]") {
  CHECK(base64("") == "");
  CHECK(base64("M") == "TQ==");
  CHECK(base64("Ma") == "TWE=");
  CHECK(base64("Man") == "TWFu");
  CHECK(base64("foobar") == "Zm9vYmFy");
  CHECK(base64(std::string("\xff\x00\x10", 3)) == "/wAQ");
}

TEST_CASE("a particle .vtu parses and its appended blocks hold N particles", "[output]") {
  const int n = 7;
  const ParticleState p = someParticles(n);
  const std::string xml = particleVtu(p, VtuEncoding::AppendedRaw);
  const std::size_t app = xml.find("<AppendedData encoding=\"raw\">");
  REQUIRE(app != std::string::npos);
  const std::string head = xml.substr(0, app);
  CHECK(head.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\"", 0) == 0);
  CHECK(head.find("header_type=\"UInt64\"") != std::string::npos);
  CHECK(head.find("<Piece NumberOfPoints=\"7\" NumberOfCells=\"7\">") != std::string::npos);
  for (const char* el : {"<PointData>", "</PointData>", "<Points>", "</Points>", "<Cells>",
                         "</Cells>", "</Piece>", "</UnstructuredGrid>"})
    CHECK(head.find(el) != std::string::npos);
  CHECK(xml.size() >= 11);
  CHECK(xml.substr(xml.size() - 11) == "</VTKFile>\n");

  // the raw section: '_' then blocks of [UInt64 byte count][data], back to back
  const std::size_t us = xml.find('_', app);
  REQUIRE(us != std::string::npos);
  const std::size_t end = xml.rfind("\n  </AppendedData>");
  REQUIRE(end > us);
  const char* raw = xml.data() + us + 1;
  const uint64_t rawLen = end - (us + 1);
  const auto arrays = dataArrays(head);
  std::map<std::string, std::size_t> expected = {
      {"radius", 1}, {"velocity", 3}, {"angular_velocity", 3}, {"force", 3}, {"id", 1},
      {"material", 1}, {"<missing>", 3}, {"connectivity", 1}, {"offsets", 1}, {"types", 1}};
  REQUIRE(arrays.size() == expected.size());
  uint64_t expectOffset = 0;
  std::map<std::string, const char*> data;
  for (const ParsedArray& a : arrays) {
    INFO(a.name);
    REQUIRE(expected.count(a.name) == 1);
    CHECK(std::size_t(a.components) == expected[a.name]);
    CHECK(a.offset == expectOffset);  // blocks are contiguous, in element order
    REQUIRE(a.offset + 8 <= rawLen);
    uint64_t bytes;
    std::memcpy(&bytes, raw + a.offset, 8);
    CHECK(bytes == uint64_t(n) * a.components * typeSize(a.type));
    data[a.name] = raw + a.offset + 8;
    expectOffset = a.offset + 8 + bytes;
  }
  CHECK(expectOffset == rawLen);  // nothing missing, nothing extra

  // points and ids decode back, in id order: id k sits in slot n-1-k
  for (int k = 0; k < n; ++k) {
    double xyz[3];
    int64_t id;
    int32_t mat;
    std::memcpy(xyz, data["<missing>"] + 24 * k, 24);
    std::memcpy(&id, data["id"] + 8 * k, 8);
    std::memcpy(&mat, data["material"] + 4 * k, 4);
    const int s = n - 1 - k;
    CHECK(id == k);
    CHECK(xyz[0] == p.x[s]);
    CHECK(xyz[1] == p.y[s]);
    CHECK(xyz[2] == p.z[s]);
    CHECK(mat == p.material[s]);
    uint8_t type;
    std::memcpy(&type, data["types"] + k, 1);
    CHECK(type == 1);  // VTK_VERTEX
  }
}

TEST_CASE("the base64 .vtu carries the same blocks inline", "[output]") {
  const ParticleState p = someParticles(4);
  const std::string xml = particleVtu(p, VtuEncoding::InlineBase64);
  CHECK(xml.find("AppendedData") == std::string::npos);
  // radius block: 8-byte count (32) + 4 doubles, base64 of exactly those bytes
  std::string block(8, '\0');
  const uint64_t nb = 32;
  std::memcpy(block.data(), &nb, 8);
  for (int id = 0; id < 4; ++id) {
    const double r = p.radius[3 - id];
    block.append(reinterpret_cast<const char*>(&r), 8);
  }
  CHECK(xml.find("Name=\"radius\" format=\"binary\">\n          " + base64(block) + "\n") !=
        std::string::npos);
}

TEST_CASE("a triangle mesh .vtu has one cell per triangle and checks its input", "[output]") {
  const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  const std::vector<std::array<int32_t, 3>> t = {{0, 1, 2}, {1, 3, 2}};
  auto xml = triangleMeshVtu(v, t, {{"pressure", 1, {1.0, 2.0}}, {"traction", 3, {0, 0, 1, 0, 0, 2}}});
  REQUIRE(xml.ok());
  CHECK(xml->find("<Piece NumberOfPoints=\"4\" NumberOfCells=\"2\">") != std::string::npos);
  const auto arrays = dataArrays(*xml);
  int cellFields = 0;
  for (const auto& a : arrays) cellFields += a.name == "pressure" || a.name == "traction";
  CHECK(cellFields == 2);
  CHECK_FALSE(triangleMeshVtu(v, {{0, 1, 4}}, {}).ok());
  CHECK_FALSE(triangleMeshVtu(v, t, {{"pressure", 1, {1.0}}}).ok());
}

TEST_CASE("the .pvd collection lists snapshots with round-tripping times", "[output]") {
  const std::string x = pvdCollection({{0.0, "a.vtu"}, {0.1, "b.vtu"}});
  CHECK(x.find("type=\"Collection\"") != std::string::npos);
  CHECK(x.find("<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"a.vtu\"/>") != std::string::npos);
  CHECK(x.find("timestep=\"0.10000000000000001\"") != std::string::npos);
}
