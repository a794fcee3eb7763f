// The plate drag's phases on their own (engine/study/plate_drag_phases.hpp): the bed, the
// insertion, the relax and the drag on a tiny scene, each checked for what it promises; the
// measures on a drag series and surfaces made by hand, against values worked out by hand.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "study/plate_drag_phases.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kScene = std::string(DEM_SOURCE_DIR) + "/tests/study/tiny_scene.yaml";

double totalParticleVolume(const dem::ParticleState& p) {
  double v = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) v += 4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3);
  return v;
}

double sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

}  // namespace

TEST_CASE("the bed, the insertion, the relax and the drag each leave the run as they promise",
          "[study][plate_drag]") {
  auto cfg = dem::loadPlateDragConfig(kScene);
  REQUIRE(cfg.ok());
  const std::string out = (fs::path(DEM_BINARY_DIR) / "study_plate_drag_phases").string();
  fs::remove_all(out);
  dem::PlateDragOptions opt;
  opt.outDir = out;
  opt.quiet = true;
  opt.threads = 1;
  const dem::PlateDragSpec& d = cfg->drag;
  const dem::Scene scene = dem::plateDragScene(cfg->scene, nullptr);

  // 1. the bed: prepared without the plate in <out>/bed, with its free surface measured
  auto bed = dem::preparePlateDragBed(scene, opt, out);
  REQUIRE(bed.ok());
  CHECK_FALSE(bed->bedInterrupted);
  CHECK(bed->outDir == (fs::path(out) / "bed").string());
  CHECK(fs::exists(fs::path(out) / "bed/bed.ckpt"));
  // 700 spheres of 3 mm poured into a 50 x 27 mm box: a few layers, well below its 40 mm walls
  CHECK(bed->surface > 0.006);
  CHECK(bed->surface < 0.02);
  CHECK(bed->phi0 > 0.5);
  CHECK(bed->phi0 < 0.65);
  auto untouched = dem::World::loadCheckpoint(scene.model, bed->outDir + "/bed.ckpt");
  REQUIRE(untouched.ok());
  const std::size_t bedParticles = untouched->particleCount();

  // 2. the insertion: the plate's lowest point d below the surface, nothing in its box
  dem::PlateDragRun run(cfg->file, scene, d, opt, out);
  CHECK_FALSE(dem::hasStoppedDrag(run));
  REQUIRE(dem::insertPlate(run, *bed, false).ok());
  dem::World& w = *run.world;
  REQUIRE(run.plateId.valid());
  const dem::Aabb plate = dem::plateStartBounds(run);
  CHECK(plate.lo.z() == Approx(bed->surface - d.depth).margin(1e-12));
  const dem::ToolPose pose = dem::toolPose(w, run.plateId);
  CHECK(pose.position.x() == run.state.x0);
  CHECK(pose.position.z() == run.state.z0);
  CHECK(run.state.removed > 0);
  CHECK(w.particleCount() + std::size_t(run.state.removed) == bedParticles);
  const dem::ParticleState& p = w.particles();
  int inBox = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    inBox += p.x[i] > plate.lo.x() - r && p.x[i] < plate.hi.x() + r && p.y[i] > plate.lo.y() - r &&
             p.y[i] < plate.hi.y() + r && p.z[i] > plate.lo.z() - r && p.z[i] < plate.hi.z() + r;
  }
  CHECK(inBox == 0);
  // the surface before on bins of profile_bin_mm, and every remaining particle's volume in them
  REQUIRE(run.before.x.size() == 25);  // 50 mm / 2 mm
  // (less the slivers of the spheres pressed into the end walls, below 1e-6 of the volume)
  CHECK(sum(run.before.volume) == Approx(totalParticleVolume(p)).epsilon(1e-6));
  dem::SurfaceProfile written;
  REQUIRE(dem::readProfile(run.file("surface_before.csv"), written));
  CHECK(written.hFull == run.before.hFull);
  CHECK(written.volume == run.before.volume);
  CHECK(run.state.tStart == Approx(w.time() + d.relaxTime).margin(1e-15));

  // 3. the relax: to the drag's start (at most one overlap sample past it), the plate at rest
  //    until then and on the ramp after it
  auto relaxed = dem::relaxPlate(run);
  REQUIRE(relaxed.ok());
  CHECK(*relaxed == dem::PhaseEnd::Finished);
  CHECK(w.time() >= run.state.tStart - 0.5 * w.dt());
  CHECK(w.time() < run.state.tStart + dem::kOverlapEvery * w.dt());
  const double tau = std::max(0.0, w.time() - run.state.tStart);
  const dem::ToolPose rested = dem::toolPose(w, run.plateId);
  CHECK(rested.position.x() - run.state.x0 ==
        Approx(0.5 * tau * tau / d.rampTime * d.speed).margin(1e-12));
  CHECK(rested.position.z() == run.state.z0);

  // 4. the drag: the plate travels drag.distance, and the series follows it there
  auto dragged = dem::dragPlate(run);
  REQUIRE(dragged.ok());
  CHECK(dragged->end == dem::PhaseEnd::Finished);
  CHECK(w.time() == Approx(dem::dragEndTime(run)).margin(w.dt()));
  const double travelled = dem::toolPose(w, run.plateId).position.x() - run.state.x0;
  CHECK(travelled == Approx(d.distance).margin(d.speed * w.dt()));
  REQUIRE(run.series.samples().size() > 10);
  // the last full window's mean position: half a window's travel at V short of its end, which
  // is at most one window short of the drag's
  const double window = 1.0 / d.averageRate, lastX = run.series.samples().back().X;
  CHECK(lastX < d.distance - 0.5 * d.speed * window + 1e-6);
  CHECK(lastX > d.distance - 1.5 * d.speed * window - 1e-6);
  // every step of the rest and the drag ran in this call
  const double restAndDrag = d.relaxTime + (dem::dragEndTime(run) - run.state.tStart);
  CHECK(double(dragged->steps) == Approx(restAndDrag / w.dt()).margin(1.0));
  CHECK(dragged->stepsThisCall == dragged->steps);
  CHECK(dragged->maxOverlapOverD > 0.0);
  CHECK(dragged->maxOverlapOverD < 0.1);
  fs::remove_all(out);
}

