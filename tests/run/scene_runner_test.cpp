// The scene runner takes a code-built scene from an empty box to a finished run with all its
// files, and a run interrupted after its checkpoints and resumed ends bit-identical to one
// that never stopped.
#include <catch2/catch.hpp>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "dem/stop_request.hpp"
#include "dem/packing.hpp"
#include "dem/particle_file.hpp"
#include "dem/world.hpp"
#include "io/binary_io.hpp"
#include "output/output_effect.hpp"
#include "run/progress.hpp"
#include "dem/run.hpp"
#include "scenes/materials.hpp"

using namespace dem;
namespace fs = std::filesystem;

namespace {

// 200 glass beads of 1 mm poured into a 6 x 6 mm box; soft springs keep the step large
Scene tinyBox(double duration) {
  auto m = scenes::beadsAndWallModel({"glass", 2500}, "steel",
                                     scenes::pairParams(100, 80, 0.5, 0.4, 0.1));
  const int g = scenes::kBeadMaterial, s = scenes::kWallMaterial;
  m->name = "tiny_box";
  m->sourceFile = "<tiny_box>";
  m->effects.gravity = m->effects.rotation = m->effects.friction = m->effects.rolling = true;
  m->effects.walls = true;
  const double L = 6e-3;
  m->container.lo = Vec3(0, 0, 0);
  m->container.hi = Vec3(L, L, 14e-3);
  m->walls = {{"floor", Vec3(0, 0, 0), Vec3(0, 0, 1), s},  {"x0", Vec3(0, 0, 0), Vec3(1, 0, 0), s},
              {"x1", Vec3(L, 0, 0), Vec3(-1, 0, 0), s},    {"y0", Vec3(0, 0, 0), Vec3(0, 1, 0), s},
              {"y1", Vec3(0, L, 0), Vec3(0, -1, 0), s}};
  Scene sc;
  sc.bed.source = BedSpec::Source::Falling;
  FallingBedSpec& f = sc.bed.falling;
  f.count = 200;
  f.region.lo = Vec3(0, 0, 0);
  f.region.hi = Vec3(L, L, 14e-3);
  f.sizes.kind = SizeDistribution::Kind::Uniform;
  f.sizes.dMin = 0.9e-3;
  f.sizes.dMax = 1.1e-3;
  f.material = g;
  f.seed = 7;
  f.initialSpeed = 0.01;
  f.muS0 = 0.1;
  f.muR0 = 0.0;
  f.settleTime = 0.06;
  f.relaxKinetic = 1e-12;
  f.maxRelaxTime = 0.02;
  m->timeStep.fractionOfContactTime = 0.1;
  sc.output.vtuInterval = 5e-3;
  sc.output.seriesInterval = 1e-3;
  sc.output.checkpointInterval = 5e-3;
  sc.output.progressInterval = 0.0;
  sc.run.duration = duration;
  REQUIRE(m->validate().ok());
  sc.model = m;
  return sc;
}

std::string freshDir(const std::string& name) {
  const fs::path d = fs::path(DEM_BINARY_DIR) / "test-output" / name;
  fs::remove_all(d);
  return d.string();
}

std::string file(const std::string& dir, const std::string& f) {
  auto r = io::readFile((fs::path(dir) / f).string());
  return r ? *r : std::string("<missing " + f + ">");
}

// A quiet single-thread run into dir (the runs these tests compare bit for bit).
RunOptions quietRunInto(const std::string& dir) {
  RunOptions opt;
  opt.quiet = true;
  opt.threads = 1;
  opt.outDir = dir;
  return opt;
}

}  // namespace

