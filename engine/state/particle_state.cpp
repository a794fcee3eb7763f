#include "dem/particle_state.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <numbers>
#include <type_traits>

namespace dem {

namespace {
template <class F>
void forEachArray(ParticleState& s, F&& f) {
  f(s.x); f(s.y); f(s.z);
  f(s.vx); f(s.vy); f(s.vz);
  f(s.wx); f(s.wy); f(s.wz);
  f(s.fx); f(s.fy); f(s.fz);
  f(s.tx); f(s.ty); f(s.tz);
  f(s.radius); f(s.invMass);
  f(s.material); f(s.id);
}
}  // namespace

std::size_t ParticleState::add(int64_t pid, double px, double py, double pz, double r,
                               double density, int32_t mat) {
  const std::size_t k = size();
  resize(k + 1);
  x[k] = px;
  y[k] = py;
  z[k] = pz;
  radius[k] = r;
  // solid sphere: m = 4/3 pi r^3 rho (I = 2/5 m r^2: invInertia())
  const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * density;
  invMass[k] = 1.0 / m;
  material[k] = mat;
  id[k] = pid;
  return k;
}

void ParticleState::resize(std::size_t n) {
  forEachArray(*this, [n](auto& a) { a.resize(n, 0); });
}

void ParticleState::permute(const std::vector<int32_t>& order) {
  // into a new array of exactly n, swapped in: the same work as copying first, and the
  // arrays lose the slack that growing them particle by particle left (up to 2x)
  forEachArray(*this, [&order](auto& a) {
    std::remove_reference_t<decltype(a)> sorted(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = a[std::size_t(order[k])];
    a.swap(sorted);
  });
}

void ParticleState::removeIf(const std::vector<char>& remove) {
  forEachArray(*this, [&remove](auto& a) {
    std::size_t w = 0;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (!remove[k]) a[w++] = a[k];
    a.resize(w);
  });
}

std::vector<int32_t> ParticleState::slotsInIdOrder() const {
  std::vector<int32_t> s(size());
  std::iota(s.begin(), s.end(), 0);
  std::sort(s.begin(), s.end(), [this](int32_t a, int32_t b) { return id[a] < id[b]; });
  return s;
}

std::vector<int32_t> ParticleState::entriesInIdOrder(const std::vector<int32_t>& slots) const {
  std::vector<int32_t> k(slots.size());
  std::iota(k.begin(), k.end(), 0);
  // (an entry naming no particle, a stale slot, goes last)
  const auto key = [&](int32_t e) {
    const int32_t s = slots[std::size_t(e)];
    return s >= 0 && std::size_t(s) < size() ? id[std::size_t(s)] : INT64_MAX;
  };
  std::stable_sort(k.begin(), k.end(), [&](int32_t a, int32_t b) { return key(a) < key(b); });
  return k;
}

double ParticleState::meanDiameter() const {
  double s = 0.0;
  for (const int32_t i : slotsInIdOrder()) s += 2.0 * radius[std::size_t(i)];
  return size() ? s / double(size()) : 0.0;
}

std::size_t ParticleState::bytesPerParticle() const {
  return 17 * sizeof(double) + sizeof(int32_t) + sizeof(int64_t);
}

}  // namespace dem
