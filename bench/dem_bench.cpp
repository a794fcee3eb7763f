// dem_bench: the core benchmark (docs/performance.md, "Core benchmark"). Worlds are built in
// code, no YAML.
//
// Scene: the bed of the LIGGGHTS reference run (docs/liggghts.md), glass-like spheres of diameter
// uniform in 5.25-6.6 mm, density 2500 kg/m^3, k_n 1e5 N/m, k_t = k_n/4, e 0.9, mu_s 0.3,
// mu_r 0.03, dt 2.5e-6 s, an open-top box (floor and four side walls) under gravity.
//
// Beds:
//  rest   : a settled bed. One tile of 2500 particles (60 x 60 mm footprint) is settled once
//           by the falling method (cached on disk) and copied side by side, so a 1e6 bed
//           costs only memory. Copies meet where the tile's side walls were; the seams
//           overlap by at most twice the tiny wall overlap, so the bed stays at rest.
//  settle : the same particles on a loose jittered lattice (spacing 1.1 d_max, phi ~ 0.35)
//           with random velocities up to 1 m/s, under gravity: collisions and frequent
//           neighbour rebuilds, the regime of bed preparation.
// Variants (the optional effects, each removed in turn):
//  full = gravity + walls + friction + rolling + rotation, norolling, norotation (friction
//  only, no spin), nofriction (normal contact only); full_single and full_double: the full
//  model with the pair results in that precision (full: the build's default).
//
// Modes (each prints CSV rows to --csv, appending, header when the file is new):
//  speed   : particle-steps/s for the variants x thread counts, interleaved repeats, medians
//            and per-repeat ratios measured in the same run.
//  memory  : bytes per particle from vector capacities, and the process peak RSS (VmHWM).
//  phases  : time per phase of the step (neighbour build, pair compute, gather, walls,
//            integration), each run on its own.
//  run     : just steps (for perf record).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <limits>
#include <memory>
#include <numbers>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli_help.hpp"
#include "cli_number.hpp"
#include "contact/pair_forces.hpp"
#include "contact/wall_forces.hpp"
#include "dem/world.hpp"
#include "integrate/verlet.hpp"
#include "neighbor/spatial_sort.hpp"
#include "scenes/materials.hpp"
#include "world/world_core.hpp"

using namespace dem;

namespace {

// ---------------------------------------------------------------- scene constants

constexpr double kDMin = 5.25e-3, kDMax = 6.6e-3;  // m, diameters uniform in this range
constexpr double kDensity = 2500.0;                 // kg/m^3
constexpr double kKn = 1e5, kKt = 0.25e5;           // N/m
constexpr double kE = 0.9, kMuS = 0.3, kMuR = 0.03;
constexpr double kDt = 2.5e-6;                      // s
constexpr double kTile = 0.06;                      // m, tile footprint edge
constexpr int kTileCount = 2500;                    // particles per tile
constexpr uint64_t kSeed = 20240611;

struct Variant {
  std::string name;
  bool friction, rolling, rotation;
  std::optional<PairResultPrecision> results = {};  // unset: the build's default
};

const std::vector<Variant> kVariants = {
    {"full", true, true, true},
    {"norolling", true, false, true},
    {"norotation", true, false, false},
    {"nofriction", false, false, false},
    // the full model with the pair results in each precision (bench/pair_precision.sh)
    {"full_single", true, true, true, PairResultPrecision::Single},
    {"full_double", true, true, true, PairResultPrecision::Double},
};

const Variant& variantByName(const std::string& n) {
  for (const Variant& v : kVariants)
    if (v.name == n) return v;
  std::fprintf(stderr, "dem_bench: unknown variant '%s' (full, norolling, norotation, "
                       "nofriction, full_single, full_double)\n", n.c_str());
  std::exit(2);
}

// ---------------------------------------------------------------- model in code

std::shared_ptr<Model> makeModel(const Variant& v, const Aabb& box, double e, double dt) {
  auto m = scenes::beadsAndWallModel({"glass", kDensity}, "wall",
                                     scenes::pairParams(kKn, kKt, e, kMuS, kMuR));
  const int wall = scenes::kWallMaterial;
  m->name = "bench";
  m->sourceFile = "<dem_bench>";
  m->effects.gravity = true;
  m->effects.walls = true;
  m->effects.friction = v.friction;
  m->effects.rolling = v.rolling;
  m->effects.rotation = v.rotation;
  m->precision.pairResults = v.results;
  m->container = box;
  // open-top box: floor and four sides, normals into the domain
  m->walls = {{"floor", box.lo, Vec3::UnitZ(), wall},
              {"x-", box.lo, Vec3::UnitX(), wall},
              {"x+", box.hi, -Vec3::UnitX(), wall},
              {"y-", box.lo, Vec3::UnitY(), wall},
              {"y+", box.hi, -Vec3::UnitY(), wall}};
  m->timeStep.dt = dt;
  const Status s = m->validate();
  if (!s) {
    std::fprintf(stderr, "dem_bench: %s\n", s.error().message.c_str());
    std::exit(1);
  }
  return m;
}

// ---------------------------------------------------------------- bed geometry

struct Sphere {
  double x, y, z, r, vx, vy, vz;
};

// Adds drag -gamma m v (and -gamma I w) to speed up the relaxation of the prepared tile only.
class ViscousDrag : public Effect {
 public:
  explicit ViscousDrag(double gamma) : gamma_(gamma) {}
  std::string name() const override { return "drag"; }
  uint32_t phases() const override { return kPhaseForces; }
  void addForces(StepContext& ctx) override {
    WorldCore& w = coreOf(ctx);
    ParticleState& p = w.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double m = gamma_ / p.invMass[i], I = gamma_ / p.invInertia(i);
      p.fx[i] -= m * p.vx[i];
      p.fy[i] -= m * p.vy[i];
      p.fz[i] -= m * p.vz[i];
      p.tx[i] -= I * p.wx[i];
      p.ty[i] -= I * p.wy[i];
      p.tz[i] -= I * p.wz[i];
    }
  }

 private:
  double gamma_;
};

