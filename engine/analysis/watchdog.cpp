// Runtime guards (watchdog.hpp): finite state, speed and energy growth, with a message that
// names the step, the particle or contact, and the likely cause.
#include "analysis/watchdog.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <sstream>
#include <vector>

#include "contact/wall_forces.hpp"
#include "tool/tool_effect.hpp"
#include "world/world_core.hpp"

namespace dem {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// The largest overlap of any contact now, relative to the smaller diameter, with its
// description ("particles 12 and 40", "particle 7 and wall 'z-'", "particle 3 and tool 'plate'").
struct WorstContact {
  double relative = 0.0;
  double overlap = 0.0;
  std::string what;
};

WorstContact worstContact(const WorldCore& c) {
  WorstContact best;
  const ParticleState& p = c.particles;
  if (c.listValid)
    c.list.forEachPair([&](std::size_t, int32_t i, int32_t j) {
      if (std::size_t(i) >= p.size() || std::size_t(j) >= p.size()) return;
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
      const double ov = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      const double rel = ov / (2.0 * std::min(p.radius[i], p.radius[j]));
      if (rel > best.relative) {
        best.relative = rel;
        best.overlap = ov;
        best.what = "particles " + std::to_string(p.id[i]) + " and " + std::to_string(p.id[j]);
      }
    });
  // candidates' slots are those of the last rebuild: stale while the list is invalid
  if (!c.listValid) return best;
  if (const WallContacts* w = c.findEffect<WallContacts>())
    for (std::size_t k = 0; k < w->slot.size(); ++k) {
      const int32_t i = w->slot[k];
      if (std::size_t(i) >= p.size()) continue;
      const Wall& wl = c.model().walls[w->wall[k]];
      const double dist = (p.x[i] - wl.point.x()) * wl.normal.x() +
                          (p.y[i] - wl.point.y()) * wl.normal.y() +
                          (p.z[i] - wl.point.z()) * wl.normal.z();
      const double ov = p.radius[i] - dist;
      const double rel = ov / (2.0 * p.radius[i]);
      if (rel > best.relative) {
        best.relative = rel;
        best.overlap = ov;
        best.what = "particle " + std::to_string(p.id[i]) + " and wall '" + wl.name + "'";
      }
    }
  for (const auto& e : c.effects())
    if (const auto* t = dynamic_cast<const ToolEffect*>(e.get()))
      for (std::size_t k = 0; k < t->slot.size() && k < t->count.size(); ++k)
        for (int s = 0; s < t->count[k]; ++s) {
          const int32_t i = t->slot[k];
          if (std::size_t(i) >= p.size()) continue;
          const double ov = t->cover[k * ToolEffect::kSlots + s];
          const double rel = ov / (2.0 * p.radius[i]);
          if (rel > best.relative) {
            best.relative = rel;
            best.overlap = ov;
            best.what = "particle " + std::to_string(p.id[i]) + " and tool '" + t->spec().name + "'";
          }
        }
  return best;
}

// Total mechanical energy of the particles, summed on one thread in id order.
struct EnergyParts {
  double kinetic = 0.0, gravity = 0.0, elastic = 0.0, liftScale = 0.0;
};

EnergyParts energyOf(const WorldCore& c) {
  EnergyParts e;
  const ParticleState& p = c.particles;
  const Model& m = c.model();
  const double g = m.effects.gravity ? m.gravity.norm() : 0.0;
  std::vector<int32_t> byId(std::size_t(std::max<int64_t>(c.nextId, 0)), -1);
  for (std::size_t i = 0; i < p.size(); ++i) byId[p.id[i]] = int32_t(i);
  for (int32_t i : byId) {
    if (i < 0) continue;
    const double mass = 1.0 / p.invMass[i];
    e.kinetic += 0.5 * mass * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    e.kinetic += 0.5 / p.invInertia(std::size_t(i)) * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
    if (m.effects.gravity)
      e.gravity -= mass * (m.gravity.x() * p.x[i] + m.gravity.y() * p.y[i] + m.gravity.z() * p.z[i]);
    e.liftScale += mass * g * p.radius[i];
  }
  const int nm = int(c.model().materials.size());
  auto kn = [&](int a, int b) { return c.model().materials.pair(a, b).kn; };
  // candidates' slots are those of the last rebuild: stale while the list is invalid
  if (!c.listValid) return e;
  // in id order, as the particle terms: owners by id, each row's partners by id
  for (const int32_t i : byId) {
    if (i < 0) continue;
    for (int32_t k = c.list.rowStart[i]; k < c.list.rowStart[i + 1]; ++k) {
      const int32_t j = c.list.partner[k];
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
      const double ov = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (ov > 0.0) e.elastic += 0.5 * kn(p.material[i], p.material[j]) * ov * ov;
    }
  }
  // wall and tool contacts by particle id as well (their candidates are in slot order)
  if (const WallContacts* w = c.findEffect<WallContacts>())
    for (const int32_t k : p.entriesInIdOrder(w->slot)) {
      const int32_t i = w->slot[k];
      const Wall& wl = m.walls[w->wall[k]];
      const double dist = (p.x[i] - wl.point.x()) * wl.normal.x() +
                          (p.y[i] - wl.point.y()) * wl.normal.y() +
                          (p.z[i] - wl.point.z()) * wl.normal.z();
      const double ov = p.radius[i] - dist;
      if (ov > 0.0 && wl.material >= 0 && wl.material < nm)
        e.elastic += 0.5 * kn(p.material[i], wl.material) * ov * ov;
    }
  for (const auto& ef : c.effects())
    if (const auto* t = dynamic_cast<const ToolEffect*>(ef.get()))
      for (const int32_t k : p.entriesInIdOrder(t->slot)) {
        if (std::size_t(k) >= t->count.size()) continue;
        for (int s = 0; s < t->count[k]; ++s) {
          const double ov = t->cover[k * ToolEffect::kSlots + s];
          if (ov > 0.0) e.elastic += 0.5 * kn(p.material[t->slot[k]], t->spec().material) * ov * ov;
        }
      }
  return e;
}

// true when any value of d[0, n) is NaN or infinite: all exponent bits set. Integer
// arithmetic, so the loop vectorises (a floating-point sum would not, without reassociation).
bool anyNonFinite(const double* d, std::size_t n) {
  constexpr uint64_t kExp = 0x7ff0000000000000ULL;
  uint64_t bad = 0;
  for (std::size_t i = 0; i < n; ++i) {
    uint64_t b;
    std::memcpy(&b, d + i, sizeof b);
    bad |= uint64_t((b & kExp) == kExp);
  }
  return bad != 0;
}

}  // namespace

