// Two-way coupling of mesh tools with Bullet rigid bodies (dem/bullet_coupling.hpp).
//  - frames: a plate body whose mesh frame is offset and turned from its centre of mass; one
//    sphere resting off-centre on it. The tool follows body pose * offset; the force on the body
//    is the sphere's weight and the torque about the centre of mass is lever x weight (the
//    lever measured from the COM, not from the mesh origin: that would be a different vector);
//    Bullet holds exactly that force and torque before its step and has cleared them after;
//    bind() of a tool that reports about its mesh origin gives the same torque.
//  - box drop (configs/bullet_box_drop.yaml, ~800 spheres of 3.5-4.5 mm, five layers): a 30 g
//    box (about 2.5 times the bed's own weight over its footprint) released 5 mm above the bed
//    lands, stays on the bed (its bottom within one particle diameter of the measured free
//    surface, far from the floor), stops (no bounce), and the mean DEM force then balances
//    its weight within 5% (horizontal force and torque small). The box only stops on the bed
//    if the DEM force reaches the Bullet body, and the bed only carries it if the body's
//    pose reaches the tool: two-way.
//  - the coupled run is bit-identical with 1 and 2 OpenMP threads (Bullet's state and the
//    particles).
#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <numbers>
#include <vector>

#include "dem/bed.hpp"
#include "dem/bullet_coupling.hpp"
#include "dem/model.hpp"
#include "dem/scene.hpp"
#include "dem/world.hpp"
#include "scenes/bullet/box_drop.hpp"
#include "scenes/bullet/bullet_world.hpp"
#include "scenes/materials.hpp"

using namespace dem;

namespace {

std::string scratch(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(DEM_BINARY_DIR) / "coupling_test_files";
  std::filesystem::create_directories(p);
  return (p / name).string();
}

// ---------------------------------------------------------------- frames

std::shared_ptr<Model> sphereModel() {
  auto m = scenes::beadsAndWallModel({"glass", 2610}, "steel",
                                     scenes::pairParams(1e4, 2.5e3, 0.3, 0.3));
  m->effects.gravity = m->effects.friction = m->effects.rotation = m->effects.tools = true;
  m->timeStep.fractionOfContactTime = 0.1;
  REQUIRE(m->validate().ok());
  return m;
}

// ---------------------------------------------------------------- box drop

constexpr double kDMin = 3.5e-3, kDMax = 4.5e-3;   // the scene's diameters
constexpr int kSubsteps = 10;                      // DEM steps per Bullet step

struct Bed {
  std::shared_ptr<const Model> model;
  std::string checkpoint;
  double surface = 0.0;  // mean free surface over the box's footprint, m
};

const Bed& bed() {
  static const Bed b = [] {
    Bed r;
    Result<Scene> sc = loadScene(std::string(DEM_SOURCE_DIR) + "/configs/bullet_box_drop.yaml");
    REQUIRE(sc.ok());
    r.model = sc->model;
    World w(r.model);
    Result<BedReport> rep = prepareFallingBed(w, sc->bed.falling);
    REQUIRE(rep.ok());
    const Vec3 c = 0.5 * (r.model->container.lo + r.model->container.hi);
    r.surface = scenes::bedSurfaceUnder(w, r.model->container, c.x(), c.y(),
                                        scenes::kDropBoxHalf.x(), scenes::kDropBoxHalf.y());
    r.checkpoint = scratch("box_drop_bed.ckpt");
    REQUIRE(w.saveCheckpoint(r.checkpoint).ok());
    std::printf("box-drop bed: %zu particles, settled %d (settle %.3f s, relax %.3f s), dt %.3g s, "
                "surface under the box %.2f mm\n",
                w.particleCount(), int(rep->settled), rep->settleTime, rep->relaxTime, w.dt(),
                r.surface * 1e3);
    return r;
  }();
  return b;
}

struct DropResult {
  std::vector<double> t, z, vz;          // box centre height and velocity per host step
  Wrench mean;                           // mean DEM wrench over the last 20 ms
  btTransform pose;
  btVector3 v, w;
  std::vector<double> particles;         // x, y, z of every particle, slot order
  double floor = 0.0;
};

DropResult dropBox(double duration, int threads) {
  const Bed& b = bed();
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  Result<World> loaded = World::loadCheckpoint(b.model, b.checkpoint);
  REQUIRE(loaded.ok());
  World& w = *loaded;
  scenes::BulletWorld bullet(b.model->gravity);
  btRigidBody* box = scenes::addDropBox(bullet, *b.model, b.surface);
  BulletCoupling coupling(w, bullet.world);
  const ToolSpec spec = scenes::dropBoxTool(*b.model);
  REQUIRE(spec.material >= 0);
  REQUIRE(coupling.addTool(spec, box).ok());
  DropResult r;
  r.floor = b.model->container.lo.z();
  const double H = coupling.hostStep(kSubsteps);
  const int64_t n = std::llround(duration / H);
  const int64_t window = std::llround(0.02 / H);
  const double t0 = w.time();
  for (int64_t k = 0; k < n; ++k) {
    REQUIRE(coupling.step(kSubsteps).ok());
    r.t.push_back(w.time() - t0);
    r.z.push_back(box->getCenterOfMassPosition().z());
    r.vz.push_back(box->getLinearVelocity().z());
    if (k >= n - window) {
      r.mean.force += coupling.wrench(0).force / double(window);
      r.mean.torque += coupling.wrench(0).torque / double(window);
    }
  }
  r.pose = box->getCenterOfMassTransform();
  r.v = box->getLinearVelocity();
  r.w = box->getAngularVelocity();
  const ParticleState& p = w.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (double x : {p.x[i], p.y[i], p.z[i]}) r.particles.push_back(x);
  omp_set_num_threads(saved);
  return r;
}

}  // namespace