// A jittered lattice of n spheres filling the footprint [0, lx] x [0, ly] from z = 0 up,
// with random velocities of magnitude uniform in [0, speed].
std::vector<Sphere> looseLattice(int64_t n, double lx, double ly, double spacing, double speed,
                                 uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> g01(0.0, 1.0);
  const int nx = std::max(1, int((lx - kDMax) / spacing) + 1);
  const int ny = std::max(1, int((ly - kDMax) / spacing) + 1);
  const double jitter = 0.5 * (spacing - kDMax);
  std::vector<Sphere> out;
  out.reserve(n);
  for (int64_t k = 0; k < n; ++k) {
    const int64_t layer = k / (int64_t(nx) * ny), in = k % (int64_t(nx) * ny);
    const int ix = int(in % nx), iy = int(in / nx);
    Sphere s;
    s.r = 0.5 * (kDMin + (kDMax - kDMin) * u01(rng));
    s.x = 0.5 * kDMax + ix * spacing + jitter * (2 * u01(rng) - 1) + 0.5 * (spacing - kDMax);
    s.y = 0.5 * kDMax + iy * spacing + jitter * (2 * u01(rng) - 1) + 0.5 * (spacing - kDMax);
    s.z = 0.5 * kDMax + layer * spacing + jitter * (2 * u01(rng) - 1) + 0.5 * (spacing - kDMax);
    double dx = g01(rng), dy = g01(rng), dz = g01(rng);
    const double l = std::sqrt(dx * dx + dy * dy + dz * dz), v = speed * u01(rng) / l;
    s.vx = dx * v;
    s.vy = dy * v;
    s.vz = dz * v;
    out.push_back(s);
  }
  return out;
}

double kineticPerParticle(const World& w) {
  const WorldStats s = w.stats();
  return (s.kineticTranslational + s.kineticRotational) / double(std::max<std::size_t>(1, s.particles));
}

// A settled tile: spheres in id order and the contact history that holds them at rest.
// Static friction is part of the equilibrium: a copy of the positions with zero history would
// slide by about mu F_n / k_t ~ 2e-7 m, as much as the overlaps, and ring for thousands of
// steps with e = 0.9. So the tangential and rolling springs are copied with the positions.
struct TileHistory {
  int64_t a, b;   // particle ids (a < b), or particle id and wall index (b) for walls
  double h[6];    // tangential (0-2) and rolling (3-5) springs of the full model
};
struct Tile {
  std::vector<Sphere> spheres;
  std::vector<TileHistory> pairs, walls;
};

// The falling method with strong damping (e 0.3 plus drag) and a large step, run once and
// cached; later runs read it back.
Tile settledTile(const std::string& cacheDir) {
  const std::string path = cacheDir + "/tile_v2_" + std::to_string(kTileCount) + "_" +
                           std::to_string(kSeed) + ".txt";
  Tile t;
  if (std::ifstream in(path); in) {
    std::string tag;
    while (in >> tag) {
      if (tag == "p") {
        Sphere s{};
        in >> s.x >> s.y >> s.z >> s.r;
        t.spheres.push_back(s);
      } else {
        TileHistory h;
        in >> h.a >> h.b;
        for (double& v : h.h) in >> v;
        (tag == "h" ? t.pairs : t.walls).push_back(h);
      }
    }
    if (t.spheres.size() == std::size_t(kTileCount)) return t;
    t = Tile{};
  }
  std::fprintf(stderr, "dem_bench: settling the %d-particle tile once (cached in %s)\n",
               kTileCount, path.c_str());
  const auto t0 = std::chrono::steady_clock::now();
  const Aabb box{Vec3(0, 0, 0), Vec3(kTile, kTile, 1.0)};
  auto model = makeModel(kVariants[0], box, 0.3, kDt);
  World w(model);
  for (const Sphere& s : looseLattice(kTileCount, kTile, kTile, 1.05 * kDMax, 0.2, kSeed))
    w.addParticle(Vec3(s.x, s.y, s.z), s.r, 0, Vec3(s.vx, s.vy, s.vz));
  w.addEffect(std::make_unique<ViscousDrag>(6.0));
  // half of 1/omega_n of the lightest pair: the prepared state is what matters, not its
  // trajectory. Pinned to this value (the engine's limit before it counted the dashpot; at
  // e 0.3 the limit is now 0.57/omega_n, so it is accepted) so that every machine prepares
  // the same tile as the cache's and the documented hashes.
  double mMin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < w.particles().size(); ++i)
    mMin = std::min(mMin, 1.0 / w.particles().invMass[i]);
  const double undampedLimit = 1.0 / std::sqrt(kKn * (1.0 / mMin + 1.0 / mMin));
  if (!w.resolveTimeStep() || !w.setTimeStep(0.5 * undampedLimit)) {
    std::fprintf(stderr, "dem_bench: tile time step refused\n");
    std::exit(1);
  }
  // rest: weight times diameter is ~1e-5 J per particle; at rest is 1e5 times below that
  const double threshold = 1e-10;
  double ke = 0.0;
  while (w.time() < 3.0) {
    if (!w.step(1000)) {
      std::fprintf(stderr, "dem_bench: tile preparation diverged\n");
      std::exit(1);
    }
    ke = kineticPerParticle(w);
    if (w.time() > 0.3 && ke < threshold) break;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "dem_bench: tile settled in %.3f s simulated, %.1f s wall, KE/particle %.2e J\n",
               w.time(), secs, ke);
  // positions in id order, histories keyed by ids
  const WorldCore& c = coreOf(w);
  const ParticleState& p = c.particles;
  t.spheres.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    t.spheres[p.id[i]] = {p.x[i], p.y[i], p.z[i], p.radius[i], 0, 0, 0};
  const int hw = c.history.width;  // 6 for the full model
  const CarriedHistory springs = c.historyByIds();  // the pairs with any
  for (std::size_t k = 0; k < springs.ownerId.size(); ++k) {
    TileHistory h{springs.ownerId[k], springs.partnerId[k], {}};
    for (int q = 0; q < hw; ++q) h.h[q] = springs.data[k * hw + q];
    t.pairs.push_back(h);
  }
  if (const WallContacts* wc = c.findEffect<WallContacts>())
    for (std::size_t k = 0; k < wc->slot.size(); ++k) {
      TileHistory h{wc->pid[k], wc->wall[k], {}};
      bool any = false;
      for (int q = 0; q < hw; ++q) any |= (h.h[q] = wc->hist[k * hw + q]) != 0.0;
      if (any) t.walls.push_back(h);
    }
  std::ofstream o(path + ".tmp");
  o.precision(17);
  for (const Sphere& s : t.spheres) o << "p " << s.x << ' ' << s.y << ' ' << s.z << ' ' << s.r << '\n';
  for (auto* list : {&t.pairs, &t.walls})
    for (const TileHistory& h : *list) {
      o << (list == &t.pairs ? "h " : "w ") << h.a << ' ' << h.b;
      for (double v : h.h) o << ' ' << v;
      o << '\n';
    }
  o.close();
  std::rename((path + ".tmp").c_str(), path.c_str());
  return t;
}

