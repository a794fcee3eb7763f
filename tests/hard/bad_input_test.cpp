// Bad input: every case gives an Error value with a message naming the file (and line and key
// where there is one) and what was expected; never a crash or an abort. Complements
// tests/io/scene_loader_test.cpp and tests/tool/tool_mesh_test.cpp (which cover the first
// case of each class) with the classes and shapes they do not.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <sys/resource.h>

#include "dem/model.hpp"
#include "dem/tool.hpp"
#include "hard/hard_runs.hpp"
#include "io/binary_io.hpp"
#include "io/mesh/mesh_loader.hpp"
#include "io/scene_errors.hpp"
#include "scenes/bead_box.hpp"
#include "scenes/tool_meshes.hpp"
#include "scenes/yaml_scenes.hpp"
#include "tool/mesh_files.hpp"
#include "tool/tool_mesh.hpp"

using namespace dem;
using namespace dem::hard;

namespace {

// the scene the YAML cases edit; the line numbers in their messages are its lines
const std::string& kBase = scenes::kSmallBoxYaml;
using test::contains;
using test::edit;
using test::errorOf;

// a falling bed for kBase: 100 beads of 1-1.2 mm in its whole box
const std::string kFalling = R"(bed:
  falling:
    count: 100
    region: {lo: [0, 0, 0], hi: [0.05, 0.03, 0.04]}
    sizes: {uniform: {d_min_mm: 1.0, d_max_mm: 1.2}}
    material: glass
    seed: 1
    initial_speed: 0.1
    mu_s0: 0.3
    mu_r0: 0.03
    settle_time: 0.1
    relax_kinetic: 1.0e-9
    max_relax_time: 0.1
)";

}  // namespace

TEST_CASE("YAML syntax errors of other kinds name the file and line", "[hard][input][yaml]") {
  CHECK(loadModelFromString(kBase + kFalling, "scene.yaml").ok());
  // a tab in the indentation, an unterminated quote, a stray closing bracket
  CHECK_ERROR(edit(kBase, "  lo: [0, 0, 0]", "\tlo: [0, 0, 0]"), "scene.yaml:");
  CHECK_ERROR(edit(kBase, "kn: 1.0e5, kt", "kn: *stiff, kt"), "scene.yaml:6: YAML syntax error");
  CHECK_ERROR(edit(kBase, "  hi: [0.05, 0.03, 0.04]", "  hi: [0.05, 0.03, 0.04]]"),
              "scene.yaml:11: YAML syntax error");
  // not a map at the top, an empty file, binary bytes
  CHECK_ERROR("- a\n- b\n", "scene.yaml:1: expected a map");
  CHECK_ERROR("", "scene.yaml");
  CHECK_ERROR(std::string("\x00\x01\xff\xfe garbage", 12), "scene.yaml");
  // the same key twice in one map is never resolved silently
  CHECK_ERROR(edit(kBase, "name: t", "name: t\nname: u"), "name");
}

TEST_CASE("unknown keys deep in the tree name their full path and the likely key",
          "[hard][input][yaml]") {
  CHECK_ERROR(edit(kBase + kFalling, "    count: 100", "    cuont: 100"),
              "scene.yaml:17: bed.falling.cuont: unknown key (did you mean 'count'?)");
  CHECK_ERROR(edit(kBase + kFalling, "{d_min_mm: 1.0,", "{d_mni_mm: 1.0,"),
              "bed.falling.sizes.uniform.d_mni_mm: unknown key (did you mean 'd_min_mm'?)");
  CHECK_ERROR(edit(kBase, "  material: wall", "  material: wall\n  matrial: wall"),
              "scene.yaml:14: container.matrial: unknown key (did you mean 'material'?)");
}

TEST_CASE("wrong types: maps, lists, booleans and fractions where they do not belong",
          "[hard][input][yaml]") {
  CHECK_ERROR(edit(kBase, "kn: 1.0e5, kt", "kn: {a: 1}, kt"),
              "scene.yaml:6: interactions[0].kn: expected a number > 0 (N/m), got a map");
  CHECK_ERROR(edit(kBase, "kn: 1.0e5, kt", "kn: true, kt"),
              "interactions[0].kn: expected a number > 0 (N/m), got 'true'");
  CHECK_ERROR(edit(kBase + kFalling, "count: 100", "count: 10.5"), "bed.falling.count: expected");
  CHECK_ERROR(edit(kBase, "effects: [gravity, rotation, friction, rolling, walls]", "effects: gravity"),
              "scene.yaml:8: effects: expected a list");
  CHECK_ERROR(edit(kBase, "  hi: [0.05, 0.03, 0.04]", "  hi: [50mm, 30mm, 40mm]"),
              "scene.yaml:11: container.hi");
  CHECK_ERROR(edit(kBase, "time_step: {dt: 1.0e-6}", "time_step: {dt: 1 us}"),
              "time_step.dt: expected a number > 0 (s), got '1 us'");
}

