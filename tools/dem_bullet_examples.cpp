// dem_bullet_examples: two-way coupling of mesh tools with Bullet rigid bodies
// (dem/bullet_coupling.hpp, target dem::bullet).
//
//   dem_bullet_examples box    [--seconds T] [--substeps K] [--threads N] [--every N]
//   dem_bullet_examples bucket [--seconds T] [--substeps K] [--threads N] [--every N]
//
// box: configs/bullet_box_drop.yaml. A 24 x 24 x 12 mm, 30 g box (btBoxShape, a free
//   btRigidBody; its tool mesh is the same box about its centre of mass) is let go 5 mm above
//   the settled bed; it lands, settles and rests on the bed, the DEM force carrying its weight.
//   Rows: time, bottom height, vertical velocity, DEM force / weight.
// bucket: configs/bullet_bucket.yaml. The scene's bucket tool (meshes/bucket.stl at half size)
//   becomes a btRigidBody with the shell's own mass properties (0.3 kg spread over the mesh
//   area: centre of mass and principal axes away from the mesh frame) on a btHingeConstraint
//   about the wrap's axis, driven by the hinge's angular motor (4 rad/s, at most 0.2 N m). The
//   teeth enter the bed, sweep through it and lift the load out: the motor slows while the DEM
//   torque about the hinge builds up. Rows: time, hinge angle, angular velocity, DEM torque
//   about the hinge axis, DEM force, particles inside the bucket.
//
// Run from the repository root (the scenes are read from configs/). Exit status 0 on success,
// 1 on an error, 2 on bad usage.
#include <omp.h>

#include <array>
#include <cmath>
#include <cstring>
#include <iterator>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "cli_help.hpp"
#include "cli_number.hpp"
#include "dem/bed.hpp"
#include "dem/bullet_coupling.hpp"
#include "dem/model.hpp"
#include "dem/scene.hpp"
#include "dem/world.hpp"
#include "scenes/bullet/box_drop.hpp"
#include "scenes/bullet/bullet_world.hpp"

using namespace dem;

namespace {

int fail(const std::string& msg) {
  std::fprintf(stderr, "dem_bullet_examples: %s\n", msg.c_str());
  return 1;
}

struct Options {
  double seconds = -1.0;
  int64_t substeps = 10;
  int every = 20;
};

Result<std::shared_ptr<const Model>> loadWithBed(const std::string& path, World*& out,
                                                 std::unique_ptr<World>& holder) {
  Result<Scene> sc = loadScene(path);
  if (!sc) return sc.error();
  holder = std::make_unique<World>(sc->model);
  std::fprintf(stderr, "%s: preparing the bed (%lld particles falling)...\n", path.c_str(),
               (long long)sc->bed.falling.count);
  Result<BedReport> bed = prepareFallingBed(*holder, sc->bed.falling);
  if (!bed) return bed.error();
  out = holder.get();
  return sc->model;
}

// ---------------------------------------------------------------- box

int runBox(const Options& o) {
  World* w = nullptr;
  std::unique_ptr<World> holder;
  Result<std::shared_ptr<const Model>> m = loadWithBed("configs/bullet_box_drop.yaml", w, holder);
  if (!m) return fail(m.error().message);
  const Model& model = **m;
  const Vec3& half = scenes::kDropBoxHalf;
  const double mass = scenes::kDropBoxMass, weight = mass * 9.81;
  const Vec3 c = 0.5 * (model.container.lo + model.container.hi);
  const double surface =
      scenes::bedSurfaceUnder(*w, model.container, c.x(), c.y(), half.x(), half.y());
  scenes::BulletWorld bullet(model.gravity);
  btRigidBody* box = scenes::addDropBox(bullet, model, surface);
  BulletCoupling coupling(*w, bullet.world);
  if (Result<ToolId> id = coupling.addTool(scenes::dropBoxTool(model), box); !id)
    return fail(id.error().message);
  const double H = coupling.hostStep(o.substeps);
  const double seconds = o.seconds > 0 ? o.seconds : 0.25;
  std::printf("# box drop: %zu particles, dt %.4g s, %lld DEM substeps per Bullet step (%.4g s); "
              "bed surface under the box %.3f mm; box %g g released with its bottom 5 mm above it\n",
              w->particleCount(), w->dt(), (long long)o.substeps, H, surface * 1e3, mass * 1e3);
  std::printf("# time_s, bottom_mm, vz_m_s, fz_dem_over_weight\n");
  const double t0 = w->time();
  const int64_t n = std::llround(seconds / H);
  double fz = 0.0;  // summed means of equal host steps: their mean is the interval's mean
  int calls = 0;
  for (int64_t k = 1; k <= n; ++k) {
    if (Status s = coupling.step(o.substeps); !s) return fail(s.error().message);
    fz += coupling.wrench(0).force.z();
    ++calls;
    if (k % o.every == 0 || k == n) {
      std::printf("%.5f, %.4f, %.5f, %.4f\n", w->time() - t0,
                  (double(box->getCenterOfMassPosition().z()) - half.z()) * 1e3,
                  double(box->getLinearVelocity().z()), fz / double(calls) / weight);
      fz = 0.0;
      calls = 0;
    }
  }
  std::printf("# at rest: bottom %.3f mm vs bed surface %.3f mm; DEM force / weight %.4f\n",
              (double(box->getCenterOfMassPosition().z()) - half.z()) * 1e3, surface * 1e3,
              coupling.wrench(0).force.z() / weight);
  return 0;
}

// ---------------------------------------------------------------- bucket

// Triangles of a binary or ASCII STL (the mesh in its own units), for the mass properties.
bool readStl(const std::string& path, std::vector<std::array<Vec3, 3>>& tris) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (data.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if (data.size() == 84 + std::size_t(n) * 50) {
      for (uint32_t t = 0; t < n; ++t) {
        float v[9];
        std::memcpy(v, data.data() + 84 + std::size_t(t) * 50 + 12, sizeof v);
        tris.push_back({Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]), Vec3(v[6], v[7], v[8])});
      }
      return true;
    }
  }
  return false;  // this example's bucket is a binary STL
}