// Tiles per side for n particles (n a multiple of the tile), as square as possible.
void tileLayout(int64_t n, int& nx, int& ny) {
  if (n % kTileCount != 0) {
    std::fprintf(stderr, "dem_bench: a rest bed needs a multiple of %d particles\n", kTileCount);
    std::exit(2);
  }
  const int64_t t = n / kTileCount;
  nx = int(std::sqrt(double(t)));
  while (t % nx != 0) --nx;
  ny = int(t / nx);
  std::swap(nx, ny);  // nx >= ny
}

// Copies are mirrored across every seam, so that each particle that leant on a side wall
// of the tile meets its own image there: the seam carries the lateral pressure the wall
// carried (plain translated copies lose it, and the bed collapses into the seams).
bool mirrorX(int tx) { return tx % 2 == 1; }
bool mirrorY(int ty) { return ty % 2 == 1; }

struct Bed {
  Aabb box;
  std::vector<Sphere> spheres;  // in the order of their ids in the World
  int nx = 1, ny = 1;           // tiles (rest beds)
  std::shared_ptr<Tile> tile;   // rest beds: the history to copy into every tile
  // --order unsorted: the particles in a random order of slots, never re-sorted (what the
  // cost is without the spatial sort); sorted: the engine's own re-sorting (the default)
  bool unsorted = false;
};

Bed makeBed(const std::string& kind, int64_t n, const std::string& cacheDir,
            const std::string& order) {
  Bed b;
  b.unsorted = order == "unsorted";
  if (kind == "rest") {
    tileLayout(n, b.nx, b.ny);
    b.tile = std::make_shared<Tile>(settledTile(cacheDir));
    b.spheres.reserve(n);
    for (int ty = 0; ty < b.ny; ++ty)
      for (int tx = 0; tx < b.nx; ++tx)
        for (const Sphere& s : b.tile->spheres)  // odd copies mirrored (see mirrorX/Y)
          b.spheres.push_back({tx * kTile + (mirrorX(tx) ? kTile - s.x : s.x),
                               ty * kTile + (mirrorY(ty) ? kTile - s.y : s.y), s.z, s.r, 0, 0, 0});
  } else if (kind == "settle") {
    // the same footprint as the rest bed of this size (or the nearest square one)
    if (n % kTileCount == 0) {
      tileLayout(n, b.nx, b.ny);
    } else {
      b.nx = b.ny = std::max(1, int(std::lround(std::sqrt(double(n) / kTileCount))));
    }
    b.spheres = looseLattice(n, b.nx * kTile, b.ny * kTile, 1.1 * kDMax, 1.0, kSeed + 1);
  } else {
    std::fprintf(stderr, "dem_bench: unknown bed '%s' (rest, settle)\n", kind.c_str());
    std::exit(2);
  }
  double zTop = 0.0;
  for (const Sphere& s : b.spheres) zTop = std::max(zTop, s.z + s.r);
  b.box = {Vec3(0, 0, 0), Vec3(b.nx * kTile, b.ny * kTile, zTop + 0.05)};
  return b;
}

// The springs are displacements in the tangent plane (polar vectors, the rolling one too:
// v_r = a n x dw), so a mirror image flips their mirrored component.
void copySprings(const double* from, bool mx, bool my, double* to, int width) {
  for (int q = 0; q < width; ++q) {
    const int axis = q % 3;
    to[q] = ((axis == 0 && mx) || (axis == 1 && my)) ? -from[q] : from[q];
  }
}

// Copies the tile's springs into every copy of it: pairs inside one copy, and wall contacts
// with the floor, and with a side wall where the copy sits at that side of the box.
void copyTileHistory(World& world, const Bed& bed) {
  WorldCore& c = coreOf(world);
  const int hw = c.history.width;
  if (hw == 0 || !bed.tile) return;
  c.rebuild();  // the list the history belongs to; the first step keeps it
  // the tile's springs are the full model's, tangential 0-2 and rolling 3-5; a model with
  // friction but no rolling (width 3) takes the tangential ones
  std::map<std::pair<int64_t, int64_t>, const double*> pairs, walls;
  for (const TileHistory& h : bed.tile->pairs) pairs[{h.a, h.b}] = h.h;
  for (const TileHistory& h : bed.tile->walls) walls[{h.a, h.b}] = h.h;
  const int64_t T = kTileCount;
  // each pair's owner id (the list keeps owners implied by rows)
  std::vector<int64_t> ownerId(c.list.pairs());
  c.list.forEachPair([&](std::size_t k, int32_t i, int32_t) { ownerId[k] = c.particles.id[i]; });
  c.history.assign(c.pairBuffer.posOf, c.list.pairs(), [&](std::size_t k, double* h) {
    const int64_t a = ownerId[k], b = c.particles.id[std::size_t(c.list.partner[k])];
    if (a / T != b / T) return false;  // across a seam: no history
    auto it = pairs.find({a % T, b % T});
    if (it == pairs.end()) return false;
    const int64_t tile = a / T;
    copySprings(it->second, mirrorX(int(tile % bed.nx)), mirrorY(int(tile / bed.nx)), h, hw);
    return true;
  });
  WallContacts* wc = c.findEffect<WallContacts>();
  if (!wc) return;
  for (std::size_t k = 0; k < wc->slot.size(); ++k) {
    const int64_t id = wc->pid[k], tile = id / T;
    const int tx = int(tile % bed.nx), ty = int(tile / bed.nx), wall = wc->wall[k];
    // walls: 0 floor, 1 x-, 2 x+, 3 y-, 4 y+ (makeModel)
    const bool outer = wall == 0 || (wall == 1 && tx == 0) || (wall == 2 && tx == bed.nx - 1) ||
                       (wall == 3 && ty == 0) || (wall == 4 && ty == bed.ny - 1);
    if (!outer) continue;
    // a mirrored copy's x- side was the tile's x+ wall
    int tileWall = wall;
    if (mirrorX(tx) && (wall == 1 || wall == 2)) tileWall = 3 - wall;
    if (mirrorY(ty) && (wall == 3 || wall == 4)) tileWall = 7 - wall;
    auto it = walls.find({id % T, tileWall});
    if (it == walls.end()) continue;
    copySprings(it->second, mirrorX(tx), mirrorY(ty), &wc->hist[k * hw], hw);
  }
}

