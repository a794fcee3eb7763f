#include <cmath>
#include <numbers>

#include "dem/material.hpp"

namespace dem {

double dampingFactor(double e) {
  // Eqs. (9)-(10): the damping that makes a linear oscillator rebound with restitution e.
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -2.0 * l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

int MaterialTable::add(Material m) {
  const std::size_t n = materials_.size();
  materials_.push_back(std::move(m));
  // grow the square pair table, keeping existing rows
  std::vector<PairParams> grown((n + 1) * (n + 1));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) grown[a * (n + 1) + b] = pairs_[a * n + b];
  pairs_.swap(grown);
  return int(n);
}

int MaterialTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < materials_.size(); ++i)
    if (materials_[i].name == name) return int(i);
  return -1;
}

void MaterialTable::setPair(int a, int b, PairParams p) {
  p.cDamp = dampingFactor(p.e);
  p.dampN = p.cDamp * std::sqrt(p.kn);
  p.dampT = p.cDamp * std::sqrt(p.kt);
  p.defined = true;
  pairs_[a * materials_.size() + b] = p;
  pairs_[b * materials_.size() + a] = p;
}

}  // namespace dem