TEST_CASE("out-of-range values: zero, negative, non-finite and overflowing numbers",
          "[hard][input][yaml]") {
  CHECK_ERROR(edit(kBase, "density: 2610", "density: 0"), "materials[0].density: expected a number > 0");
  CHECK_ERROR(edit(kBase, "density: 2610", "density: -2610"), "materials[0].density: expected a number > 0");
  CHECK_ERROR(edit(kBase, "dt: 1.0e-6", "dt: -1.0e-6"), "time_step.dt: expected a number > 0 (s)");
  CHECK_ERROR(edit(kBase, "kn: 1.0e5, kt", "kn: .nan, kt"), "interactions[0].kn: expected a number > 0");
  CHECK_ERROR(edit(kBase, "kn: 1.0e5, kt", "kn: .inf, kt"), "interactions[0].kn: expected a number > 0");
  CHECK_ERROR(edit(kBase, "kn: 1.0e5, kt", "kn: 1e400, kt"), "interactions[0].kn: expected a number > 0");
  CHECK_ERROR(edit(kBase + kFalling, "count: 100", "count: 99999999999999999999999"),
              "bed.falling.count: expected");
  CHECK_ERROR(edit(kBase + kFalling, "count: 100", "count: 0"), "bed.falling.count: expected");
  CHECK_ERROR(edit(kBase, "dt: 1.0e-6}", "fraction_of_contact_time: 1.5}"),
              "time_step.fraction_of_contact_time: expected a number in (0, 1]");
}

TEST_CASE("inconsistent units: a length in m and in mm at once, wherever lengths are read",
          "[hard][input][yaml]") {
  CHECK_ERROR(edit(kBase + kFalling, "{d_min_mm: 1.0,", "{d_min_mm: 1.0, d_min: 0.001,"),
              "inconsistent units");
  CHECK_ERROR(edit(kBase + kFalling, "region: {lo: [0, 0, 0],", "region: {lo: [0, 0, 0], lo_mm: [0, 0, 0],"),
              "bed.falling.region.lo_mm: inconsistent units");
  // a length in mm where metres were surely meant (50 m box) is caught by the bed check
  CHECK_ERROR(edit(kBase + kFalling, "sizes: {uniform: {d_min_mm: 1.0, d_max_mm: 1.2}}",
                   "sizes: {uniform: {d_min: 1.0, d_max: 1.2}}"),
              "bed.falling");
}

// ---------------------------------------------------------------- meshes

TEST_CASE("meshes: zero bytes, a folder, truncated binary STL, NaN and out-of-range vertices, "
          "bad scale: all clear errors naming the file",
          "[hard][input][mesh]") {
  const std::string dir = scratch("bad_mesh");
  auto errorOfMesh = [](const std::string& path, double scale = 1.0) {
    Result<ToolMesh> m = loadToolMesh(path, scale);
    REQUIRE_FALSE(m.ok());
    return m.error().message;
  };
  {
    const std::string p = dir + "/zero.stl";
    std::ofstream(p).close();
    const std::string e = errorOfMesh(p);
    INFO(e);
    CHECK(contains(e, "zero.stl"));
  }
  {
    const std::string e = errorOfMesh(dir);
    INFO(e);
    CHECK(contains(e, "not a file"));
  }
  {
    // header says 1000 triangles, the file holds 10
    const std::string p = dir + "/truncated.stl";
    test::writeBinaryStl(p, scenes::planeMesh(0, 1, 0, 1, 5, 1));
    std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(80);
    const uint32_t n = 1000;
    f.write(reinterpret_cast<const char*>(&n), 4);
    f.close();
    const std::string e = errorOfMesh(p);
    INFO(e);
    CHECK(contains(e, "truncated.stl"));
    CHECK(contains(e, "cannot read the mesh"));
  }
  {
    const std::string p = dir + "/nan.obj";
    std::ofstream(p) << "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n";
    Result<ToolMesh> m = loadToolMesh(p, 1.0);
    // assimp may read "nan" as 0 or as NaN: either the mesh is finite or it is refused
    if (m.ok()) {
      for (const Vec3& v : m->v) CHECK(v.allFinite());
    } else {
      INFO(m.error().message);
      CHECK(contains(m.error().message, "nan.obj"));
    }
  }
  {
    const std::string p = dir + "/index.obj";
    std::ofstream(p) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n";
    const std::string e = errorOfMesh(p);
    INFO(e);
    CHECK(contains(e, "index.obj"));
  }
  {
    const std::string p = dir + "/ok.obj";
    test::writeObj(p, scenes::planeMesh(0, 1, 0, 1, 1, 1));
    for (double s : {0.0, -1.0, std::nan("")}) {
      const std::string e = errorOfMesh(p, s);
      INFO(e);
      CHECK(contains(e, "scale must be > 0"));
    }
  }
  {
    const std::string p = dir + "/garbage.stl";
    std::ofstream(p) << "solid x\n facet normal a b c\n  outer loop\n   vertex 1 2\n";
    const std::string e = errorOfMesh(p);
    INFO(e);
    CHECK(contains(e, "garbage.stl"));
  }
}