std::unique_ptr<World> makeWorld(const Bed& bed, const Variant& v) {
  std::shared_ptr<Model> model = makeModel(v, bed.box, kE, kDt);
  if (bed.unsorted) model->neighbor.sortEvery = 0;
  auto w = std::make_unique<World>(model);
  for (const Sphere& s : bed.spheres)
    w->addParticle(Vec3(s.x, s.y, s.z), s.r, 0, Vec3(s.vx, s.vy, s.vz));
  if (bed.unsorted) {
    // slots in a fixed random order, before the first list is built (ids stay as added, so
    // the tile's springs still find their pairs)
    std::vector<int32_t> order(bed.spheres.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), std::mt19937_64(kSeed + 7));
    coreOf(*w).particles.permute(order);
  }
  const Status st = w->resolveTimeStep();
  if (!st) {
    std::fprintf(stderr, "dem_bench: %s\n", st.error().message.c_str());
    std::exit(1);
  }
  copyTileHistory(*w, bed);
  return w;
}

// ---------------------------------------------------------------- measuring

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// kB from /proc/self/status
long procStatusKb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(in, line))
    if (line.rfind(k, 0) == 0) return std::atol(line.c_str() + k.size());
  return -1;
}

// 1-minute load average: other work on a shared machine shows up here
double loadAverage() {
  std::ifstream in("/proc/loadavg");
  double l = NAN;
  in >> l;
  return l;
}

template <class V>
std::size_t bytesOf(const V& v) {
  return v.capacity() * sizeof(typename V::value_type);
}

struct Memory {
  std::size_t particles = 0, list = 0, history = 0, buffer = 0, walls = 0, other = 0;
  std::size_t rebuildGrid = 0;  // held only during a rebuild, not in total()
  std::size_t total() const { return particles + list + history + buffer + walls + other; }
};

Memory measureMemory(const World& w) {
  const WorldCore& c = coreOf(w);
  Memory m;
  const ParticleState& p = c.particles;
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy,
                  &p.fz, &p.tx, &p.ty, &p.tz, &p.radius, &p.invMass})
    m.particles += bytesOf(*v);
  m.particles += bytesOf(p.material) + bytesOf(p.id);
  m.list = c.list.bytes();
  m.history = c.history.bytes();
  const PairForceBuffer& b = c.pairBuffer;
  m.buffer = b.bytes();
  {  // the cell grid is the rebuild's scratch (WorldCore::rebuild), freed after it: built
     // here the same way, for its size
    double rmax = 0.0;
    for (double r : p.radius) rmax = std::max(rmax, r);
    CellGrid grid;
    grid.build(p, 2.0 * rmax + c.skin);
    m.rebuildGrid = bytesOf(grid.cellStart) + bytesOf(grid.cellItems) + bytesOf(grid.cellOf);
  }
  if (const WallContacts* wc = c.findEffect<WallContacts>()) {
    // the wall contacts' springs are contact history too (the memory target is at most 300 B
    // per particle plus the contact history: docs/performance.md, Memory), the candidates
    // are not
    m.walls = bytesOf(wc->slot) + bytesOf(wc->pid) + bytesOf(wc->wall) + bytesOf(wc->force);
    m.history += bytesOf(wc->hist);
  }
  m.other = bytesOf(c.slotOfId);
  return m;
}

struct Args {
  std::map<std::string, std::string> kv;
  std::string get(const std::string& k, const std::string& def) const {
    auto it = kv.find(k);
    return it == kv.end() ? def : it->second;
  }
  // a whole number >= 0; anything else stops the program with a message naming --k (main
  // checks every numeric option this way before a mode runs)
  int64_t num(const std::string& k, int64_t def) const {
    auto it = kv.find(k);
    if (it == kv.end()) return def;
    const auto v = dem::cli::wholeNumberOption("dem_bench", ("--" + k).c_str(),
                                               it->second.c_str(), 0, INT64_MAX);
    if (!v) std::exit(2);
    return *v;
  }
  // --threads: a list of thread counts, each from 1 to kMaxThreads; or one count
  std::vector<int> threadList(const std::string& def) const;
  int threadCount(int def) const {
    auto it = kv.find("threads");
    if (it == kv.end()) return def;
    const auto v = dem::cli::wholeNumberOption("dem_bench", "--threads", it->second.c_str(), 1,
                                               dem::cli::kMaxThreads);
    if (!v) std::exit(2);
    return int(*v);
  }
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string t; std::getline(ss, t, ',');)
    if (!t.empty()) out.push_back(t);
  return out;
}

std::vector<int> Args::threadList(const std::string& def) const {
  std::vector<int> out;
  for (const std::string& t : split(get("threads", def))) {
    const auto v = dem::cli::wholeNumberOption("dem_bench", "--threads", t.c_str(), 1,
                                               dem::cli::kMaxThreads);
    if (!v) std::exit(2);
    out.push_back(int(*v));
  }
  if (out.empty()) {
    std::fprintf(stderr, "dem_bench: --threads '%s': expected thread counts separated by "
                 "commas, e.g. 1,2\n", get("threads", def).c_str());
    std::exit(2);
  }
  return out;
}