TEST_CASE("a poured box runs end to end, and a resumed run matches it bit for bit", "[run]") {
  const Scene scene = tinyBox(0.02);
  const auto& model = scene.model;
  const std::string a = freshDir("runner_a"), b = freshDir("runner_b");
  RunOptions opt = quietRunInto(a);
  auto ra = runScene(scene, opt);
  REQUIRE(ra.ok());
  CHECK(ra->finished);
  CHECK_FALSE(ra->bedReused);
  CHECK(ra->particles == 200);
  // the step is the configured fraction of the contact time, below the stability limit
  CHECK(ra->dt == Approx(0.1 * ra->contactTime).epsilon(1e-12));
  CHECK(ra->dt < ra->stableStepLimit);
  CHECK(ra->steps == std::llround(0.02 / ra->dt));
  // phi_0 is the packing of the bed's interior slab, two mean diameters in from the walls,
  // floor and free surface (dem/packing.hpp)
  {
    auto bed = World::loadCheckpoint(model, (fs::path(a) / "bed.ckpt").string());
    REQUIRE(bed.ok());
    const double dMean = bed->particles().meanDiameter();
    CHECK(ra->phi0 == measurePacking(*bed, model->container, 2.0 * dMean).phi);
    // A box 6 beads wide has no bulk: that slab is 2 x 2 x 1.8 d here, about 7 beads'
    // volume, and its phi_0 scatters by +-0.03 from seed to seed (0.57-0.68 over twelve
    // seeds), a number of the box rather than of the packing. The largest window it affords,
    // one diameter in (4 x 4 x 3.8 d, about 70 beads' volume), reads 0.597 +- 0.007 over the
    // twelve seeds (the second wall layer inside it averages out over a layer period). A
    // poured bed of frictional beads is a random packing: between random loose packing
    // (about 0.55) and random close packing (about 0.64 for beads within 10% of one size).
    // Above it the bed has crystallised or the measure counts wrongly.
    const double phi = measurePacking(*bed, model->container, dMean).phi;
    INFO("phi one diameter in from the walls, floor and surface: " << phi);
    CHECK(phi > 0.55);
    CHECK(phi < 0.64);
  }
  // a few contacts per bead
  CHECK(ra->coordination > 2.5);
  CHECK(ra->coordination < 7.0);
  CHECK(ra->settleTime >= 0.06);
  for (const char* f : {"bed.ckpt", "bed.json", "run.ckpt", "final.ckpt", "summary.json",
                        "series.csv", "particles.pvd", "particles_000000.vtu",
                        "particles_000004.vtu"})
    CHECK(fs::exists(fs::path(a) / f));
  // the first series row is the bed at rest on the floor, touching
  {
    const std::string series = file(a, "series.csv");
    const std::size_t row = series.find('\n') + 1;
    std::vector<double> f;
    for (std::size_t at = row; f.size() < 9; ++at) {
      f.push_back(std::strtod(series.c_str() + at, nullptr));
      at = series.find_first_of(",\n", at);
    }
    CHECK(f[4] > 1.5 * 200 / 2);  // contacts: Z > 1.5
    CHECK(f[5] > 0);              // wall contacts
    CHECK(f[7] < 0.02);           // overlaps stay below 2% of d
  }
  const std::string summary = file(a, "summary.json");
  for (const char* k : {"\"particles\": 200", "\"dt_s\"", "\"steps\"", "\"phi0\"", "\"Z\"",
                        "\"contact_time_s\"", "\"stable_step_limit_s\"", "\"wall_time_s\"",
                        "\"particle_steps_per_s\"", "\"settle_time_s\"", "\"relax_time_s\""})
    CHECK(summary.find(k) != std::string::npos);

  // a finished run is kept: an error without --overwrite, nothing to do with --resume
  CHECK_FALSE(runScene(scene, opt).ok());
  RunOptions again = opt;
  again.resume = true;
  auto rr = runScene(scene, again);
  REQUIRE(rr.ok());
  CHECK(rr->alreadyFinished);

  // interrupted at 12 ms (checkpoints at 5 and 10 ms), on the same bed and on 2 threads,
  // then resumed
  RunOptions ob = opt;
  ob.outDir = b;
  ob.bedCheckpoint = (fs::path(a) / "bed.ckpt").string();
  ob.stopAfter = 0.012;
  ob.threads = 2;  // results do not depend on the thread count either
  auto rb = runScene(scene, ob);
  REQUIRE(rb.ok());
  CHECK_FALSE(rb->finished);
  CHECK(rb->bedReused);
  CHECK_FALSE(fs::exists(fs::path(b) / "summary.json"));
  ob.stopAfter = -1.0;
  ob.resume = true;
  auto rc = runScene(scene, ob);
  REQUIRE(rc.ok());
  CHECK(rc->finished);
  CHECK(rc->resumed);
  // it lost the 2 ms after the last checkpoint, no more
  const int64_t every = output::stepsPerInterval(5e-3, ra->dt);
  CHECK(rc->resumedFromStep == ra->runStartStep + 2 * every);

  auto fa = loadRunCheckpoint(scene, (fs::path(a) / "final.ckpt").string());
  auto fb = loadRunCheckpoint(scene, (fs::path(b) / "final.ckpt").string());
  REQUIRE(fa.ok());
  REQUIRE(fb.ok());
  CHECK(fa->stepCount() == fb->stepCount());
  CHECK(fa->time() == fb->time());
  const ParticleState &pa = fa->particles(), &pb = fb->particles();
  REQUIRE(pa.size() == pb.size());
  CHECK(pa.id == pb.id);
  CHECK(pa.x == pb.x);
  CHECK(pa.y == pb.y);
  CHECK(pa.z == pb.z);
  CHECK(pa.vx == pb.vx);
  CHECK(pa.vz == pb.vz);
  CHECK(pa.wy == pb.wy);
  CHECK(pa.fz == pb.fz);
  // and the files it wrote are the same as if it had never stopped
  CHECK(file(a, "series.csv") == file(b, "series.csv"));
  CHECK(file(a, "particles.pvd") == file(b, "particles.pvd"));
  CHECK(file(a, "particles_000004.vtu") == file(b, "particles_000004.vtu"));
  // the bed settled under gravity: the run barely moves it
  CHECK(fa->stats().maxSpeed < 0.05);

  // --overwrite replaces the finished run: same bed reused, stale snapshots removed, and the
  // same result again
  { std::ofstream((fs::path(a) / "particles_000099.vtu").string()) << "stale"; }
  const std::string finalA = file(a, "final.ckpt");
  RunOptions ow = opt;
  ow.overwrite = true;
  auto ro = runScene(scene, ow);
  REQUIRE(ro.ok());
  CHECK(ro->finished);
  CHECK(ro->bedReused);
  CHECK_FALSE(fs::exists(fs::path(a) / "particles_000099.vtu"));
  CHECK(file(a, "final.ckpt") == finalA);
}