// Mass properties of a thin shell of mass M spread evenly over the mesh area: centre of mass
// and the inertia tensor about it. Per triangle, int x x^T dA = A/12 (sum v v^T + s s^T), s =
// v0 + v1 + v2 (exact for a triangle).
void shellMassProperties(const std::vector<std::array<Vec3, 3>>& tris, double M, Vec3& com,
                         Mat3& inertia) {
  double area = 0.0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  for (const auto& t : tris) {
    const double a = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
    const Vec3 s = t[0] + t[1] + t[2];
    area += a;
    first += a * s / 3.0;
    second += a / 12.0 * (t[0] * t[0].transpose() + t[1] * t[1].transpose() +
                          t[2] * t[2].transpose() + s * s.transpose());
  }
  com = first / area;
  const Mat3 S = M / area * second - M * com * com.transpose();  // about the centre of mass
  inertia = S.trace() * Mat3::Identity() - S;
}

int runBucket(const Options& o) {
  World* w = nullptr;
  std::unique_ptr<World> holder;
  Result<std::shared_ptr<const Model>> m = loadWithBed("configs/bullet_bucket.yaml", w, holder);
  if (!m) return fail(m.error().message);
  const Model& model = **m;
  if (Status s = addModelTools(*w); !s) return fail(s.error().message);
  const ToolId tool = findTool(*w, "bucket");
  if (!tool.valid()) return fail("configs/bullet_bucket.yaml: no tool named 'bucket'");
  const ToolSpec& spec = *toolSpec(*w, tool);
  const double scale = spec.scale;
  const double R = 60.0 * scale, halfWidth = 50.0 * scale;  // meshes/README.md
  // the bucket's shell: mass properties in the tool frame, principal axes
  std::vector<std::array<Vec3, 3>> tris;
  if (!readStl(spec.mesh, tris)) return fail(spec.mesh + ": cannot read it as a binary STL");
  for (auto& t : tris)
    for (Vec3& v : t) v *= scale;
  const double mass = 0.3;
  Vec3 com;
  Mat3 inertia;
  shellMassProperties(tris, mass, com, inertia);
  Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia);
  Mat3 axes = eig.eigenvectors();  // columns: principal axes, tool frame
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  const Quat axesQ(axes);
  // the tool frame in the body's COM frame: b = axes^T (v - com)
  const btTransform toolInBody = transformToBullet(-(axesQ.conjugate() * com), axesQ.conjugate());

  // the arm: the hinge axis (world -y) is L above the wrap's centre at the bottom of the swing,
  // rigid with the bucket. At the bottom the bucket is turned so its lip (at -20 degrees in the
  // mesh) is its lowest point, 10 mm under the bed surface, teeth pointing +x (the way it
  // moves) and the opening ahead; the swing starts 40 degrees back (teeth just above the bed)
  // and ends 60 degrees forward, the bucket curled up with its load.
  const double L = 40e-3, dig = 10e-3;
  const double phi0 = -40.0 * std::numbers::pi / 180.0, phi1 = 60.0 * std::numbers::pi / 180.0;
  const Vec3 axisWorld = -Vec3::UnitY();
  const Vec3 c = 0.5 * (model.container.lo + model.container.hi);
  const double surface =
      scenes::bedSurfaceUnder(*w, model.container, c.x(), c.y(), L + R, halfWidth);
  const Vec3 pivot(c.x(), c.y(), surface - dig + L + R);
  const Quat qBottom(Eigen::AngleAxisd(70.0 * std::numbers::pi / 180.0, Vec3::UnitY()));
  auto arm = [&](double phi) { return Quat(Eigen::AngleAxisd(phi, axisWorld)); };
  ToolPose start;
  start.position = pivot + arm(phi0) * Vec3(0, 0, -L);
  start.orientation = arm(phi0) * qBottom;
  const Quat q0 = start.orientation;
  if (Status s = setToolPose(*w, tool, start); !s) return fail(s.error().message);
  const Vec3 bodyX = start.position + q0 * com;
  const Quat bodyQ = q0 * axesQ;
  scenes::BulletWorld bullet(model.gravity);
  // the body only meets the world through the hinge and the DEM: a small sphere, no response
  auto shape = std::make_unique<btSphereShape>(btScalar(0.005));
  btRigidBody* body = bullet.addBody(std::move(shape), mass, toBullet(eig.eigenvalues()),
                                     transformToBullet(bodyX, bodyQ));
  body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
  BulletCoupling coupling(*w, bullet.world);
  if (Status s = coupling.bind(tool, body, toolInBody); !s) return fail(s.error().message);
  const Vec3 pivotInBody = bodyQ.conjugate() * (pivot - bodyX);
  const Vec3 axisInBody = bodyQ.conjugate() * axisWorld;
  auto hinge = std::make_unique<btHingeConstraint>(*body, toBullet(pivotInBody), toBullet(axisInBody));
  const double omega = 4.0, maxTorque = 0.2;
  const double H = coupling.hostStep(o.substeps);
  hinge->enableAngularMotor(true, btScalar(omega), btScalar(maxTorque * H));
  bullet.addConstraint(std::move(hinge), true);

  // particles inside the bucket: between the side plates, inside the wrap's circle, on the
  // wrap's side of the chord from the lip (-20 degrees) to the rim (+120 degrees); those above
  // the bed's surface have been lifted out of it
  const double la = -20.0 * std::numbers::pi / 180.0, ra = 120.0 * std::numbers::pi / 180.0;
  const Eigen::Vector2d lip(std::cos(la), std::sin(la)), rim(std::cos(ra), std::sin(ra));
  auto inside = [&](double& aboveSurface) {
    const ToolPose p = toolPose(*w, tool);
    const ParticleState& ps = w->particles();
    int n = 0, up = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const Vec3 u = p.orientation.conjugate() * (Vec3(ps.x[i], ps.y[i], ps.z[i]) - p.position) / R;
      if (std::abs(u.y()) * R > halfWidth || u.x() * u.x() + u.z() * u.z() > 1.0) continue;
      const Eigen::Vector2d q(u.x(), u.z()), e = rim - lip, d = q - lip;
      if (e.x() * d.y() - e.y() * d.x() < 0.0) continue;  // the open side of the chord
      ++n;
      if (ps.z[i] > surface) ++up;
    }
    aboveSurface = up;
    return n;
  };
  const double seconds = o.seconds > 0 ? o.seconds : 3.0;  // stops at the swing's end
  std::printf("# bucket: %zu particles, dt %.4g s, %lld DEM substeps per Bullet step (%.4g s); %zu "
              "triangles, %g kg, centre of mass %.2f mm from the wrap axis, principal inertia (%.3g, "
              "%.3g, %.3g) kg m^2; motor %g rad/s, at most %g N m; bed surface %.2f mm\n",
              w->particleCount(), w->dt(), (long long)o.substeps, H, toolTriangleCount(*w, tool),
              mass, com.norm() * 1e3, eig.eigenvalues()[0], eig.eigenvalues()[1],
              eig.eigenvalues()[2], omega, maxTorque, surface * 1e3);
  std::printf("# time_s, arm_angle_deg, omega_rad_s, dem_torque_about_hinge_Nm, fx_N, fz_N, "
              "in_bucket, of_them_above_surface\n");
  const double t0 = w->time();
  const int64_t n = std::llround(seconds / H);
  double peak = 0.0, slowest = omega;
  bool upToSpeed = false;  // the motor starts the bucket from rest
  for (int64_t k = 1; k <= n; ++k) {
    if (Status s = coupling.step(o.substeps); !s) return fail(s.error().message);
    const Wrench& f = coupling.wrench(0);
    const Vec3 comW = fromBullet(body->getCenterOfMassPosition());
    const Vec3 centre = fromBullet(body->getCenterOfMassTransform() * toolInBody.getOrigin());
    const double phi = std::atan2(centre.x() - pivot.x(), pivot.z() - centre.z());
    const bool last = k == n || phi >= phi1;
    const double tHinge = (f.torque + (comW - pivot).cross(f.force)).dot(axisWorld);
    const double wNow = fromBullet(body->getAngularVelocity()).dot(axisWorld);
    peak = std::max(peak, std::abs(tHinge));
    upToSpeed = upToSpeed || wNow > 0.99 * omega;
    if (upToSpeed) slowest = std::min(slowest, wNow);
    if (k % o.every == 0 || last) {
      double up = 0;
      const int in = inside(up);
      std::printf("%.5f, %.2f, %.4f, %.5f, %.5f, %.5f, %d, %d\n", w->time() - t0,
                  phi * 180.0 / std::numbers::pi, wNow, tHinge, f.force.x(), f.force.z(), in,
                  int(up));
    }
    if (last) break;
  }
  double up = 0;
  const int in = inside(up);
  std::printf("# end: %d particles in the bucket, %d above the bed surface; peak DEM torque about "
              "the hinge %.4f N m; slowest speed once up to speed %.3f rad/s (motor target %g)\n",
              in, int(up), peak, slowest, omega);
  for (const std::string& warn : toolWarnings(*w, tool)) std::fprintf(stderr, "%s\n", warn.c_str());
  return 0;
}