// Appends rows to a CSV file, writing the header when the file is new or empty.
void appendCsv(const std::string& path, const std::string& header,
               const std::vector<std::string>& rows) {
  bool fresh = true;
  if (std::ifstream in(path); in) fresh = in.peek() == std::ifstream::traits_type::eof();
  std::ofstream o(path, std::ios::app);
  if (fresh) o << header << '\n';
  for (const std::string& r : rows) o << r << '\n';
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

void stepOrDie(World& w, int64_t n) {
  const Status s = w.step(n);
  if (!s) {
    std::fprintf(stderr, "dem_bench: %s\n", s.error().message.c_str());
    std::exit(1);
  }
}

double pairsPerParticle(const World& w) {
  return double(coreOf(w).list.pairs()) / double(w.particleCount());
}

// ---------------------------------------------------------------- mode: speed

int runSpeed(const Args& a) {
  const std::string bedKind = a.get("bed", "rest");
  const int64_t n = a.num("n", 10000);
  const int reps = int(a.num("reps", 5));
  const int64_t steps = a.num("steps", 100);
  const int64_t warmup = a.num("warmup", 20);
  std::vector<std::string> vnames = split(a.get("variants", "full,norolling,norotation,nofriction"));
  std::vector<int> threads = a.threadList("1,2");
  const Bed bed = makeBed(bedKind, n, a.get("cache", "."), a.get("order", "sorted"));
  // each thread count gets its own World, warmed up (list built, arenas grown) by its own
  // team as in a real run: a World shared between team sizes keeps the caches of the team
  // that built it (the two vCPUs here need not share a cache), and while settling the own
  // World makes every timed block cover the same trajectory (runs are bit-identical across
  // thread counts)
  struct Cell {
    const Variant* v;
    int threads;
    World* w;
    std::vector<double> secs;  // per repeat, s per step
    int64_t builds0 = 0, builds = 0;
  };
  std::vector<std::unique_ptr<World>> worlds;
  std::vector<Cell> cells;
  for (const std::string& vn : vnames) {
    const Variant& v = variantByName(vn);
    for (int t : threads) {
      worlds.push_back(makeWorld(bed, v));
      World* w = worlds.back().get();
      omp_set_num_threads(t);
      stepOrDie(*w, warmup);
      cells.push_back({&v, t, w, {}, coreOf(*w).list.builds, 0});
    }
  }
  // interleaved: every repeat times every (variant, threads) once
  for (int r = 0; r < reps; ++r)
    for (Cell& c : cells) {
      omp_set_num_threads(c.threads);
      const int64_t b0 = coreOf(*c.w).list.builds;
      const double t0 = now();
      stepOrDie(*c.w, steps);
      c.secs.push_back((now() - t0) / double(steps));
      c.builds += coreOf(*c.w).list.builds - b0;
    }
  const double load = loadAverage();
  const std::string bedLabel = bedKind + (bed.unsorted ? "-unsorted" : "");
  // per-repeat ratios, medians: against the full model at the same thread count, and 1 vs 2
  auto find = [&](const std::string& vn, int t) -> const Cell* {
    for (const Cell& c : cells)
      if (c.v->name == vn && c.threads == t) return &c;
    return nullptr;
  };
  std::vector<std::string> rows;
  for (const Cell& c : cells) {
    const Cell* full = find("full", c.threads);
    const Cell* one = find(c.v->name, 1);
    std::vector<double> rf, r1;
    for (int r = 0; r < reps; ++r) {
      if (full) rf.push_back(full->secs[r] / c.secs[r]);
      if (one) r1.push_back(one->secs[r] / c.secs[r]);
    }
    // on a shared machine noise only adds time: the best repeat is the uncontended speed
    auto best = [](const Cell* x) { return *std::min_element(x->secs.begin(), x->secs.end()); };
    const double med = median(c.secs);
    const WorldStats s = c.w->stats();
    std::ostringstream row;
    row << bedLabel << ',' << n << ',' << c.v->name << ',' << c.threads << ',' << reps << ','
        << steps << ',' << fmt("%.6e", med) << ','
        << fmt("%.6e", *std::min_element(c.secs.begin(), c.secs.end())) << ','
        << fmt("%.4e", double(n) / med) << ',' << fmt("%.2f", med / double(n) * 1e9) << ','
        << fmt("%.3f", pairsPerParticle(*c.w)) << ','
        << fmt("%.3f", 2.0 * double(s.contacts) / double(n)) << ','
        << fmt("%.2f", 1000.0 * double(c.builds) / double(steps * reps)) << ','
        << fmt("%.3f", full ? median(rf) : NAN) << ',' << fmt("%.3f", one ? median(r1) : NAN)
        << ',' << fmt("%.2f", load) << ',' << fmt("%.4e", double(n) / best(&c)) << ','
        << fmt("%.3f", full ? best(full) / best(&c) : NAN) << ','
        << fmt("%.3f", one ? best(one) / best(&c) : NAN);
    rows.push_back(row.str());
    std::fprintf(stderr, "%-6s n=%-8lld %-10s threads=%d  median %.3e best %.3e particle-steps/s"
                         "  pairs/p %.2f  vs full %.3f (best %.3f)  vs 1 thread %.3f (best %.3f)\n",
                 bedLabel.c_str(), (long long)n, c.v->name.c_str(), c.threads, double(n) / med,
                 double(n) / best(&c), pairsPerParticle(*c.w), full ? median(rf) : NAN,
                 full ? best(full) / best(&c) : NAN, one ? median(r1) : NAN,
                 one ? best(one) / best(&c) : NAN);
  }
  appendCsv(a.get("csv", "speed.csv"),
            "bed,n,variant,threads,reps,steps_per_rep,median_s_per_step,min_s_per_step,"
            "particle_steps_per_s,ns_per_particle_step,pairs_per_particle,"
            "contacts_per_particle,rebuilds_per_1000_steps,speed_vs_full,speedup_vs_1_thread,"
            "load_average,best_particle_steps_per_s,best_speed_vs_full,best_speedup_vs_1_thread",
            rows);
  return 0;
}

// ---------------------------------------------------------------- mode: memory

int runMemory(const Args& a) {
  const std::string bedKind = a.get("bed", "rest");
  const int64_t n = a.num("n", 10000);
  const long rss0 = procStatusKb("VmRSS");
  std::unique_ptr<World> w;
  {
    const Bed bed = makeBed(bedKind, n, a.get("cache", "."), a.get("order", "sorted"));
    w = makeWorld(bed, variantByName(a.get("variant", "full")));
  }
  omp_set_num_threads(a.threadCount(2));
  stepOrDie(*w, a.num("steps", 50));
  const Memory m = measureMemory(*w);
  const long hwm = procStatusKb("VmHWM");
  const double dn = double(n);
  std::ostringstream row;
  row << bedKind << ',' << n << ',' << a.get("variant", "full") << ','
      << fmt("%.3f", pairsPerParticle(*w)) << ',' << fmt("%.1f", m.particles / dn) << ','
      << fmt("%.1f", m.list / dn) << ',' << fmt("%.1f", m.history / dn) << ','
      << fmt("%.1f", m.buffer / dn) << ',' << fmt("%.1f", m.rebuildGrid / dn) << ','
      << fmt("%.1f", m.walls / dn) << ',' << fmt("%.1f", m.other / dn) << ','
      << fmt("%.1f", m.total() / dn) << ',' << fmt("%.1f", (m.total() - m.history) / dn) << ','
      << hwm << ',' << fmt("%.1f", (hwm - rss0) * 1024.0 / dn);
  std::fprintf(stderr, "memory n=%lld: %s\n", (long long)n, row.str().c_str());
  if (const std::string ck = a.get("checkpoint", ""); !ck.empty()) {
    // what writing and reading a checkpoint adds to the resident memory at its peak (the
    // high-water mark reset first: /proc/self/clear_refs, 5)
    auto resetPeak = [] { std::ofstream("/proc/self/clear_refs") << "5"; };
    resetPeak();
    const long before = procStatusKb("VmRSS");
    if (Status st = w->saveCheckpoint(ck); !st) {
      std::fprintf(stderr, "dem_bench: %s\n", st.error().message.c_str());
      return 1;
    }
    const long writePeak = procStatusKb("VmHWM") - before;
    resetPeak();
    const long before2 = procStatusKb("VmRSS");
    {
      auto r = World::loadCheckpoint(coreOf(*w).modelPtr(), ck);
      if (!r) {
        std::fprintf(stderr, "dem_bench: %s\n", r.error().message.c_str());
        return 1;
      }
    }
    const long readPeak = procStatusKb("VmHWM") - before;
    (void)before2;
    std::fprintf(stderr, "checkpoint n=%lld: file %.1f B/particle; peak resident memory added by "
                 "writing it %.1f B/particle, by reading it into a second World %.1f B/particle (both "
                 "above the resident memory before the write)\n",
                 (long long)n, double(std::filesystem::file_size(ck)) / dn, writePeak * 1024.0 / dn,
                 readPeak * 1024.0 / dn);
    std::filesystem::remove(ck);
  }
  appendCsv(a.get("csv", "memory.csv"),
            "bed,n,variant,pairs_per_particle,state_B,neighbor_list_B,history_B,pair_buffer_B,"
            "rebuild_grid_B,walls_B,other_B,total_B,total_without_history_B,vmhwm_kB,"
            "peak_rss_B_per_particle",
            {row.str()});
  return 0;
}

// ---------------------------------------------------------------- mode: phases

// Times each part of the step on its own, on a copy of the bed that never steps after its
// warm-up (repeated pair passes add u dt to the history; at rest u ~ 0, so the state barely
// moves, and the run checks that its contacts stayed put). The whole step is timed on a
// second copy: a bed at rest still breathes (its contacts per particle went 4.07, 3.58,
// 3.81 after 100, 1000 and 4000 steps at 15,000), and stepping the phases' copy had them
// time a bed that changed under them.
int runPhases(const Args& a) {
  const std::string bedKind = a.get("bed", "rest");
  const int64_t n = a.num("n", 15000);
  const int reps = int(a.num("reps", 5));
  const int64_t steps = a.num("steps", 100);
  const Variant& v = variantByName(a.get("variant", "full"));
  std::vector<int> threads = a.threadList("1,2");
  const Bed bed = makeBed(bedKind, n, a.get("cache", "."), a.get("order", "sorted"));
  std::unique_ptr<World> world = makeWorld(bed, v), stepped = makeWorld(bed, v);
  World& w = *world;
  WorldCore& c = coreOf(w);
  omp_set_num_threads(threads.front());
  stepOrDie(w, 20);
  stepOrDie(*stepped, 20);
  const KickKernel kick = selectKick(c.model().effects.gravity, c.model().effects.rotation);
  WallContacts* walls = c.findEffect<WallContacts>();
  double rmax = 0.0;
  for (double r : c.particles.radius) rmax = std::max(rmax, r);
  const double cutoff = 2.0 * rmax + c.skin;
  const Vec3 g = c.model().gravity;
  CellGrid grid;  // the rebuild's scratch (WorldCore::rebuild frees its own): built here once
  grid.build(c.particles, cutoff);
  // evaluate and sum, chunk by chunk (pair_forces.hpp), on the bed that does not step
  auto pairForces = [&] { c.pipeline().pairForcesOnly(); };
  // what each phase does, per call
  std::vector<std::pair<std::string, std::function<void()>>> phases = {
      {"step_total", [&] { stepOrDie(*stepped, 1); }},
      {"pair_forces", pairForces},
      {"walls", [&] { walls->addForces(c); }},
      {"integrate", [&] {  // two half-kicks, the drift and the displacement check of one step
         kick(c.particles, 0.0, g, c.pairBuffer.plan.split);
         drift(c.particles, 0.0);
         kick(c.particles, 0.0, g, c.pairBuffer.plan.split);
         volatile double d = c.list.maxDisplacement2(c.particles);
         (void)d;
       }},
      {"rebuild_total", [&] { c.rebuild(); }},
      // what a run pays for a rebuild: the rebuild and the two evaluations after it, which
      // make the new list's gather plans (and may size the history blocks), less two
      // ordinary evaluations (subtracted below)
      {"rebuild_in_run", [&] {
         c.rebuild();
         pairForces();
         pairForces();
       }},
      {"rebuild_grid", [&] { grid.build(c.particles, cutoff); }},
      {"rebuild_list", [&] {
         NeighborList fresh;
         fresh.build(c.particles, grid, c.skin);
       }},
      {"rebuild_sort", [&] { volatile auto o = spatialOrder(c.particles, grid).size(); (void)o; }},
      {"rebuild_walls", [&] { walls->onRebuild(c); }},
  };
  // the integration runs with zero step so positions stay put; its cost does not depend on dt
  std::map<std::pair<std::string, int>, std::vector<double>> secs;
  const std::size_t contacts0 = c.pairBuffer.contacts;
  for (int r = 0; r < reps; ++r)
    for (int t : threads) {
      omp_set_num_threads(t);
      // untimed: the first evaluation after a rebuild (the last repeat's rebuild phases) or
      // for another team makes the plan by pairs, the second by contacts; a run does that
      // once per rebuild, not per call (on the stepped copy: once per change of team)
      for (int k = 0; k < 2; ++k) pairForces();
      stepOrDie(*stepped, 2);
      for (auto& [name, f] : phases) {
        const bool rebuild = name.rfind("rebuild", 0) == 0;
        const int64_t calls = rebuild ? std::max<int64_t>(1, steps / 20) : steps;
        const double t0 = now();
        for (int64_t k = 0; k < calls; ++k) f();
        secs[{name, t}].push_back((now() - t0) / double(calls));
      }
    }
  // every repeat must time the same bed: one whose contacts changed (a phase that disturbed
  // it) times a different problem, and the numbers would say nothing
  pairForces();  // this bed's contacts now
  const double drift = std::abs(double(c.pairBuffer.contacts) - double(contacts0)) /
                       std::max(1.0, double(contacts0));
  if (drift > 0.01) {
    std::fprintf(stderr, "dem_bench phases: the bed's contacts went from %zu to %zu during the "
                 "timing (more than 1%%); the phases are not measured on one bed\n",
                 contacts0, c.pairBuffer.contacts);
    return 1;
  }
  // rebuilds per step, from an ordinary run
  const int64_t b0 = coreOf(*stepped).list.builds, s0 = stepped->stepCount();
  omp_set_num_threads(threads.front());
  stepOrDie(*stepped, steps);
  const double buildsPerStep =
      double(coreOf(*stepped).list.builds - b0) / double(stepped->stepCount() - s0);
  std::vector<std::string> rows;
  for (int t : threads) {
    const double total = median(secs[{"step_total", t}]);
    for (auto& [name, f] : phases) {
      const double s = median(secs[{name, t}]) -
                       (name == "rebuild_in_run" ? 2.0 * median(secs[{"pair_forces", t}]) : 0.0);
      std::ostringstream row;
      row << bedKind << ',' << n << ',' << v.name << ',' << t << ',' << name << ','
          << fmt("%.4e", s) << ',' << fmt("%.3f", s / double(n) * 1e9) << ','
          << fmt("%.3f", s / total) << ','
          << fmt("%.3f", s / double(c.list.pairs()) * 1e9) << ','
          << fmt("%.5f", buildsPerStep);
      rows.push_back(row.str());
      std::fprintf(stderr, "phases n=%lld threads=%d %-15s %.3e s/call  %.2f ns/particle  "
                           "%.1f%% of a step\n",
                   (long long)n, t, name.c_str(), s, s / double(n) * 1e9, 100.0 * s / total);
    }
  }
  appendCsv(a.get("csv", "phases.csv"),
            "bed,n,variant,threads,phase,median_s_per_call,ns_per_particle,fraction_of_step,"
            "ns_per_pair,rebuilds_per_step",
            rows);
  return 0;
}

// ---------------------------------------------------------------- mode: run (for perf)

int runPlain(const Args& a) {
  const Bed bed = makeBed(a.get("bed", "rest"), a.num("n", 15000), a.get("cache", "."), a.get("order", "sorted"));
  std::unique_ptr<World> w = makeWorld(bed, variantByName(a.get("variant", "full")));
  omp_set_num_threads(a.threadCount(1));
  stepOrDie(*w, 20);
  const int64_t steps = a.num("steps", 1000);
  const double t0 = now(), c0 = cpuSeconds();
  stepOrDie(*w, steps);
  const double dt = now() - t0, dc = cpuSeconds() - c0;
  // CPU time of the process (all its threads): on a shared machine, time spent descheduled
  // is not counted, so one-thread numbers are steadier than by the clock on the wall
  // the share of the law's blocks of contacts that read their last history as a run of
  // slots (PairForceBuffer::historyRuns), warm-up included, and the steps whose pair forces
  // ran in the parallel region of the step before (StepPipeline::stepsChained)
  const PairForceBuffer& pb = coreOf(*w).pairBuffer;
  const int64_t blocks = pb.historyRunBlocks + pb.historyGatherBlocks;
  std::fprintf(stderr, "run: %lld steps, %.3e particle-steps/s, %.3e per CPU-second, "
                       "%lld rebuilds in all, %.1f%% of %lld history blocks read as runs, "
                       "%lld steps chained in all\n",
               (long long)steps, double(w->particleCount()) * steps / dt,
               double(w->particleCount()) * steps / dc, (long long)coreOf(*w).list.builds,
               blocks > 0 ? 100.0 * double(pb.historyRunBlocks) / double(blocks) : 0.0,
               (long long)blocks, (long long)coreOf(*w).pipeline().stepsChained);
  return 0;
}

// ---------------------------------------------------------------- mode: hash

// A checksum of the state in id order (positions, velocities, spins, forces, torques): two
// builds or kernels that claim identical results must print the same value.
int runHash(const Args& a) {
  const Bed bed = makeBed(a.get("bed", "rest"), a.num("n", 15000), a.get("cache", "."), a.get("order", "sorted"));
  std::unique_ptr<World> w = makeWorld(bed, variantByName(a.get("variant", "full")));
  omp_set_num_threads(a.threadCount(1));
  stepOrDie(*w, a.num("steps", 200));
  const ParticleState& p = w->particles();
  std::vector<int32_t> slot(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) slot[p.id[i]] = int32_t(i);
  uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](double v) {
    uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    for (int q = 0; q < 8; ++q) h = (h ^ ((b >> (8 * q)) & 0xff)) * 1099511628211ULL;
  };
  for (int32_t i : slot)
    for (const std::vector<double>* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy,
                                         &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz})
      mix((*v)[i]);
  std::printf("%016llx  (%zu particles, %lld steps, %lld rebuilds)\n", (unsigned long long)h,
              p.size(), (long long)w->stepCount(), (long long)coreOf(*w).list.builds);
  return 0;
}