TEST_CASE("coupled tool follows its body's frame and its force and torque about the COM reach Bullet",
          "[coupling][bullet]") {
  auto model = sphereModel();
  const double r = 5e-3, rho = 2610;
  const double mp = 4.0 / 3.0 * std::numbers::pi * r * r * r * rho;
  // plate 60 x 40 x 4 mm; the mesh frame is at a corner of its top face, turned 90 degrees
  // about z from the COM frame; the body itself is turned 30 degrees about z
  const Vec3 half(30e-3, 20e-3, 2e-3);
  ToolMeshData mesh;  // the plate in its own (corner) frame: x in [0, 40], y in [0, 60] mm
  {
    const ToolMeshData b = boxToolMesh(half);
    for (const Vec3& v : b.vertices) mesh.vertices.push_back(Vec3(v.y() + half.y(), -(v.x() - half.x()), v.z() - half.z()));
    mesh.triangles = b.triangles;
  }
  // tool frame in the COM frame: origin at (+30, -20, +2) mm, axes turned +90 deg about z
  const Quat offQ(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()));
  const Vec3 offX(half.x(), -half.y(), half.z());
  // check the mesh: tool-frame vertex v maps to offX + offQ v in the COM frame, inside the box
  for (const Vec3& v : mesh.vertices) {
    const Vec3 b = offX + offQ * v;
    REQUIRE((b.cwiseAbs() - half).maxCoeff() < 1e-12);
  }
  const Vec3 bodyX(0.1, 0.2, 0.05);
  const Quat bodyQ(Eigen::AngleAxisd(std::numbers::pi / 6, Vec3::UnitZ()));
  // the sphere off-centre: (+15, +8) mm from the COM in the body frame, resting on the top face
  const Vec3 lever = bodyQ * Vec3(15e-3, 8e-3, 0);
  const Vec3 top = bodyX + bodyQ * Vec3(0, 0, half.z());
  const double overlap0 = mp * 9.81 / 1e4;  // static overlap m g / k_n

  for (int variant = 0; variant < 2; ++variant) {
    INFO((variant == 0 ? "addTool (report point at the COM)" : "bind (report point at the mesh origin)"));
    World w(model);
    w.addParticle(top + lever + Vec3(0, 0, r - overlap0), r, 0);
    // the plate floats: no gravity on it, 1 t so it barely moves
    scenes::BulletWorld bullet(Vec3::Zero());
    btRigidBody* plate = bullet.addBox(half, 1000.0, transformToBullet(bodyX, bodyQ));
    BulletCoupling coupling(w, bullet.world);
    ToolSpec spec;
    spec.meshData = mesh;
    spec.material = 1;
    const btTransform off = transformToBullet(offX, offQ);
    if (variant == 0) {
      REQUIRE(coupling.addTool(spec, plate, off).ok());
    } else {
      spec.position = bodyX + bodyQ * offX;
      spec.orientation = bodyQ * offQ;
      Result<ToolId> id = addTool(w, spec);
      REQUIRE(id.ok());
      REQUIRE(coupling.bind(*id, plate, off).ok());
    }
    const ToolPose p0 = toolPose(w, coupling.tool(0));
    CHECK((p0.position - (bodyX + bodyQ * offX)).norm() < 1e-7);
    CHECK(p0.orientation.angularDistance(bodyQ * offQ) < 1e-6);
    CHECK(plate->getActivationState() == DISABLE_DEACTIVATION);
    // settle the sphere (e = 0.3) for 20 ms, then check one host step in detail
    for (int k = 0; k < 200; ++k) REQUIRE(coupling.step(5).ok());
    REQUIRE(coupling.advance(5).ok());
    const Wrench& f = coupling.wrench(0);
    const Vec3 weight(0, 0, -mp * 9.81);
    CHECK((f.force - weight).norm() < 0.01 * weight.norm());
    const Vec3 expect = lever.cross(weight);  // about the COM (the contact is on the top face)
    CHECK((f.torque - expect).norm() < 0.01 * expect.norm());
    // about the mesh origin the torque would differ by far more than the tolerance
    const Vec3 origin = fromBullet(plate->getCenterOfMassTransform() * toBullet(offX));
    const Vec3 wrongLever = top + lever - origin;
    CHECK((wrongLever.cross(weight) - expect).norm() > 0.5 * expect.norm());
    // Bullet holds exactly what was applied, and clears it in its step
    CHECK((fromBullet(plate->getTotalForce()) - f.force).norm() < 1e-6 * f.force.norm());
    CHECK((fromBullet(plate->getTotalTorque()) - f.torque).norm() < 1e-6 * f.torque.norm());
    bullet.world.stepSimulation(btScalar(coupling.hostStep(5)), 0);
    CHECK(plate->getTotalForce().length() == 0);
    // the tool is where the body is (the plate moved a little under the load: float rounding
    // and one host step of prediction apart)
    const ToolPose pt = toolPose(w, coupling.tool(0));
    const btTransform tb = plate->getCenterOfMassTransform() * off;
    CHECK((pt.position - fromBullet(tb.getOrigin())).norm() < 1e-7);
    CHECK(pt.orientation.angularDistance(fromBullet(tb.getRotation())) < 1e-6);
    // the COM the DEM side uses is Bullet's
    CHECK((coupling.toolCenterOfMass(0) - fromBullet(plate->getCenterOfMassPosition())).norm() < 1e-7);
  }
}