TEST_CASE("a scene without an output folder or bed is refused with a message", "[run]") {
  Scene sc = tinyBox(0.01);
  RunOptions opt;
  opt.quiet = true;
  auto r = runScene(sc, opt);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("output") != std::string::npos);
  sc.bed.source = BedSpec::Source::None;
  opt.outDir = freshDir("runner_nobed");
  r = runScene(sc, opt);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("bed") != std::string::npos);
}

TEST_CASE("the cost estimate sizes the step like the world does", "[run]") {
  const Scene sc = tinyBox(0.02);
  auto c = estimateCost(sc);
  REQUIRE(c.ok());
  CHECK(c->particles == 200);
  World w(sc.model);
  w.addParticle(Vec3(1e-3, 1e-3, 1e-3), 0.45e-3, 0);  // the smallest bead
  REQUIRE(w.resolveTimeStep().ok());
  CHECK(c->dt == Approx(w.dt()).epsilon(1e-12));
  CHECK(c->runSteps == std::llround(0.02 / w.dt()));
  CHECK(c->memoryBytes > 200 * 150.0);
  const auto lines = nonDefaultSettings(sc);
  bool duration = false, bed = false;
  for (const auto& l : lines) {
    duration |= l.rfind("run.duration = 0.02 s", 0) == 0;
    bed |= l.rfind("bed = falling, 200 particles", 0) == 0;
  }
  CHECK(duration);
  CHECK(bed);
}