const dem::cli::Program kProgram{
    "dem_bullet_examples",
    "usage: dem_bullet_examples box|bucket [options]\n"
    "Two-way coupling of mesh tools with Bullet rigid bodies (dem::bullet); run from the\n"
    "repository root (the scenes are read from configs/).\n"
    "  box          configs/bullet_box_drop.yaml: a free box let go above the bed lands and\n"
    "               rests on it\n"
    "  bucket       configs/bullet_bucket.yaml: a bucket on a motor-driven hinge sweeps\n"
    "               through the bed and lifts the load out\n"
    "  --seconds T  simulated time (default 0.25 for box, 3 for bucket)\n"
    "  --substeps K DEM steps per Bullet step (default 10)\n"
    "  --threads N  OpenMP threads\n"
    "  --every N    Bullet steps per printed row (default 20)\n"
    "  -h, --help   this text\n"
    "  --version    the program, the engine's source commit and the build type\n"
    "Exit status 0 on success, 1 on an error, 2 on bad usage.\n"};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return dem::cli::badUsage(kProgram);
  const std::string which = argv[1];
  if (const auto rc = dem::cli::standardOption(kProgram, which)) return *rc;
  if (which != "box" && which != "bucket")
    return which.rfind("-", 0) == 0
               ? dem::cli::unknownOption(kProgram, which)
               : dem::cli::usageError(kProgram, "expected 'box' or 'bucket', got '%s'",
                                      which.c_str());
  Options o;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (const auto rc = dem::cli::standardOption(kProgram, a)) return *rc;
    if (a != "--seconds" && a != "--substeps" && a != "--threads" && a != "--every")
      return dem::cli::unknownOption(kProgram, a);
    if (i + 1 >= argc) return dem::cli::missingValue(kProgram, a);
    const char* text = argv[++i];
    // counts are whole numbers (2.5 substeps is a typo, not 2)
    auto count = [&](int64_t hi) {
      return dem::cli::wholeNumberOption("dem_bullet_examples", a.c_str(), text, 1, hi);
    };
    if (a == "--seconds") {
      const auto v = dem::cli::positiveNumberOption("dem_bullet_examples", a.c_str(), text);
      if (!v) return 2;
      o.seconds = *v;
    } else if (a == "--substeps") {
      const auto v = count(int64_t(1) << 40);
      if (!v) return 2;
      o.substeps = *v;
    } else if (a == "--threads") {
      const auto v = count(dem::cli::kMaxThreads);
      if (!v) return 2;
      omp_set_num_threads(int(*v));
    } else if (a == "--every") {
      const auto v = count(1 << 30);
      if (!v) return 2;
      o.every = int(*v);
    }
  }
  return which == "box" ? runBox(o) : runBucket(o);
}