Watchdog::Watchdog(WatchdogOptions options) : options_(std::move(options)) {
  options_.finiteEvery = std::max<int64_t>(1, options_.finiteEvery);
  options_.energyEvery = std::max<int64_t>(0, options_.energyEvery);
}

bool Watchdog::restoreState(const std::string&) {
  resetEnergy();
  return true;
}

int64_t Watchdog::checkInterval() const {
  return options_.energyEvery > 0 ? std::gcd(options_.finiteEvery, options_.energyEvery)
                                  : options_.finiteEvery;
}

void Watchdog::resetEnergy() {
  fresh_ = true;
  energy_ = {};
}

void Watchdog::noteCheckpoint(const std::string& text) {
  if (trip_) trip_->message += text;
}

void Watchdog::endOfStep(StepContext& ctx) {
  WorldCore& w = coreOf(ctx);
  if (trip_) return;
  // the particle set changed (insertion, removal): a new energy reference
  if (w.particles.size() != count_) {
    count_ = w.particles.size();
    countSince_ = w.step;
    insertOverlap_ = worstContact(w).relative;
    resetEnergy();
  }
  if (options_.energyEvery > 0) accumulateToolWork(w);
  if (w.step % options_.finiteEvery == 0) checkFinite(w);
  if (!trip_ && options_.energyEvery > 0 && w.step % options_.energyEvery == 0) checkEnergy(w);
}

bool Watchdog::touchesParticlesAt(const StepContext& ctx, const StepEnd& end) const {
  const WorldCore& w = coreOf(ctx);
  if (trip_) return false;
  return w.particles.size() != count_ || end.step % options_.finiteEvery == 0 ||
         (options_.energyEvery > 0 && end.step % options_.energyEvery == 0);
}