TEST_CASE("a progress line shows phase, bar, step, time, rate and ETA", "[run]") {
  const std::string l = Progress::formatLine("run", 1200, 0.5, 2.0, 3000.0, 125.0, 8);
  CHECK(l.find("[##......]") != std::string::npos);
  CHECK(l.find("25.0%") != std::string::npos);
  CHECK(l.find("step 1200") != std::string::npos);
  CHECK(l.find("t 0.5/2 s") != std::string::npos);
  CHECK(l.find("3e+03 steps/s") != std::string::npos);
  CHECK(l.find("ETA 2m05s") != std::string::npos);
}

TEST_CASE("the ETA of a resumed phase counts only this run's progress", "[run]") {
  // from the start: 10 s for 0.25 of 1.0 -> 30 s left
  CHECK(Progress::etaSeconds(10.0, 0.0, 0.25, 1.0) == Approx(30.0));
  // resumed at 0.5: 10 s for 0.1 more -> 0.4 left takes 40 s (not 10 * 0.4 / 0.6)
  CHECK(Progress::etaSeconds(10.0, 0.5, 0.6, 1.0) == Approx(40.0));
  CHECK(Progress::etaSeconds(10.0, 0.5, 0.5, 1.0) < 0.0);  // no progress yet: unknown
  CHECK(Progress::etaSeconds(10.0, 0.5, 1.0, 1.0) == 0.0);   // done
}

TEST_CASE("a stop request ends a run with a checkpoint at the step in hand, and the same call "
          "resumes it bit for bit", "[run]") {
  const Scene scene = tinyBox(0.01);
  const std::string a = freshDir("stop_a"), b = freshDir("stop_b");
  RunOptions opt = quietRunInto(a);
  auto ra = runScene(scene, opt);  // uninterrupted
  REQUIRE(ra.ok());
  REQUIRE(ra->finished);

  // requested before the call: the bed's preparation stops at its first check with its own
  // checkpoint, then the run (started on the next call) at its first
  RunOptions ob = opt;
  ob.outDir = b;
  ob.resume = true;
  requestStop();
  auto r1 = runScene(scene, ob);
  REQUIRE(r1.ok());
  CHECK(r1->bedInterrupted);
  CHECK_FALSE(r1->finished);
  CHECK(fs::exists(fs::path(b) / "bed.partial.ckpt"));
  CHECK_FALSE(fs::exists(fs::path(b) / "bed.ckpt"));
  clearStopRequest();
  // the bed resumes and finishes; the run is stopped after its first batch of steps
  int64_t stopAt = -1;
  {
    RunOptions stopSoon = ob;
    stopSoon.stopAfter = 0.0;  // prepare only: the bed.ckpt of the resumed preparation
    auto r2 = runScene(scene, stopSoon);
    REQUIRE(r2.ok());
    CHECK(r2->bedResumed);
    CHECK(fs::exists(fs::path(b) / "bed.ckpt"));
    requestStop();
    auto r3 = runScene(scene, ob);
    clearStopRequest();
    REQUIRE(r3.ok());
    CHECK(r3->stoppedOnRequest);
    CHECK_FALSE(r3->finished);
    CHECK(fs::exists(fs::path(b) / "run.ckpt"));
    CHECK_FALSE(fs::exists(fs::path(b) / "summary.json"));
    auto at = loadRunCheckpoint(scene, (fs::path(b) / "run.ckpt").string());
    REQUIRE(at.ok());
    stopAt = at->stepCount();
    CHECK(stopAt > r3->runStartStep);  // the checkpoint is the step it stopped at, not the start
  }
  auto r4 = runScene(scene, ob);
  REQUIRE(r4.ok());
  CHECK(r4->finished);
  CHECK(r4->resumed);
  CHECK(r4->resumedFromStep == stopAt);
  auto fa = loadRunCheckpoint(scene, (fs::path(a) / "final.ckpt").string());
  auto fb = loadRunCheckpoint(scene, (fs::path(b) / "final.ckpt").string());
  REQUIRE(fa.ok());
  REQUIRE(fb.ok());
  CHECK(fa->stepCount() == fb->stepCount());
  // the same state particle by particle (the slots may be sorted in another order: a resumed
  // run rebuilds its list at the load, so its Morton re-sorts fall on other steps)
  const ParticleState &pa = fa->particles(), &pb = fb->particles();
  REQUIRE(pa.size() == pb.size());
  const std::vector<int32_t> ia = pa.slotsInIdOrder(), ib = pb.slotsInIdOrder();
  bool same = true;
  for (std::size_t k = 0; k < ia.size(); ++k) {
    const int32_t i = ia[k], j = ib[k];
    same = same && pa.id[i] == pb.id[j] && pa.x[i] == pb.x[j] && pa.y[i] == pb.y[j] &&
           pa.z[i] == pb.z[j] && pa.vx[i] == pb.vx[j] && pa.vz[i] == pb.vz[j] &&
           pa.wy[i] == pb.wy[j];
  }
  CHECK(same);
  CHECK(file(a, "series.csv") == file(b, "series.csv"));
}