TEST_CASE("a heavy box dropped on a settled bed comes to rest on it, its weight carried",
          "[coupling][bullet][box]") {
  const Bed& b = bed();
  const DropResult r = dropBox(0.25, 2);
  const double weight = scenes::kDropBoxMass * 9.81;
  const double bottom = r.pose.getOrigin().z() - scenes::kDropBoxHalf.z();
  const double zMax = *std::max_element(r.z.begin(), r.z.end());
  const double release = b.surface + scenes::kDropBoxGap + scenes::kDropBoxHalf.z();
  // first contact: the box's velocity turns from falling to decelerating
  std::size_t land = 0;
  while (land + 1 < r.vz.size() && r.vz[land + 1] <= r.vz[land]) ++land;
  double bounce = r.z[land];
  for (std::size_t k = land; k < r.z.size(); ++k) bounce = std::max(bounce, r.z[k]);
  std::printf("box drop: landed %.4f s after release; rest bottom %.3f mm, bed surface %.3f mm "
              "(d %.1f-%.1f mm), floor %.1f mm; rebound above landing %.3f mm; |v| %.2e m/s, "
              "|w| %.2e rad/s; mean DEM force over the last 20 ms (%.5f, %.5f, %.5f) N vs weight "
              "%.5f N (%.2f%%), torque (%.2e, %.2e, %.2e) N m\n",
              r.t[land], bottom * 1e3, b.surface * 1e3, kDMin * 1e3, kDMax * 1e3, r.floor * 1e3,
              (bounce - r.z[land]) * 1e3, double(r.v.length()), double(r.w.length()),
              r.mean.force.x(), r.mean.force.y(), r.mean.force.z(), weight,
              100.0 * (r.mean.force.z() - weight) / weight, r.mean.torque.x(), r.mean.torque.y(),
              r.mean.torque.z());
  CHECK(zMax <= release + 1e-9);                      // never above where it was let go
  CHECK(bounce - r.z[land] < 0.5 * kDMin);            // no bounce away after landing
  CHECK(bottom > r.floor + 2.0 * kDMin);              // not sunk to the floor
  CHECK(std::abs(bottom - b.surface) < kDMax);        // on top of the bed, within a diameter
  CHECK(r.v.length() < 2e-3);                         // at rest
  CHECK(std::abs(r.mean.force.z() - weight) < 0.05 * weight);
  CHECK(std::hypot(r.mean.force.x(), r.mean.force.y()) < 0.05 * weight);
  CHECK(r.mean.torque.norm() < 0.05 * weight * scenes::kDropBoxHalf.x());
}

TEST_CASE("the coupled box drop is bit-identical with 1 and 2 OpenMP threads",
          "[coupling][bullet][determinism]") {
  const DropResult a = dropBox(0.03, 1);
  const DropResult c = dropBox(0.03, 2);
  REQUIRE(a.z.size() == c.z.size());
  CHECK(a.z == c.z);
  CHECK(a.pose == c.pose);
  CHECK(a.w == c.w);
  REQUIRE(a.particles.size() == c.particles.size());
  CHECK(std::memcmp(a.particles.data(), c.particles.data(), a.particles.size() * sizeof(double)) == 0);
  // and the box did move into the bed over that time (the comparison is not of a still scene)
  CHECK(a.z.front() - a.z.back() > 1e-3);
}