void Watchdog::checkFinite(WorldCore& w) {
  const ParticleState& p = w.particles;
  const std::size_t n = p.size();
  const std::vector<double>* arrays[] = {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz,
                                         &p.fx, &p.fy, &p.fz, &p.x,  &p.y,  &p.z};
  bool bad0 = false;
  for (const auto* a : arrays) bad0 = bad0 || anyNonFinite(a->data(), a->size());
  if (bad0) {
    // find the lowest id with a non-finite value
    int64_t bad = -1;
    std::size_t slot = 0;
    for (std::size_t i = 0; i < n; ++i) {
      bool fin = true;
      for (const auto* a : arrays) fin = fin && std::isfinite((*a)[i]);
      if (!fin && (bad < 0 || p.id[i] < bad)) {
        bad = p.id[i];
        slot = i;
      }
    }
    std::ostringstream s;
    s << "the state is no longer finite: particle " << bad << " has";
    if (!std::isfinite(p.fx[slot]) || !std::isfinite(p.fy[slot]) || !std::isfinite(p.fz[slot]))
      s << " a non-finite force";
    else if (!std::isfinite(p.vx[slot]) || !std::isfinite(p.vy[slot]) || !std::isfinite(p.vz[slot]))
      s << " a non-finite velocity";
    else if (!std::isfinite(p.x[slot]) || !std::isfinite(p.y[slot]) || !std::isfinite(p.z[slot]))
      s << " a non-finite position";
    else
      s << " a non-finite spin";
    s << " (position " << fmt(p.x[slot]) << ", " << fmt(p.y[slot]) << ", " << fmt(p.z[slot]) << ")";
    trip(w, s.str());
    return;
  }
  if (options_.maxSpeed > 0.0) {
    double v2max = 0.0;
    std::size_t fastest = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
      if (v2 > v2max) v2max = v2, fastest = i;
    }
    if (v2max > options_.maxSpeed * options_.maxSpeed) {
      std::ostringstream s;
      s << "particle " << p.id[fastest] << " moves at " << fmt(std::sqrt(v2max))
        << " m/s, above the limit " << fmt(options_.maxSpeed) << " m/s (position "
        << fmt(p.x[fastest]) << ", " << fmt(p.y[fastest]) << ", " << fmt(p.z[fastest]) << ")";
      trip(w, s.str());
    }
  }
}

void Watchdog::accumulateToolWork(const WorldCore& w) {
  // power the tools deliver to the particles: -(F . v_ref + T . omega), trapezoidal in time;
  // F and T act on the tool, about the report point, whose velocity is v + omega x (ref - x0)
  std::size_t k = 0;
  for (const auto& e : w.effects()) {
    const auto* t = dynamic_cast<const ToolEffect*>(e.get());
    if (!t) continue;
    const ToolWrench now = t->wrench();
    const ToolPose& pose = t->pose();
    if (toolForce_.size() <= k) {
      toolForce_.push_back(now.world.force);
      toolTorque_.push_back(now.world.torque);
    }
    const Vec3 vRef = pose.velocity + pose.angularVelocity.cross(now.point - pose.position);
    const Vec3 f = 0.5 * (toolForce_[k] + now.world.force);
    const Vec3 tq = 0.5 * (toolTorque_[k] + now.world.torque);
    energy_.toolWork -= w.dt * (f.dot(vRef) + tq.dot(pose.angularVelocity));
    toolForce_[k] = now.world.force;
    toolTorque_[k] = now.world.torque;
    ++k;
  }
}

void Watchdog::checkEnergy(WorldCore& w) {
  const EnergyParts e = energyOf(w);
  const double total = e.kinetic + e.gravity + e.elastic - energy_.toolWork;
  energy_.total = total;
  ++energy_.checks;
  if (!std::isfinite(total)) {
    trip(w, "the total energy is no longer finite");
    return;
  }
  energy_.scale = std::max(energy_.scale, e.kinetic + e.elastic + e.liftScale);
  if (fresh_) {
    energy_.lowest = total;
    fresh_ = false;
    return;
  }
  const double rise = total - energy_.lowest;
  if (rise > options_.energyTolerance * energy_.scale) {
    const ParticleState& p = w.particles;
    double v2max = 0.0;
    std::size_t fastest = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
      if (v2 > v2max) v2max = v2, fastest = i;
    }
    std::ostringstream s;
    s << "the total energy rose by " << fmt(rise) << " J (from " << fmt(energy_.lowest) << " to "
      << fmt(total) << " J; allowed " << fmt(options_.energyTolerance * energy_.scale)
      << " J) without external work; fastest particle " << (p.size() ? p.id[fastest] : -1)
      << " at " << fmt(std::sqrt(v2max)) << " m/s";
    trip(w, s.str());
    return;
  }
  energy_.lowest = std::min(energy_.lowest, total);
}

