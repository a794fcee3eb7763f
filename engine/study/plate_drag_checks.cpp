// The plate drag's checks before its first step (study/plate_drag_checks.hpp).
#include "study/plate_drag_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "dem/tool.hpp"
#include "integrate/time_step.hpp"
#include "run/bed_sizes.hpp"
#include "tool/tool_mesh.hpp"

namespace dem {

namespace {

// "%g" of a number, for messages
std::string g(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// The messages of one check run: each names where the key was written and its value in the
// unit it was written in.
class Findings {
 public:
  Findings(const std::string& file, const PlateDragKeys& keys) : file_(file), keys_(keys) {}
  // "file:line: plate_drag.depth_mm" (or "file: plate_drag.depth" where the line is unknown)
  std::string where(const std::string& key) const {
    if (const PlateDragKeyOrigin* o = origin(key)) {
      // a list element past the written list (a drag changed in code): the list's first
      // element's place, with this index
      if (keys_.count(key) == 0 && o->where.size() > 3) return o->where.substr(0, o->where.size() - 3) + key.substr(key.find('['));
      return o->where;
    }
    return file_ + ": plate_drag." + key;
  }
  bool mm(const std::string& key) const {
    const PlateDragKeyOrigin* o = origin(key);
    return o && o->mm;
  }
  // a length in the key's unit: "200 mm" or "0.2 m"
  std::string len(const std::string& key, double v) const {
    return mm(key) ? g(v * 1e3) + " mm" : g(v) + " m";
  }
  std::string range(const std::string& key, double a, double b) const {
    return mm(key) ? std::string("[") + g(a * 1e3) + ", " + g(b * 1e3) + "] mm"
                   : std::string("[") + g(a) + ", " + g(b) + "] m";
  }
  void error(const std::string& key, const std::string& text) {
    out.errors.push_back(where(key) + ": " + text);
  }
  void warning(const std::string& key, const std::string& text) {
    out.warnings.push_back(where(key) + ": " + text);
  }
  PlateDragFindings out;

 private:
  // the key's origin, or for "list[k]" not written that of "list[0]"
  const PlateDragKeyOrigin* origin(const std::string& key) const {
    if (auto it = keys_.find(key); it != keys_.end()) return &it->second;
    const std::size_t b = key.find('[');
    if (b == std::string::npos) return nullptr;
    auto first = keys_.find(key.substr(0, b) + "[0]");
    return first != keys_.end() && first->second.where.size() > 3 &&
                   first->second.where.compare(first->second.where.size() - 3, 3, "[0]") == 0
               ? &first->second
               : nullptr;
  }
  const std::string& file_;
  const PlateDragKeys& keys_;
};

// The plate's bounds in its own frame: the model's mesh (a scene from a file), else its
// vertices (a scene made in code); none when the scene has no such tool.
std::optional<Aabb> plateLocalBounds(const Model& m, const std::string& tool, Quat& orientation,
                                     Vec3& position) {
  for (std::size_t k = 0; k < m.tools.size(); ++k) {
    const ToolSpec& t = m.tools[k];
    if (t.name != tool) continue;
    orientation = t.orientation;
    position = t.position;
    if (k < m.toolMeshes.size() && m.toolMeshes[k]) return m.toolMeshes[k]->bounds;
    if (t.meshData.vertices.empty()) return std::nullopt;
    Aabb b{Vec3::Constant(1e300), Vec3::Constant(-1e300)};
    for (const Vec3& v : t.meshData.vertices) {
      b.lo = b.lo.cwiseMin(v * t.scale);
      b.hi = b.hi.cwiseMax(v * t.scale);
    }
    return b;
  }
  return std::nullopt;
}

// The plate's world bounds at its start with its origin at height 0 (the insertion sets z).
std::optional<Aabb> plateStartBox(const Model& m, const std::string& tool) {
  Quat q = Quat::Identity();
  Vec3 x = Vec3::Zero();
  const auto local = plateLocalBounds(m, tool, q, x);
  if (!local) return std::nullopt;
  x.z() = 0.0;
  Aabb b{Vec3::Constant(1e300), Vec3::Constant(-1e300)};
  for (int c = 0; c < 8; ++c) {
    const Vec3 p(c & 1 ? local->hi.x() : local->lo.x(), c & 2 ? local->hi.y() : local->lo.y(),
                 c & 4 ? local->hi.z() : local->lo.z());
    const Vec3 w = x + q * p;
    b.lo = b.lo.cwiseMin(w);
    b.hi = b.hi.cwiseMax(w);
  }
  return b;
}

bool hasBox(const Aabb& c) { return c.hi.x() > c.lo.x() && c.hi.y() > c.lo.y() && c.hi.z() > c.lo.z(); }

// The profile bins (study/plate_drag_profile.cpp: round(L / bin) equal bins over the
// container's x extent) whose centres lie in [from, to] of x - x0.
int binsIn(const Aabb& c, double bin, double x0, double from, double to) {
  const double L = c.hi.x() - c.lo.x();
  const int nx = std::max(1, int(std::round(L / bin)));
  int n = 0;
  for (int i = 0; i < nx; ++i) {
    const double rel = c.lo.x() + (i + 0.5) * L / nx - x0;
    n += rel >= from && rel <= to;
  }
  return n;
}

// Each phi_f range must hold a profile bin of width `bin` (`estimated`: the mean diameter is
// the size distribution's, the bed's own is checked once it is there).
void checkPhiBins(Findings& f, const Model& m, const PlateDragSpec& d, double bin, bool estimated) {
  if (!hasBox(m.container) || !(bin > 0.0)) return;
  double x0 = 0.0;
  Quat q;
  Vec3 pos = Vec3::Zero();
  if (!plateLocalBounds(m, d.tool, q, pos)) return;
  x0 = pos.x();
  for (std::size_t k = 0; k < d.phiRanges.size(); ++k) {
    const auto& r = d.phiRanges[k];
    const std::string key = "phi_f_ranges[" + std::to_string(k) + "]";
    if (binsIn(m.container, bin, x0, r[0], r[1]) == 0)
      f.error(key, f.range(key, r[0], r[1]) + " holds no profile bin (bins of " +
                       g(bin * 1e3) + " mm" +
                       (d.profileBin > 0.0 ? "" : estimated ? ", two mean diameters of the size distribution"
                                                            : ", two mean diameters of the bed") +
                       ", centred from the container's x- wall): phi_f would be the mean of no "
                       "bins; expected a range at least " + g(bin * 1e3) + " mm long, or a smaller profile_bin");
  }
}

// The mean of d and of d^3 over the size distribution (its quantile at 400 midpoints).
void diameterMoments(const SizeDistribution& s, double& mean, double& mean3) {
  const int n = 400;
  mean = mean3 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double q = s.quantile((i + 0.5) / n);
    mean += q / n;
    mean3 += q * q * q / n;
  }
}

// The run's time step where the scene alone gives it (a fixed dt, or a fraction of the
// contact time of a falling bed's lightest particles, as World::resolveTimeStep takes it); 0
// where the bed is a file's.
double dragTimeStep(const Scene& sc) {
  const Model& m = *sc.model;
  if (m.timeStep.dt > 0.0) return m.timeStep.dt;
  if (sc.bed.source != BedSpec::Source::Falling || !(m.timeStep.fractionOfContactTime > 0.0)) return 0.0;
  const ParticleState probe = lightestParticles(m, fallingBedSizes(m, sc.bed.falling));
  if (probe.size() == 0) return 0.0;
  const TimeStepLimits lim = computeTimeStepLimits(m, m.materials, probe);
  return lim.valid ? m.timeStep.fractionOfContactTime * lim.contactTime : 0.0;
}

}  // namespace

std::string PlateDragFindings::message(bool warningsAreErrors) const {
  std::string s;
  auto add = [&](const std::string& m) { s += (s.empty() ? "" : "\n") + m; };
  for (const std::string& e : errors) add(e);
  // the warnings too: refused with the flag, else beside the errors that refused the drag
  for (const std::string& w : warnings)
    add(warningsAreErrors ? w + " (a warning, refused with --warnings-as-errors)" : "warning: " + w);
  return s;
}

ExpectedSamples expectedSamples(const PlateDragSpec& d, double dt) {
  ExpectedSamples e;
  const double V = d.speed, ta = d.rampTime;
  if (!(V > 0.0) || !(d.averageRate > 0.0)) return e;
  double w = 1.0 / d.averageRate;
  if (dt > 0.0) w = std::max(1.0, std::ceil(w / dt * (1.0 - 1e-9))) * dt;
  e.travelPerSample = V * w;
  // the drag's time (plate_drag_stepping.cpp, dragEndTime) and the integral of X(t) over it:
  // X = V t^2 / (2 ta) on the ramp, then V ta / 2 + V (t - ta)
  const double T = ta + std::max(0.0, d.distance - 0.5 * V * ta) / V;
  auto area = [&](double t) {
    if (t <= ta) return ta > 0.0 ? V * t * t * t / (6.0 * ta) : 0.0;
    const double s = t - ta;
    return V * ta * ta / 6.0 + 0.5 * V * ta * s + 0.5 * V * s * s;
  };
  const double nAll = std::floor(T / w * (1.0 + 1e-9));
  const int64_t n = int64_t(std::min(nAll, 2e9));
  e.total = int(n);
  // window k's mean X, increasing in k: counts by bisection
  auto meanX = [&](int64_t k) { return (area(double(k + 1) * w) - area(double(k) * w)) / w; };
  auto firstAbove = [&](double x, bool orEqual) {
    int64_t lo = 0, hi = n;  // the first k in [0, n] with meanX > x (>= x when orEqual)
    while (lo < hi) {
      const int64_t mid = lo + (hi - lo) / 2;
      const double m = meanX(mid);
      if (orEqual ? m >= x : m > x) hi = mid;
      else lo = mid + 1;
    }
    return lo;
  };
  e.steady = int(firstAbove(d.steadyTo, false) - firstAbove(d.steadyFrom, true));
  e.yield = int(firstAbove(d.yieldDistance, false));
  e.lastX = n > 0 ? meanX(n - 1) : 0.0;
  return e;
}

PlateDragFindings checkPlateDragConfig(const PlateDragConfig& cfg) {
  Findings f(cfg.file, cfg.keys);
  const PlateDragSpec& d = cfg.drag;
  const Model& m = *cfg.scene.model;
  const FallingBedSpec& bed = cfg.scene.bed.falling;
  const ExpectedSamples s = expectedSamples(d, dragTimeStep(cfg.scene));
  const std::string at = " at speed " + g(d.speed) + " m/s (ramp_time " + g(d.rampTime) +
                         " s) and average_rate " + g(d.averageRate) + " Hz, " +
                         g(s.travelPerSample * 1e3) + " mm of travel per sample";

  const Aabb& c = m.container;
  // the size distribution's mean d and d^3: the highest bed below, and the bins' estimate
  double meanD = 0.0, meanD3 = 0.0;
  const bool falling = cfg.scene.bed.source == BedSpec::Source::Falling;
  if (falling) diameterMoments(bed.sizes, meanD, meanD3);

  // the depth against the highest bed the falling bed's particles can make
  if (falling && hasBox(c)) {
    const double area = (c.hi.x() - c.lo.x()) * (c.hi.y() - c.lo.y());
    const double solid = double(bed.count) * M_PI / 6.0 * meanD3 / area;
    const double highest = solid / kLoosestBedPacking + bed.sizes.maxDiameter();
    const double most = highest - meanD;
    if (d.depth >= most)
      f.error("depth", f.len("depth", d.depth) + ": deeper than any bed of bed.falling's " +
                           std::to_string(bed.count) + " particles in this container: "
                           "at a packing of " + g(kLoosestBedPacking) + ", looser than any poured "
                           "bed, they would stand " + g(highest * 1e3) + " mm over the " +
                           g((c.hi.x() - c.lo.x()) * 1e3) + " x " + g((c.hi.y() - c.lo.y()) * 1e3) +
                           " mm floor, and the plate's tip would be below the floor; expected a "
                           "depth below " + f.len("depth", most) +
                           " (the bed's measured height less a mean diameter is checked once it is prepared)");
  }
  // the sampling: each force window holds enough averaged samples to be a measure
  if (s.steady < kMinWindowSamples)
    f.error("steady_window", f.range("steady_window", d.steadyFrom, d.steadyTo) + " holds " +
                                 std::to_string(s.steady) + " averaged samples" + at +
                                 "; expected at least " + std::to_string(kMinWindowSamples) +
                                 ": a window at least " +
                                 f.len("steady_window", kMinWindowSamples * s.travelPerSample) +
                                 " long, an average_rate of at least " +
                                 g(kMinWindowSamples * d.speed / (d.steadyTo - d.steadyFrom)) +
                                 " Hz, or a slower drag");
  if (s.yield < kMinWindowSamples)
    f.error("yield_distance", f.len("yield_distance", d.yieldDistance) + ": [0, " +
                                  f.len("yield_distance", d.yieldDistance) + "] holds " +
                                  std::to_string(s.yield) + " averaged samples" + at +
                                  "; expected at least " + std::to_string(kMinWindowSamples) +
                                  ": a yield_distance of about " +
                                  f.len("yield_distance", kMinWindowSamples * s.travelPerSample) +
                                  " or more, a higher average_rate, or a slower drag");
  else if (!(s.lastX > d.yieldDistance))
    f.error("yield_distance", f.len("yield_distance", d.yieldDistance) +
                                  ": the last averaged sample is at X = " +
                                  f.len("yield_distance", s.lastX) +
                                  ", and F_D at the yield distance needs a sample beyond it; "
                                  "expected a yield_distance below " +
                                  f.len("yield_distance", s.lastX));
  const double rampDist = 0.5 * d.speed * d.rampTime;
  if (rampDist > d.distance * (1.0 - 1e-9))
    f.warning("ramp_time", g(d.rampTime) + " s: the ramp covers " + f.len("distance", rampDist) +
                               ", the whole drag of " + f.len("distance", d.distance) +
                               ": the plate never drags at constant speed; expected a ramp_time below " +
                               g(2.0 * d.distance / d.speed) + " s");
  else if (d.steadyFrom < rampDist * (1.0 - 1e-9))
    f.warning("steady_window", f.range("steady_window", d.steadyFrom, d.steadyTo) +
                                   " starts within the ramp (X up to " +
                                   f.len("steady_window", rampDist) +
                                   "), where the speed is not yet V; expected a window from " +
                                   f.len("steady_window", rampDist) + " on");

  // a quasi-static drag, as the paper's measures assume
  const double gAcc = m.effects.gravity ? m.gravity.norm() : 0.0;
  if (gAcc > 0.0 && d.depth > 0.0) {
    const double fr = d.speed * d.speed / (gAcc * d.depth);
    if (fr > kMaxQuasiStaticFroude)
      f.warning("speed", g(d.speed) + " m/s: Froude number V^2 / (g d) = " + g(fr) + " at the tip depth " +
                             g(d.depth * 1e3) + " mm, above " + g(kMaxQuasiStaticFroude) +
                             ": the paper's measures assume a slow (quasi-static) drag, and the "
                             "grains' inertia adds to the force here; expected a speed up to " +
                             g(std::sqrt(kMaxQuasiStaticFroude * gAcc * d.depth)) + " m/s");
  }

  // phi_f ranges and the fields window inside the swept region [0, distance]
  for (std::size_t k = 0; k < d.phiRanges.size(); ++k) {
    const auto& r = d.phiRanges[k];
    const std::string key = "phi_f_ranges[" + std::to_string(k) + "]";
    if (r[1] > d.distance * (1 + 1e-12))
      f.error(key, f.range(key, r[0], r[1]) + " reaches beyond the swept region: the plate "
                   "sweeps x - x0 in [0, " + f.len(key, d.distance) + "]; expected a range within it");
  }
  if (d.fields && d.fields->windowTo >= d.fields->windowFrom) {
    const FieldSpec& fs = *d.fields;
    if (fs.windowTo > d.distance * (1 + 1e-12)) {
      f.error("fields.window", f.range("fields.window", fs.windowFrom, fs.windowTo) +
                                   " reaches beyond the drag distance " +
                                   f.len("fields.window", d.distance) + "; expected a window within it");
    } else {
      PlateDragSpec probe = d;
      probe.averageRate = fs.rate;
      probe.steadyFrom = fs.windowFrom;
      probe.steadyTo = fs.windowTo;
      if (expectedSamples(probe, dragTimeStep(cfg.scene)).steady < 1)
        f.error("fields.window", f.range("fields.window", fs.windowFrom, fs.windowTo) +
                                     " holds no field sample at fields.rate " + g(fs.rate) +
                                     " Hz (" + g(d.speed / fs.rate * 1e3) +
                                     " mm of travel per sample); expected a window at least that "
                                     "long, or a higher rate");
    }
  }
  // the bins: of profile_bin, or two mean diameters of the size distribution (an estimate of
  // the bed's, which checkPlateOnBed uses)
  if (d.profileBin > 0.0) checkPhiBins(f, m, d, d.profileBin, false);
  else if (falling) checkPhiBins(f, m, d, 2.0 * meanD, true);

  // the tool's placement: inside the walls, and the whole drag path short of the end wall
  const auto box = plateStartBox(m, d.tool);
  if (!hasBox(c))  // walls listed one by one: nothing to place the plate against
    f.warning("tool.position", "the scene has no container box: the plate's placement against "
                               "its walls and floor, and the depth against the bed, are not checked");
  if (hasBox(c) && box) {
    const std::string pos = "tool.position";
    if (box->lo.y() < c.lo.y() || box->hi.y() > c.hi.y() || box->lo.x() < c.lo.x())
      f.error(pos, "the plate spans x = " + g(box->lo.x() * 1e3) + " to " + g(box->hi.x() * 1e3) +
                       " mm, y = " + g(box->lo.y() * 1e3) + " to " + g(box->hi.y() * 1e3) +
                       " mm at its start, not inside the container (x from " + g(c.lo.x() * 1e3) +
                       " mm, y " + g(c.lo.y() * 1e3) + " to " + g(c.hi.y() * 1e3) +
                       " mm); expected a position that puts the plate inside its walls");
    const double travel = std::max(d.distance, rampDist);
    const double clearance = c.hi.x() - (box->hi.x() + travel);
    const double need = kEndWallClearanceDepths * d.depth;
    if (clearance < need)
      f.error("distance", f.len("distance", d.distance) + ": the plate's front ends at x = " +
                              g((box->hi.x() + travel) * 1e3) + " mm, " + g(clearance * 1e3) +
                              " mm short of the end wall at x = " + g(c.hi.x() * 1e3) +
                              " mm; expected a clearance of at least " + g(kEndWallClearanceDepths) +
                              " tip depth (" + g(need * 1e3) + " mm), the heap ahead of the "
                              "plate: a distance up to " +
                              f.len("distance", std::max(0.0, c.hi.x() - need - box->hi.x())));
  }
  return f.out;
}

PlateDragFindings checkPlateOnBed(const std::string& file, const PlateDragKeys& keys,
                                  const Model& m, const PlateDragSpec& d, double surface,
                                  double meanDiameter) {
  Findings f(file, keys);
  const Aabb& c = m.container;
  if (hasBox(c)) {
    const double height = surface - c.lo.z();
    const double most = height - meanDiameter;
    if (!(d.depth < most))
      f.error("depth", f.len("depth", d.depth) + ": the plate's lowest point would be " +
                           g((surface - d.depth) * 1e3 - c.lo.z() * 1e3) +
                           " mm from the container floor (the bed measures " + g(height * 1e3) +
                           " mm from the floor to its surface); expected a depth below " +
                           f.len("depth", most) +
                           " (the bed's height less one mean diameter, " + g(meanDiameter * 1e3) +
                           " mm: a tip on the floor scrapes the floor's layer, not the bed)");
  }
  if (auto box = plateStartBox(m, d.tool); box && box->hi.z() - box->lo.z() < d.depth)
    f.warning("depth", f.len("depth", d.depth) + ": deeper than the plate is tall (" +
                           g((box->hi.z() - box->lo.z()) * 1e3) +
                           " mm): grains lie on its top edge and ride with it");
  if (!(d.profileBin > 0.0)) checkPhiBins(f, m, d, 2.0 * meanDiameter, false);
  return f.out;
}

}  // namespace dem