TEST_CASE("PLY and OFF files load through our readers, and the corrupt ones that take assimp "
          "down (counts beyond the file, a header without end, an empty face) are refused",
          "[hard][input][mesh]") {
  const std::string dir = scratch("bad_mesh");
  const std::string cube =
      "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n"
      "3 0 2 3\n3 0 3 1\n3 4 5 7\n3 4 7 6\n3 0 1 5\n3 0 5 4\n"
      "3 2 6 7\n3 2 7 3\n3 0 4 6\n3 0 6 2\n3 1 3 7\n3 1 7 5\n";
  auto load = [&](const std::string& name, const std::string& text) {
    const std::string p = dir + "/" + name;
    std::ofstream(p, std::ios::binary) << text;
    return loadToolMesh(p, 1e-3);
  };
  // the counts that fit load (the guard refuses nothing valid) ...
  REQUIRE(load("cube.off", "OFF\n8 12 0\n" + cube).ok());
  REQUIRE(load("cube_comment.off", "OFF\n# a comment\n8 12 18\n" + cube).ok());
  REQUIRE(load("cube_bare.off", "8 12 0\n" + cube).ok());
  const std::string plyHeader =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
      "property float z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n";
  REQUIRE(load("cube.ply", plyHeader + cube).ok());
  // binary PLY, both byte orders, with an extra property and an extra element read past
  for (bool big : {false, true}) {
    std::string b = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\ncomment made by the test\nelement vertex 8\nproperty float x\n"
                    "property float y\nproperty float z\nproperty uchar red\nelement face 12\n"
                    "property list uchar int vertex_indices\nelement edge 1\nproperty int a\n"
                    "end_header\n";
    auto put = [&](const void* v, int n) {
      const char* c = static_cast<const char*>(v);
      for (int k = 0; k < n; ++k) b += c[big ? n - 1 - k : k];
    };
    std::istringstream in(cube);
    for (int i = 0; i < 8; ++i) {
      float x, y, z;
      in >> x >> y >> z;
      for (float f : {x, y, z}) put(&f, 4);
      b += char(7);
    }
    for (int f = 0; f < 12; ++f) {
      int k, i0, i1, i2;
      in >> k >> i0 >> i1 >> i2;
      b += char(k);
      for (int i : {i0, i1, i2}) put(&i, 4);
    }
    const int32_t edge = 5;
    put(&edge, 4);
    Result<ToolMesh> m = load(big ? "cube_be.ply" : "cube_le.ply", b);
    INFO((m.ok() ? std::string("loaded") : m.error().message));
    REQUIRE(m.ok());
    CHECK(m->tri.size() == 12);
    CHECK(m->closed);
  }
  // quads are fanned into triangles; a colour column after an OFF face is allowed
  REQUIRE(load("quads.off", "COFF\n4 1 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n1 1 0 1 1 1 1\n"
                            "0 1 0 1 1 1 1\n4 0 1 2 3 255 0 0\n").ok());
  // ... and each oversized count is refused with the count and the file's size: the fuzzer's
  // input (a face count that wraps to 3.6e9 in 32 bits: 57 GB of faces in assimp), one that
  // does not wrap (2e9 faces, 32 GB), a vertex count behind a comment, a PLY element count
  struct Case {
    const char* name;
    std::string text;
    const char* count;
  };
  const Case cases[] = {
      {"wrap.off", "OFF\n8 1233333333333333333 0\n" + cube, "declares 1233333333333333333 faces"},
      {"faces.off", "OFF\n8 2000000000 0\n" + cube, "declares 2000000000 faces"},
      {"vertices.off", "OFF\n# a comment\n900000000 12 0\n" + cube, "declares 900000000 vertices"},
      {"faces.ply", "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 3000000000\n"
                    "property list uchar int vertex_indices\nend_header\n" + cube,
       "declares 3000000000 'face' elements"},
      // a face of 1e9 indices (assimp: 15 GB and 96 s before it gave up)
      {"list.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 1\nproperty list uint int vertex_indices\n"
                   "end_header\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n",
       "has a list of 1000000000"},
  };
  for (const Case& c : cases) {
    Result<ToolMesh> m = load(c.name, c.text);
    REQUIRE_FALSE(m.ok());
    const std::string& e = m.error().message;
    INFO(e);
    CHECK(contains(e, c.name));
    CHECK(contains(e, c.count));
    CHECK(contains(e, "bytes"));
  }
  // malformed files: each a message naming the file and what is wrong
  std::string endless = plyHeader;  // assimp 5.2 reads a PLY header without end forever
  endless.erase(endless.find("end_header"));
  std::string truncated = plyHeader + cube;
  truncated.resize(truncated.size() - 20);
  const std::pair<std::string, std::string> malformed[] = {
      {"endless.ply", endless},
      {"keyword.ply", plyHeader.substr(0, plyHeader.find("end_header")) + "element* face 12\n" + cube},
      {"truncated.ply", truncated},
      {"type.ply", "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 12\nproperty list uchoperty float z\n"
                   "end_header\n" + cube},
      // a face with no vertices: assimp calls it a polygon, and its triangulation aborts
      {"empty_face.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                         "property float y\nproperty float z\nelement face 1\n"
                         "property list uchar int vertex_indices\nend_header\n"
                         "0 0 0\n1 0 0\n0 1 0\n0\n"},
      {"index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"},
      {"short_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n"},
      {"dimension.off", "nOFF 3 8 12 0\n" + cube},
      // "ply" and then a control character: assimp's PLY reader ran forever on it
      {"magic.ply", "ply\x10\x10\nformat ascii 1.0\nelement v 12333\n"},
  };
  const char* why[] = {"no 'end_header' line", "line 9: unknown header keyword 'element*'",
                       "end early", "list count type 'uchoperty'",
                       "has no vertices", "refers to vertex '7'", "declares 3 vertices but the line lists 2",
                       "not supported", "PLY line 1: expected 'ply'"};
  for (std::size_t k = 0; k < std::size(malformed); ++k) {
    Result<ToolMesh> m = load(malformed[k].first, malformed[k].second);
    REQUIRE_FALSE(m.ok());
    INFO(m.error().message);
    CHECK(contains(m.error().message, malformed[k].first));
    CHECK(contains(m.error().message, why[k]));
  }
  // a header with Windows line ends still loads
  std::string crlf;
  for (char c : plyHeader + cube) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  CHECK(load("crlf.ply", crlf).ok());
}