const dem::cli::Program kProgram{
    "dem_bench",
    "usage: dem_bench MODE [--OPTION VALUE ...]\n"
    "The core benchmark: worlds built in code (glass-like spheres in an open-top box), no YAML.\n"
    "Modes (speed, memory and phases append CSV rows to --csv, a header when the file is new):\n"
    "  speed    particle-steps/s for the variants x thread counts, interleaved repeats, medians\n"
    "  memory   bytes per particle from vector capacities, and the process peak RSS (VmHWM)\n"
    "  phases   time per phase of the step, each run on its own\n"
    "  run      just steps (for perf record)\n"
    "  hash     a checksum of the state after the steps (identical results print the same)\n"
    "  watch    contacts and kinetic energy of a bed over time (diagnostics)\n"
    "  tile     settle the rest bed's tile once and cache it\n"
    "Options:\n"
    "  --bed rest|settle          a settled bed (copies of one cached tile) or a loose, moving\n"
    "                             one (default rest)\n"
    "  --n N                      particles (a rest bed: a multiple of " +
        std::to_string(kTileCount) + ")\n"
    "  --variants V,W,...         speed: the variants (full,norolling,norotation,nofriction)\n"
    "  --variant V                the other modes: the variant (default full)\n"
    "  --threads N or N,M,...     thread counts (a list for speed and phases)\n"
    "  --reps R                   speed, phases: repeats\n"
    "  --steps S                  steps (per repeat)\n"
    "  --warmup W                 speed: steps before the timing\n"
    "  --csv FILE                 the CSV file (default <mode>.csv)\n"
    "  --cache DIR                where the rest bed's tile is cached (default .)\n"
    "  --order sorted|unsorted    unsorted: random slots, never re-sorted (default sorted)\n"
    "  --checkpoint FILE          memory: also the peak memory of writing and reading one\n"
    "  --every N                  watch: steps between rows (default 100)\n"
    "  -h, --help                 this text\n"
    "  --version                  the program, the engine's source commit and the build type\n"};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return dem::cli::badUsage(kProgram);
  const std::string mode = argv[1];
  if (const auto rc = dem::cli::standardOption(kProgram, mode)) return *rc;
  static const char* const kModes[] = {"speed", "memory", "phases", "run",
                                       "hash",  "watch",  "tile"};
  if (std::find(std::begin(kModes), std::end(kModes), mode) == std::end(kModes))
    return mode.rfind("-", 0) == 0 ? dem::cli::unknownOption(kProgram, mode)
                                   : dem::cli::usageError(kProgram, "unknown mode '%s'",
                                                          mode.c_str());
  // every option checked before any bed is made or any file written: a misspelt one is an
  // error, not ignored
  static const char* const kKnown[] = {"bed",   "n",     "variants", "variant", "threads",
                                       "reps",  "steps", "warmup",   "csv",     "cache",
                                       "checkpoint", "every", "order"};
  Args a;
  for (int i = 2; i < argc; i += 2) {
    const std::string k = argv[i];
    if (const auto rc = dem::cli::standardOption(kProgram, k)) return *rc;
    if (k.rfind("--", 0) != 0)
      return dem::cli::usageError(kProgram, "expected --OPTION VALUE after the mode, got '%s'",
                                  k.c_str());
    if (std::find(std::begin(kKnown), std::end(kKnown), k.substr(2)) == std::end(kKnown))
      return dem::cli::unknownOption(kProgram, k);
    if (i + 1 >= argc) return dem::cli::missingValue(kProgram, k);
    a.kv[k.substr(2)] = argv[i + 1];
  }
  if (const std::string o = a.get("order", "sorted"); o != "sorted" && o != "unsorted") {
    std::fprintf(stderr, "dem_bench: --order '%s': expected sorted or unsorted\n", o.c_str());
    return 2;
  }
  if (const std::string bed = a.get("bed", "rest"); bed != "rest" && bed != "settle") {
    std::fprintf(stderr, "dem_bench: unknown bed '%s' (rest, settle)\n", bed.c_str());
    return 2;
  }
  for (const std::string& v : split(a.get("variants", "full"))) variantByName(v);
  variantByName(a.get("variant", "full"));
  for (const char* k : {"n", "reps", "steps", "warmup", "every"}) a.num(k, 0);
  if (mode == "speed" || mode == "phases")
    a.threadList("1");  // a list of counts
  else
    a.threadCount(1);  // one count
  if (mode == "speed") return runSpeed(a);
  if (mode == "memory") return runMemory(a);
  if (mode == "phases") return runPhases(a);
  if (mode == "run") return runPlain(a);
  if (mode == "hash") return runHash(a);
  if (mode == "watch") {  // contacts and kinetic energy of a bed over time (diagnostics)
    const Bed bed = makeBed(a.get("bed", "rest"), a.num("n", 2500), a.get("cache", "."), a.get("order", "sorted"));
    std::unique_ptr<World> w = makeWorld(bed, variantByName(a.get("variant", "full")));
    for (int64_t k = 0, every = a.num("every", 100); k <= a.num("steps", 1000); k += every) {
      if (k > 0) stepOrDie(*w, every);
      const WorldStats s = w->stats();
      std::fprintf(stderr, "step %6lld  Z %.3f  wall contacts %zu  KE/particle %.3e J  "
                           "max overlap %.3e m  max speed %.3e m/s\n",
                   (long long)w->stepCount(), 2.0 * double(s.contacts) / double(s.particles),
                   s.wallContacts, (s.kineticTranslational + s.kineticRotational) / double(s.particles),
                   s.maxOverlap, s.maxSpeed);
    }
    return 0;
  }
  if (mode == "tile") {
    const Tile t = settledTile(a.get("cache", "."));
    std::fprintf(stderr, "tile: %zu particles, %zu pair and %zu wall springs\n",
                 t.spheres.size(), t.pairs.size(), t.walls.size());
    return 0;
  }
  return 2;  // (not reached: the mode was checked)
}