TEST_CASE("the measures of a drag series and surfaces made by hand are the hand-computed ones",
          "[study][plate_drag]") {
  dem::PlateDragSpec d;
  d.depth = 0.01;
  d.steadyFrom = 0.010;
  d.steadyTo = 0.020;
  d.yieldDistance = 0.005;
  d.phiRanges = {{0.0, 0.004}, {0.004, 0.008}};
  // a rise to 0.5 N at X = 4 mm, a fall to 0.4 N at 6 mm, then 0.30 and 0.34 N alternating
  // over the steady window, and a spike past it that must not count
  const std::vector<double> X = {0,    .002, .004, .006, .008, .010,
                                 .012, .014, .016, .018, .020, .022};
  const std::vector<double> F = {0.1, 0.3, 0.5, 0.4, 0.35, 0.30, 0.34, 0.30, 0.34, 0.30, 0.34, 0.9};
  std::vector<dem::DragSample> series;
  for (std::size_t k = 0; k < X.size(); ++k) series.push_back({double(k) * 0.01, X[k], F[k], 0, 0});
  // ten 2 mm bins over a 20 mm container; the plate starts at x0 = 4 mm, so range 0 is the
  // bins centred at 5 and 7 mm, range 1 those at 9 and 11 mm
  dem::SurfaceProfile before, after;
  for (int i = 0; i < 10; ++i) {
    before.x.push_back(0.001 + 0.002 * i);
    before.h.push_back(0.03);
    before.hFull.push_back(0.03);
    before.volume.push_back(1e-6);
  }
  after = before;
  after.hFull[2] = 0.0297;  // range 0: the surface falls by 0.5 mm on average
  after.hFull[3] = 0.0293;
  after.volume[2] = after.volume[3] = 0.99e-6;  // and loses 2e-8 m^3 of particles
  after.hFull[4] = 0.0302;  // range 1: no mean change, no volume change
  after.hFull[5] = 0.0298;
  dem::SweptSection section;
  section.x0 = 0.004;
  section.width = 0.005;
  section.containerWidth = 0.02;
  const double phi0 = 0.5, bin = 0.002;

  const dem::PlateDragMeasures m =
      dem::measurePlateDrag(d, phi0, series, before, after, bin, section);
  // the steady window holds X = 10 to 20 mm: three of 0.30 and three of 0.34 N
  CHECK(m.drag.steadySamples == 6);
  CHECK(m.drag.meanDrag == Approx(0.32).epsilon(1e-12));
  CHECK(m.drag.sigmaDrag == Approx(std::sqrt(6 * 0.02 * 0.02 / 5)).epsilon(1e-9));
  // F_max up to 5 mm is the 0.5 N peak; F_D at 5 mm is halfway from 0.5 to 0.4 N
  CHECK(m.drag.fmax == Approx(0.5).epsilon(1e-12));
  CHECK(m.drag.f10 == Approx(0.45).epsilon(1e-12));
  CHECK(m.drag.fmaxOverF10 == Approx(0.5 / 0.45).epsilon(1e-12));
  // phi_f (w d + W dh) = phi_0 w d, w d = 5e-5 m^2: range 0, W dh = 0.02 x -0.0005 = -1e-5,
  // so phi_f = 0.5 x 5e-5 / 4e-5 = 0.625; range 1 keeps phi_0
  REQUIRE(m.phiF.size() == 2);
  CHECK(m.phiF[0] == Approx(0.625).epsilon(1e-9));
  CHECK(m.phiF[1] == Approx(0.5).epsilon(1e-9));
  // counted: the particle area change dv / (n bin) = -2e-8 / 0.004 = -5e-6 m^2 adds to the
  // right: (2.5e-5 - 5e-6) / 4e-5 = 0.5
  REQUIRE(m.phiFCounted.size() == 2);
  CHECK(m.phiFCounted[0] == Approx(0.5).epsilon(1e-9));
  CHECK(m.phiFCounted[1] == Approx(0.5).epsilon(1e-9));
  CHECK(m.invalid.empty());  // every measure a number
  CHECK(m.after.hFull == after.hFull);

  // a surface before without the particle volume (an older run's file): no counted phi_f
  dem::SurfaceProfile uncounted = before;
  uncounted.volume.clear();
  const dem::PlateDragMeasures u =
      dem::measurePlateDrag(d, phi0, series, uncounted, after, bin, section);
  CHECK(u.phiF == m.phiF);
  CHECK(u.phiFCounted.empty());
}
