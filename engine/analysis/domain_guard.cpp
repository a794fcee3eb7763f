// The domain guard (domain_guard.hpp): removes, counts and reports particles outside a box.
#include "analysis/domain_guard.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <sstream>

#include "world/world_core.hpp"

namespace dem {

DomainGuard::DomainGuard(const Aabb& box, int64_t every, int maxWarnings)
    : box_(box), every_(std::max<int64_t>(1, every)), maxWarnings_(std::max(0, maxWarnings)) {}

void DomainGuard::endOfStep(StepContext& ctx) {
  WorldCore& w = coreOf(ctx);
  if (w.step % every_ != 0) return;
  ParticleState& p = w.particles;
  const std::size_t n = p.size();
  std::vector<char> flag;
  std::size_t found = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x[3] = {p.x[i], p.y[i], p.z[i]};
    bool finite = true, inside = true;
    for (int a = 0; a < 3; ++a) {
      finite = finite && std::isfinite(x[a]);
      inside = inside && x[a] >= box_.lo[a] && x[a] <= box_.hi[a];
    }
    // a non-finite particle is an error for World::step and the watchdog, not a departure
    if (!finite || inside) continue;
    if (flag.empty()) flag.assign(n, 0);
    flag[i] = 1;
    ++found;
  }
  if (found == 0) return;
  // records in ascending id, so the report does not depend on the slot order
  std::vector<RemovedParticle> now;
  for (std::size_t i = 0; i < n; ++i)
    if (flag[i])
      now.push_back({p.id[i], w.step, Vec3(p.x[i], p.y[i], p.z[i]), Vec3(p.vx[i], p.vy[i], p.vz[i])});
  std::sort(now.begin(), now.end(), [](auto& a, auto& b) { return a.id < b.id; });
  std::size_t quiet = 0;
  for (const RemovedParticle& r : now) {
    ++removed_;
    if (removed_ > uint64_t(maxWarnings_)) {
      ++quiet;
      continue;
    }
    std::ostringstream s;
    s << "domain guard: step " << r.step << ": particle " << r.id << " left the domain at ("
      << r.position.x() << ", " << r.position.y() << ", " << r.position.z() << ") m, speed "
      << r.velocity.norm() << " m/s; removed (" << removed_ << " so far)";
    warnings_.push_back(s.str());
    std::cerr << "warning: " << s.str() << "\n";
  }
  // past the first few, one line per check
  if (quiet > 0) {
    std::ostringstream s;
    s << "domain guard: step " << w.step << ": " << quiet << " more particle(s) left the domain "
      << "and were removed (" << removed_ << " in all)";
    warnings_.push_back(s.str());
    std::cerr << "warning: " << s.str() << "\n";
  }
  records_.insert(records_.end(), now.begin(), now.end());
  // the force arrays are compacted with the particles and still hold this step's forces of
  // those that stay, so only the lists are rebuilt: a second force pass now would add a
  // second tangential-history increment to every contact
  w.removeParticlesIf(flag);
}

std::string DomainGuard::saveState() const {
  std::string b(sizeof removed_, '\0');
  std::memcpy(b.data(), &removed_, sizeof removed_);
  return b;
}

bool DomainGuard::restoreState(const std::string& bytes) {
  if (bytes.size() != sizeof removed_) return false;
  std::memcpy(&removed_, bytes.data(), sizeof removed_);
  return true;
}

}  // namespace dem
