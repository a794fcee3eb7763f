// Binary checkpoints: World::saveCheckpoint / World::loadCheckpoint.
//
// Layout (little-endian, native doubles): magic "DEMCKPT1", format version, a fingerprint of
// the model's effects and materials, step/time/dt/skin counters, every particle array, the
// active friction of each pair row, the particle-pair history of touching pairs keyed by
// (owner id, partner id), each effect's own state by name, and an FNV-1a checksum of all of it.
// A run continued from a checkpoint is bit-identical to one that never stopped: forces are
// stored, and history is keyed by ids, so the list rebuilt on load changes nothing.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/bytes.hpp"
#include "dem/world.hpp"
#include "io/binary_io.hpp"
#include "world/world_core.hpp"

namespace dem {

namespace {

constexpr char kMagic[8] = {'D', 'E', 'M', 'C', 'K', 'P', 'T', '1'};
// Version 2 dropped the inverse inertia (derived from mass and radius since); version 1 files
// still load, their inertia column read and checked, then dropped.
constexpr uint32_t kVersion = 2;

uint64_t modelFingerprint(const Model& m) {
  ByteWriter w;
  const EffectSet& e = m.effects;
  w.put<uint8_t>(e.gravity);
  w.put<uint8_t>(e.rotation);
  w.put<uint8_t>(e.friction);
  w.put<uint8_t>(e.rolling);
  w.put<uint8_t>(e.walls);
  w.put<uint8_t>(e.tools);
  w.put<uint64_t>(m.materials.size());
  for (std::size_t i = 0; i < m.materials.size(); ++i) w.putString(m.materials.material(int(i)).name);
  w.put<uint64_t>(m.walls.size());
  return io::fnv1a64(w.bytes.data(), w.bytes.size());
}

// The particle arrays in file order; version 1 had the inverse inertia after the inverse
// mass (legacyInertia receives it).
template <class F>
void forEachParticleArray(ParticleState& s, F&& f, std::vector<double>* legacyInertia = nullptr) {
  f(s.x); f(s.y); f(s.z);
  f(s.vx); f(s.vy); f(s.vz);
  f(s.wx); f(s.wy); f(s.wz);
  f(s.fx); f(s.fy); f(s.fz);
  f(s.tx); f(s.ty); f(s.tz);
  f(s.radius); f(s.invMass);
  if (legacyInertia) f(*legacyInertia);
  f(s.material); f(s.id);
}

}  // namespace

Status World::saveCheckpoint(const std::string& path) const {
  const WorldCore& c = *core_;
  // pair history of pairs that carry any (touching pairs), and the effects' own state
  const CarriedHistory carried = c.historyByIds();
  std::vector<std::pair<std::string, std::string>> states;
  for (const auto& e : c.effects()) states.emplace_back(e->name(), e->saveState());
  auto serialise = [&](ByteWriter& w) {
    w.append(kMagic, sizeof kMagic);
    w.put(kVersion);
    w.put(modelFingerprint(c.model()));
    w.put(c.step);
    w.put(c.time);
    w.put(c.dt);
    w.put(c.skin);
    w.put(c.nextId);
    w.put(c.list.builds);
    w.put<uint8_t>(c.forcesValid);
    forEachParticleArray(const_cast<ParticleState&>(c.particles), [&](auto& a) { w.putVector(a); });
    // the friction in force per pair row
    const std::size_t nm = c.model().materials.size();
    w.put<uint64_t>(nm);
    for (std::size_t k = 0; k < nm * nm; ++k) {
      w.put(c.muS[k]);
      w.put(c.muR[k]);
    }
    w.put<int32_t>(c.history.width);
    w.putVector(carried.ownerId);
    w.putVector(carried.partnerId);
    w.putVector(carried.data);
    w.put<uint64_t>(states.size());
    for (const auto& [name, state] : states) {
      w.putString(name);
      w.putString(state);
    }
  };
  // the file's size first, so that its buffer is allocated once (ByteWriter)
  ByteWriter count(true);
  serialise(count);
  ByteWriter w;
  w.reserve(count.size() + sizeof(uint64_t));
  serialise(w);
  const uint64_t sum = io::fnv1a64(w.bytes.data(), w.bytes.size());
  w.put(sum);
  return io::writeFileAtomic(path, w.bytes);
}

Result<World> World::loadCheckpoint(std::shared_ptr<const Model> model, const std::string& path) {
  return loadCheckpoint(std::move(model), path, {});
}

Result<World> World::loadCheckpoint(std::shared_ptr<const Model> model, const std::string& path,
                                    const std::function<void(World&)>& addEffects) {
  auto file = io::readFile(path);
  if (!file) return file.error();
  const std::string& b = *file;
  auto bad = [&](const std::string& why) { return Error{path + ": not a usable checkpoint: " + why}; };
  if (b.size() < sizeof kMagic + sizeof(uint64_t) || std::memcmp(b.data(), kMagic, 7) != 0)
    return bad("no checkpoint header (wrong file type)");
  if (b[7] != kMagic[7]) return bad("written by another checkpoint format");
  uint64_t sum;
  std::memcpy(&sum, b.data() + b.size() - sizeof sum, sizeof sum);
  if (io::fnv1a64(b.data(), b.size() - sizeof sum) != sum)
    return bad("checksum mismatch (truncated or corrupted)");
  ByteReader r(b.data() + sizeof kMagic, b.size() - sizeof kMagic - sizeof sum);
  uint32_t version = 0;
  uint64_t fp = 0;
  if (!r.get(version) || version < 1 || version > kVersion)
    return bad("format version " + std::to_string(version) + ", this engine reads 1 to " +
               std::to_string(kVersion));
  if (!r.get(fp) || fp != modelFingerprint(*model))
    return bad("written for a scene with other effects, materials or walls");
  World world(model);
  WorldCore& c = *world.core_;
  uint8_t forcesValid = 0;
  const uint64_t kMax = uint64_t(1) << 40;
  bool ok = r.get(c.step) && r.get(c.time) && r.get(c.dt) && r.get(c.skin) && r.get(c.nextId) &&
            r.get(c.list.builds) && r.get(forcesValid);
  std::vector<double> legacyInertia;
  forEachParticleArray(
      c.particles, [&](auto& a) { ok = ok && r.getVector(a, kMax); },
      version == 1 ? &legacyInertia : nullptr);
  if (!ok) return bad("truncated particle data");
  // counters a corrupted file could set to values that allocate gigabytes or poison the grid:
  // the engine keeps per-id arrays (slotOfId, the history carry) of nextId entries, so ids far
  // beyond the particles present are refused (more than 4 n and n + 1e7)
  const int64_t nLive = int64_t(c.particles.size());
  if (c.nextId < nLive || c.nextId > std::max<int64_t>(4 * nLive, nLive + 10000000))
    return bad("particle id counter " + std::to_string(c.nextId) + " out of range for " +
               std::to_string(nLive) + " particles");
  if (!(std::isfinite(c.time) && std::isfinite(c.dt) && c.dt >= 0.0 && c.skin >= 0.0 &&
        c.skin <= 1e3 && c.step >= 0 && c.list.builds >= 0))
    return bad("step, time, dt or skin out of range");
  const std::size_t n = c.particles.size();
  bool sizes = true;
  forEachParticleArray(c.particles, [&](auto& a) { sizes = sizes && a.size() == n; },
                       version == 1 ? &legacyInertia : nullptr);
  if (!sizes) return bad("particle arrays of different lengths");
  for (std::size_t i = 0; i < n; ++i)
    if (c.particles.id[i] < 0 || c.particles.id[i] >= c.nextId ||
        c.particles.material[i] < 0 || c.particles.material[i] >= int(c.model().materials.size()))
      return bad("particle " + std::to_string(i) + " has an invalid id or material");
  for (std::size_t i = 0; i < n; ++i) {
    const ParticleState& p = c.particles;
    // bounds far outside any scene, which keep the cell grid's cell counts representable
    constexpr double kFar = 1e6, kRMin = 1e-9, kRMax = 1e3;  // m
    if (!(std::fabs(p.x[i]) <= kFar && std::fabs(p.y[i]) <= kFar && std::fabs(p.z[i]) <= kFar))
      return bad("particle " + std::to_string(p.id[i]) +
                 " has a non-finite position or one beyond 1e6 m");
    if (!(p.radius[i] >= kRMin && p.radius[i] <= kRMax && p.invMass[i] > 0.0 &&
          std::isfinite(p.invMass[i])))
      return bad("particle " + std::to_string(p.id[i]) +
                 " has a radius outside [1e-9, 1e3] m or a non-positive mass");
    // a version 1 file's inertia must be the solid sphere's that the engine now derives
    if (version == 1) {
      const double derived = ParticleState::invInertiaOf(p.invMass[i], p.radius[i]);
      if (!(std::fabs(legacyInertia[i] - derived) <= 1e-12 * derived))
        return bad("particle " + std::to_string(p.id[i]) +
                   " has an inertia other than a solid sphere's (version 1 file)");
    }
  }
  {
    std::vector<int64_t> ids(c.particles.id);
    std::sort(ids.begin(), ids.end());
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
      return bad("two particles share an id");
  }
  uint64_t nm;
  if (!r.get(nm) || nm != c.model().materials.size()) return bad("pair table of another size");
  for (std::size_t k = 0; k < nm * nm; ++k)
    if (!r.get(c.muS[k]) || !r.get(c.muR[k])) return bad("truncated pair table");
  c.applyFriction();
  int32_t hw;
  std::vector<int64_t> own, par;
  std::vector<double> h;
  if (!r.get(hw) || hw != c.history.width) return bad("contact history of another width");
  if (!r.getVector(own, kMax) || !r.getVector(par, kMax) || !r.getVector(h, kMax) ||
      par.size() != own.size() || h.size() != own.size() * std::size_t(hw))
    return bad("truncated contact history");
  for (std::size_t k = 0; k < own.size(); ++k)
    if (own[k] < 0 || own[k] >= c.nextId || par[k] < 0 || par[k] >= c.nextId)
      return bad("contact history names an unknown particle");
  // no list yet: the next rebuild attaches the saved pairs' history to its own pairs
  NeighborList none;
  none.builds = c.list.builds;
  c.list = std::move(none);
  c.history.clear();
  resizePairBuffer(c.pairBuffer, 0);
  c.pendingHistory.ownerId = std::move(own);
  c.pendingHistory.partnerId = std::move(par);
  c.pendingHistory.data = std::move(h);
  // host effects first, so their saved state has somewhere to go
  if (addEffects) addEffects(world);
  uint64_t ne;
  if (!r.get(ne) || ne != c.effects().size())
    return bad("saved with other effects (tools, analysis) than this world has; add them "
               "before loading");
  for (std::size_t k = 0; k < ne; ++k) {
    std::string name, state;
    if (!r.getString(name, 1 << 20) || !r.getString(state, kMax)) return bad("truncated effect state");
    if (name != c.effects()[k]->name())
      return bad("effect " + std::to_string(k) + " is '" + name + "' in the file, '" +
                 c.effects()[k]->name() + "' here");
    if (!c.effects()[k]->restoreState(state)) return bad("effect '" + name + "' state unreadable");
  }
  if (r.remaining() != 0) return bad("trailing bytes");
  c.limits = computeTimeStepLimits(c.model(), c.model().materials, c.particles);
  c.rebuild();
  c.forcesValid = forcesValid != 0;
  return world;
}

}  // namespace dem