TEST_CASE("a non-manifold mesh file loads as a shell and says so",
          "[hard][input][mesh]") {
  // three fins on one edge
  ToolMeshData d;
  d.vertices = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  d.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const std::string p = scratch("bad_mesh") + "/fins.stl";
  test::writeAsciiStl(p, d);
  Result<ToolMesh> m = loadToolMesh(p, 1e-3);
  REQUIRE(m.ok());
  INFO(m->report.text());
  CHECK(m->report.nonManifoldEdges == 1);
  CHECK_FALSE(m->closed);
  CHECK(contains(m->report.text(), "warning: 1 non-manifold edges"));
}

TEST_CASE("a binary STL of 1e6 triangles loads whole, welded, in memory linear in its size",
          "[hard][input][mesh][large]") {
  // a 500 x 1000 grid of quads (2 triangles each): welded to 501 x 1001 vertices
  const int nx = 500, ny = 1000;
  const std::string p = scratch("bad_mesh") + "/large.stl";
  test::writeBinaryStl(p, scenes::planeMesh(0, 0.5, 0, 1.0, nx, ny));
  Result<ToolMesh> m = loadToolMesh(p, 1.0);
  REQUIRE(m.ok());
  INFO(m->report.text());
  // every triangle kept and the sheet welded whole: the grid's edges (rows, columns and one
  // diagonal per quad), each inner one shared by two triangles, the rim open
  CHECK(m->triangles() == std::size_t(2 * nx * ny));
  CHECK(m->v.size() == std::size_t((nx + 1) * (ny + 1)));
  CHECK(m->edgeVert.size() == std::size_t(nx * (ny + 1) + (nx + 1) * ny + nx * ny));
  CHECK(m->report.boundaryEdges == std::size_t(2 * (nx + ny)));
  CHECK(m->report.nonManifoldEdges == 0);
  CHECK(m->report.components == 1);
  // Memory, counted. The mesh's arrays hold per triangle its corners, normal and edges
  // (48 B), 1.5 edges (ends, triangle list, kind, normal: 45 B each) and 0.5 vertices
  // (position, triangle list, normal, flag: 77 B each): 154 B, 167 B measured with the
  // vectors' spare capacity; 200 B bounds it. The process's peak (this test case alone under
  // ctest) adds assimp's unwelded copy, the 3e6 input corners in double, the weld's hash and
  // the edge sort: 603 B per triangle measured; 800 B bounds it, and one more copy of the
  // input or the mesh would pass it. Time is not checked (speed belongs to bench/): a
  // quadratic weld or build would take hours, past ctest's timeout.
  auto bytes = [](const auto& vec) { return vec.capacity() * sizeof(vec[0]); };
  const ToolMesh& t = *m;
  const std::size_t meshBytes = bytes(t.v) + bytes(t.tri) + bytes(t.normal) + bytes(t.triEdge) +
                                bytes(t.edgeVert) + bytes(t.edgeTriStart) + bytes(t.edgeTris) +
                                bytes(t.edgeKind) + bytes(t.edgeNormal) + bytes(t.vertTriStart) +
                                bytes(t.vertTris) + bytes(t.vertNormal) + bytes(t.vertBoundary);
  struct rusage ru;
  REQUIRE(getrusage(RUSAGE_SELF, &ru) == 0);
  const double peak = double(ru.ru_maxrss) * 1024.0;  // ru_maxrss is in kB on Linux
  std::printf("large mesh: %zu triangles, %zu vertices; the mesh's arrays %.1f B per triangle, "
              "the process's peak %.0f B per triangle\n",
              t.triangles(), t.v.size(), double(meshBytes) / double(t.triangles()),
              peak / double(t.triangles()));
  CHECK(meshBytes < 200 * t.triangles());
  CHECK(peak < 800.0 * double(t.triangles()));
  std::filesystem::remove(p);
}