TEST_CASE("SIGTERM sets the stop request once the handlers are installed", "[run]") {
  clearStopRequest();
  installStopOnSignals();
  CHECK_FALSE(stopRequested());
  std::raise(SIGTERM);  // the handler notes it and restores the default action
  CHECK(stopRequested());
  clearStopRequest();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

TEST_CASE("a bed read from a particle file reports its packing and coordination", "[run]") {
  // the poured bed of tinyBox, written to a file and read back as a file bed: the same
  // positions, so the same phi_0 and the same contacts (a file bed once reported Z = 0: no
  // step had built its neighbour list)
  const Scene poured = tinyBox(0.0);
  const std::string a = freshDir("file_bed_a"), b = freshDir("file_bed_b");
  RunOptions opt = quietRunInto(a);
  auto ra = runScene(poured, opt);
  REQUIRE(ra.ok());
  REQUIRE(ra->coordination > 2.5);
  auto bed = World::loadCheckpoint(poured.model, (fs::path(a) / "bed.ckpt").string());
  REQUIRE(bed.ok());
  const std::string csv = (fs::path(b) / "bed.csv").string();
  fs::create_directories(b);
  REQUIRE(io::writeParticleFile(csv, *bed).ok());
  Scene m = poured;
  m.bed.source = BedSpec::Source::File;
  m.bed.file.path = csv;
  m.bed.file.material = m.bed.falling.material;
  opt.outDir = b;
  auto rb = runScene(m, opt);
  REQUIRE(rb.ok());
  CHECK(rb->particles == ra->particles);
  CHECK(rb->phi0 == Approx(ra->phi0).epsilon(1e-9));
  CHECK(rb->coordination == Approx(ra->coordination).epsilon(1e-9));
  // the cost estimate reads the file before the run: its particles, and the step the run
  // took, to the bit (the lightest particle of each material sets both)
  auto c = estimateCost(m);
  REQUIRE(c.ok());
  CHECK(c->particles == rb->particles);
  CHECK(c->dt == rb->dt);
  CHECK(c->contactTime == rb->contactTime);
  CHECK(c->prepareStepsMax == 0);
  const ParticleState& p = bed->particles();
  double dMin = 1.0, dMax = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    dMin = std::min(dMin, 2.0 * p.radius[i]);
    dMax = std::max(dMax, 2.0 * p.radius[i]);
  }
  CHECK(c->sizes.dMin == dMin);
  CHECK(c->sizes.dMax == dMax);
  CHECK(c->sizes.dMedian > dMin);
  CHECK(c->sizes.dMedian < dMax);
  CHECK(c->sizes.material == m.bed.file.material);
}