void Watchdog::trip(const WorldCore& w, const std::string& what) {
  std::ostringstream s;
  s << w.model().sourceFile << ": watchdog: step " << w.step << " (t = " << fmt(w.time)
    << " s): " << what;
  const WorstContact worst = worstContact(w);
  if (worst.relative > 0.0)
    s << "; largest overlap " << fmt(worst.overlap) << " m (" << fmt(100.0 * worst.relative)
      << "% of the smaller diameter) between " << worst.what;
  // likely causes, most specific first
  std::vector<std::string> causes;
  for (const auto& e : w.effects())
    if (const auto* t = dynamic_cast<const ToolEffect*>(e.get())) {
      const double speed =
          t->pose().velocity.norm() + t->pose().angularVelocity.norm() * t->mesh().maxRadius;
      const double safe = t->safeSpeed(w);
      if (safe > 0.0 && speed > safe)
        causes.push_back("a tool too fast: tool '" + t->spec().name + "' moves " + fmt(speed) +
                         " m/s, above its safe speed " + fmt(safe) + " m/s");
    }
  if (insertOverlap_ > 0.05 && w.step - countSince_ < 100000)
    causes.push_back("overlap on insertion: the particles started with overlaps up to " +
                     fmt(100.0 * insertOverlap_) +
                     "% of a diameter (relax them first: relaxOverlaps in prepare/overlap_relax.hpp)");
  if (w.limits.valid && w.limits.stableLimit > 0.0 && w.dt > 0.5 * w.limits.stableLimit)
    causes.push_back("step too large for the stiffness: dt = " + fmt(w.dt) + " s is " +
                     fmt(w.dt / w.limits.stableLimit) + " of the stability limit " +
                     fmt(w.limits.stableLimit) + " s (try at most 0.3)");
  if (worst.relative > 0.1 && causes.empty())
    causes.push_back("contacts overlap more than 10% of a diameter: the stiffness k_n may be too "
                     "low for the load, or the step too large for it");
  s << "; likely cause: ";
  if (causes.empty()) s << "unknown (inspect the checkpoint)";
  for (std::size_t k = 0; k < causes.size(); ++k) s << (k ? "; or " : "") << causes[k];
  trip_ = Error{s.str()};
}

Status stepWatched(World& world, int64_t steps, Watchdog& dog) {
  const int64_t chunk = dog.checkInterval();
  int64_t done = 0;
  while (done < steps && !dog.tripped()) {
    // end each chunk on a check step, so the world stops exactly where the trip was seen
    const int64_t toNext = chunk - (world.stepCount() % chunk);
    const int64_t n = std::min(steps - done, toNext);
    Status s = world.step(n);
    done += n;
    if (!s) {
      // positions went non-finite between two checks: name the particle; no checkpoint
      const ParticleState& p = world.particles();
      int64_t bad = -1;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (!(std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.z[i])) &&
            (bad < 0 || p.id[i] < bad))
          bad = p.id[i];
      std::string m = s.error().message;
      if (bad >= 0) m += "; first non-finite particle: id " + std::to_string(bad);
      m += "; no checkpoint written (the state cannot be resumed), earlier files are untouched";
      return Error{m};
    }
  }
  if (!dog.tripped()) return {};
  const std::string& path = dog.options().checkpointPath;
  if (!path.empty()) {
    Status c = world.saveCheckpoint(path);
    dog.noteCheckpoint(c ? "; checkpoint written to " + path
                         : "; the checkpoint could not be written: " + c.error().message);
  }
  return dog.status();
}

}  // namespace dem