// ---------------------------------------------------------------- checkpoints

TEST_CASE("checkpoints: missing, empty, truncated anywhere, corrupted anywhere, another version or "
          "scene, or inconsistent inside: a clear error, never a crash",
          "[hard][input][checkpoint]") {
  const std::string dir = scratch("bad_ckpt");
  const Aabb box{Vec3::Zero(), Vec3(5e-3, 5e-3, 10e-3)};
  auto m = scenes::beadModel(1e5, 0.5, box);
  World w(m);
  scenes::latticeBed(w, 4, 4, 4, 0.49e-3, 1.05e-3, Vec3::Zero(), 0.01e-3, 0.1, 3);
  REQUIRE(w.resolveTimeStep().ok());
  REQUIRE(w.step(300).ok());
  const std::string good = dir + "/good.ckpt";
  REQUIRE(w.saveCheckpoint(good).ok());
  const std::string bytes = io::readFile(good).value();
  REQUIRE(World::loadCheckpoint(m, good).ok());
  auto errorOfBytes = [&](const std::string& b) {
    const std::string p = dir + "/bad.ckpt";
    REQUIRE(io::writeFileAtomic(p, b).ok());
    Result<World> r = World::loadCheckpoint(m, p);
    REQUIRE_FALSE(r.ok());
    return r.error().message;
  };
  // with the checksum recomputed, so the reader's own checks are what is tested
  auto resum = [](std::string b) {
    const uint64_t s = io::fnv1a64(b.data(), b.size() - 8);
    std::memcpy(b.data() + b.size() - 8, &s, 8);
    return b;
  };
  {
    Result<World> r = World::loadCheckpoint(m, dir + "/none.ckpt");
    REQUIRE_FALSE(r.ok());
    CHECK(contains(r.error().message, "none.ckpt: cannot open"));
    Result<World> d = World::loadCheckpoint(m, dir);
    REQUIRE_FALSE(d.ok());
    CHECK(contains(d.error().message, "is a folder, not a file"));
  }
  CHECK(contains(errorOfBytes(""), "no checkpoint header"));
  CHECK(contains(errorOfBytes("DEMCKPT1"), "no checkpoint header"));
  CHECK(contains(errorOfBytes("solid plate\nfacet normal 0 0 1\n"),
                 "no checkpoint header (wrong file type)"));
  // truncated at 200 points through the file
  for (int k = 1; k < 200; ++k) {
    const std::string e = errorOfBytes(bytes.substr(0, bytes.size() * k / 200));
    INFO(k << ": " << e);
    CHECK(contains(e, "bad.ckpt: not a usable checkpoint"));
  }
  // a flipped bit at 200 points through the file
  for (int k = 0; k < 200; ++k) {
    std::string b = bytes;
    b[b.size() * k / 200] ^= 0x10;
    const std::string e = errorOfBytes(b);
    INFO(k << ": " << e);
    CHECK(contains(e, "not a usable checkpoint"));
  }
  // another format or version
  {
    std::string b = bytes;
    b[7] = '2';
    CHECK(contains(errorOfBytes(b), "written by another checkpoint format"));
    b = bytes;
    const uint32_t v = 7;
    std::memcpy(b.data() + 8, &v, 4);
    CHECK(contains(errorOfBytes(resum(b)), "format version 7, this engine reads 1 to 2"));
  }
  // another scene
  {
    auto other = scenes::beadModel(1e5, 0.5, Aabb{});
    Result<World> r = World::loadCheckpoint(other, good);
    REQUIRE_FALSE(r.ok());
    CHECK(contains(r.error().message,
                   "written for a scene with other effects, materials or walls"));
  }
  // inconsistent inside, checksum valid: counters and particle values a bug or an editor could
  // write; offsets follow the layout in checkpoint.cpp
  {
    const std::size_t counters = 8 + 4 + 8;  // magic, version, fingerprint
    const std::size_t nextIdAt = counters + 4 * 8;
    std::string b = bytes;
    const int64_t huge = int64_t(1) << 50;
    std::memcpy(b.data() + nextIdAt, &huge, 8);
    CHECK(contains(errorOfBytes(resum(b)), "particle id counter"));
    b = bytes;
    const double nan = std::nan("");
    std::memcpy(b.data() + counters + 2 * 8, &nan, 8);  // dt
    CHECK(contains(errorOfBytes(resum(b)), "step, time, dt or skin out of range"));
    // the first x: after the counters, builds (8) and forcesValid (1), and the array's size
    const std::size_t x0 = nextIdAt + 8 + 8 + 1 + 8;
    b = bytes;
    std::memcpy(b.data() + x0, &nan, 8);
    CHECK(contains(errorOfBytes(resum(b)), "has a non-finite position"));
  }
}

// ---------------------------------------------------------------- the CLI

TEST_CASE("the CLI exits non-zero with the message for a bad scene and a missing file",
          "[hard][input][cli]") {
  const std::string dir = scratch("bad_cli");
  const std::string scene = dir + "/bad.yaml";
  std::ofstream(scene) << edit(kBase, "kn: 1.0e5, kt", "kn: stiff, kt");
  auto run = [&](const std::string& args) {
    const std::string out = dir + "/stderr.txt";
    const std::string cmd = std::string(DEM_RUN_EXE) + " " + args + " --quiet > /dev/null 2> " + out;
    const int rc = std::system(cmd.c_str());
    std::ifstream in(out);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return std::make_pair(rc, text);
  };
  const auto [rc, text] = run(scene + " --out " + dir + "/out");
  INFO(text);
  CHECK(rc != 0);
  CHECK(WEXITSTATUS(rc) == 1);
  CHECK(contains(text,
                 "bad.yaml:6: interactions[0].kn: expected a number > 0 (N/m), got 'stiff'"));
  const auto [rc2, text2] = run(dir + "/missing.yaml");
  INFO(text2);
  CHECK(WEXITSTATUS(rc2) == 1);
  CHECK(contains(text2, "missing.yaml"));
}
