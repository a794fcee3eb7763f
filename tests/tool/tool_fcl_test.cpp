// FCL 0.7 as an independent oracle for the hand-written narrow phase, on thousands of random
// spheres near a non-convex solid (an L-shaped block: convex and concave edges and vertices).
// FCL reports one contact per triangle closer than r (duplicates on shared edges and
// vertices, negative depth, triangle id in b1 with the mesh first). Checked:
//  1. our per-triangle hits are exactly FCL's (same triangles; same depths at face points);
//  2. our contacts are a subset of FCL's after its coincident duplicates are merged, and
//  3. every merged FCL contact strictly inside a face is one of ours (a face point is always
//     a local minimum of the distance).
// The only test that includes FCL (it costs ~5 s to compile). What each costs against the
// other is bench/tool_bench.cpp's to measure.
#include <catch2/catch.hpp>

#include <fcl/fcl.h>

#include <random>

#include "tool/mesh_contact.hpp"
#include "tool/tool_mesh.hpp"

using namespace dem;

namespace {

// An L-shaped block: [0,2]x[0,1]x[0,1] united with [0,1]x[0,1]x[1,2], as a closed mesh.
ToolMeshData lBlock() {
  ToolMeshData d;
  // profile in x-z (counter-clockwise), extruded along y
  const double px[6] = {0, 2, 2, 1, 1, 0}, pz[6] = {0, 0, 1, 1, 2, 2};
  for (int y = 0; y < 2; ++y)
    for (int k = 0; k < 6; ++k) d.vertices.emplace_back(px[k], double(y), pz[k]);
  // side walls (quads between profile edges)
  for (int k = 0; k < 6; ++k) {
    const int a = k, b = (k + 1) % 6;
    d.triangles.push_back({a, b, b + 6});
    d.triangles.push_back({a, b + 6, a + 6});
  }
  // the two end caps: the L is star-shaped from its corner vertex 0, so a fan covers it
  for (int cap = 0; cap < 2; ++cap)
    for (int k = 1; k < 5; ++k) d.triangles.push_back({6 * cap, 6 * cap + k, 6 * cap + k + 1});
  return d;
}

}  // namespace

TEST_CASE("contact sets agree with FCL's on random spheres", "[tool][contact][fcl]") {
  Result<ToolMesh> mr = buildToolMesh(lBlock().vertices, lBlock().triangles, "L");
  REQUIRE(mr.ok());
  const ToolMesh& m = *mr;
  INFO(m.report.text());
  REQUIRE(m.closed);
  REQUIRE(m.report.concaveEdges >= 1);
  // FCL model, mesh first so b1 is the triangle
  using Model = fcl::BVHModel<fcl::OBBRSSd>;
  auto model = std::make_shared<Model>();
  std::vector<fcl::Vector3d> fv(m.v.begin(), m.v.end());
  std::vector<fcl::Triangle> ft;
  for (const auto& t : m.tri) ft.emplace_back(t[0], t[1], t[2]);
  model->beginModel();
  model->addSubModel(fv, ft);
  model->endModel();
  fcl::CollisionObjectd meshObj(model);
  std::vector<int32_t> allTris(m.triangles());
  for (std::size_t k = 0; k < allTris.size(); ++k) allTris[k] = int32_t(k);

  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 2.3);
  const double r = 0.25;
  int touching = 0, multi = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec3 c(u(rng), u(rng), u(rng));
    // ours
    MeshHit hits[64];
    const int nh = meshHits(m, c, r, allTris.data(), int(allTris.size()), hits, 64);
    MeshContact mc[8];
    const int nc = findMeshContacts(m, false, c, r, allTris.data(), int(allTris.size()), false, mc, 8);
    // FCL's
    auto sphere = std::make_shared<fcl::Sphered>(r);
    fcl::CollisionObjectd sph(sphere, fcl::Transform3d(Eigen::Translation3d(c)));
    fcl::CollisionRequestd req(1000, true);
    fcl::CollisionResultd res;
    fcl::collide(&meshObj, &sph, req, res);
    std::vector<fcl::Contactd> fc;
    res.getContacts(fc);
    // 1. the same hits, triangle by triangle
    REQUIRE(int(fc.size()) == nh);
    for (const fcl::Contactd& f : fc) {
      const MeshHit* h = nullptr;
      for (int j = 0; j < nh; ++j)
        if (hits[j].tri == f.b1) h = &hits[j];
      REQUIRE(h != nullptr);
      // FCL's depth is r minus the distance for a face point; at edges and vertices it is not
      if (h->feature == Feature::Face)
        CHECK(std::fabs(std::fabs(f.penetration_depth) - (r - std::sqrt(h->d2))) < 1e-9);
    }
    if (nh == 0) continue;
    ++touching;
    // merge FCL's coincident duplicates, using our closest points for FCL's triangles
    std::vector<Vec3> merged;
    std::vector<bool> interior;
    for (int j = 0; j < nh; ++j) {
      bool dup = false;
      for (const Vec3& q : merged) dup = dup || (q - hits[j].q).norm() < 1e-9;
      if (!dup) {
        merged.push_back(hits[j].q);
        interior.push_back(hits[j].feature == Feature::Face);
      }
    }
    // 2. ours is a subset
    for (int a = 0; a < nc; ++a) {
      bool found = false;
      for (const Vec3& q : merged) found = found || (q - mc[a].q).norm() < 1e-9;
      CHECK(found);
    }
    // 3. every face contact of FCL's is ours (outside the solid: inside, back faces push too)
    for (std::size_t j = 0; j < merged.size(); ++j) {
      if (!interior[j]) continue;
      bool found = false;
      for (int a = 0; a < nc; ++a) found = found || (merged[j] - mc[a].q).norm() < 1e-9;
      CHECK(found);
    }
    multi += nc > 1;
    CHECK(nc >= 1);
  }
  CHECK(touching > 1000);
  CHECK(multi > 10);  // the concave edge gives two contacts
}