TEST_CASE("the cost estimate reads a bed file: its sizes, the step of each material's lightest "
          "particle, and its errors by file and line", "[run]") {
  const std::string d = freshDir("file_bed_errors");
  fs::create_directories(d);
  Scene sc = tinyBox(0.0);
  auto m = std::make_shared<Model>(*sc.model);  // (a material is added below)
  sc.model = m;
  sc.bed.source = BedSpec::Source::File;
  sc.bed.file.material = sc.bed.falling.material;
  const auto estimateOf = [&](const std::string& name, const std::string& text) {
    const std::string path = (fs::path(d) / name).string();
    std::ofstream(path) << text;
    sc.bed.file.path = path;
    return estimateCost(sc);
  };
  // three beads, the median one of 1 mm
  auto ok = estimateOf("three.csv", "x,y,z,radius\n1e-3,1e-3,1e-3,0.4e-3\n"
                                    "3e-3,1e-3,1e-3,0.5e-3\n5e-3,1e-3,1e-3,0.6e-3\n");
  REQUIRE(ok.ok());
  CHECK(ok->particles == 3);
  CHECK(ok->sizes.dMin == 0.8e-3);
  CHECK(ok->sizes.dMedian == 1.0e-3);
  CHECK(ok->sizes.dMax == 1.2e-3);
  // the smallest bead's contact, as the world sizes it
  World w(m);
  w.addParticle(Vec3(1e-3, 1e-3, 1e-3), 0.4e-3, sc.bed.file.material);
  REQUIRE(w.resolveTimeStep().ok());
  CHECK(ok->dt == w.dt());
  // two materials: the step is set by the lightest particle of each, here a larger bead of a
  // light material, not the smallest bead
  const int cork = m->materials.add({"cork", 300});
  const PairParams& gg = m->materials.pair(0, 0);
  m->materials.setPair(cork, cork, gg);
  m->materials.setPair(cork, 0, gg);
  m->materials.setPair(cork, 1, gg);
  REQUIRE(m->validate().ok());
  auto two = estimateOf("two.csv", "x y z radius material\n1e-3 1e-3 1e-3 0.4e-3 glass\n"
                                   "3e-3 1e-3 1e-3 0.45e-3 cork\n5e-3 1e-3 1e-3 0.5e-3 cork\n");
  REQUIRE(two.ok());
  CHECK(two->sizes.material == cork);  // most of its particles
  CHECK(two->sizes.dMin == 0.8e-3);
  World w2(m);
  w2.addParticle(Vec3(1e-3, 1e-3, 1e-3), 0.4e-3, 0);
  w2.addParticle(Vec3(3e-3, 1e-3, 1e-3), 0.45e-3, cork);
  REQUIRE(w2.resolveTimeStep().ok());
  CHECK(two->dt == w2.dt());
  CHECK(two->dt < 0.9 * ok->dt);  // the cork bead's contact is the shorter
  // a centre outside the container: the file and its line
  auto outside = estimateOf("outside.csv", "1e-3,1e-3,1e-3,0.5e-3\n9e-3,1e-3,1e-3,0.5e-3\n");
  REQUIRE_FALSE(outside.ok());
  INFO(outside.error().message);
  CHECK(outside.error().message.find("outside.csv:2") != std::string::npos);
  CHECK(outside.error().message.find("inside the container") != std::string::npos);
  // a malformed number
  auto bad = estimateOf("bad.csv", "1e-3,1e-3,1e-3,0.5e-3\n1e-3,1e-3,x,0.5e-3\n");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("bad.csv:2") != std::string::npos);
  // no particles at all
  auto empty = estimateOf("empty.csv", "# nothing\n");
  REQUIRE_FALSE(empty.ok());
  CHECK(empty.error().message.find("empty.csv") != std::string::npos);
  CHECK(empty.error().message.find("at least one particle") != std::string::npos);
}
