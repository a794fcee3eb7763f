#pragma once
// Particle size distributions: a single size, a uniform range of diameters, or a cumulative
// number-based table of (diameter, fraction passing) such as the paper's Fig. 2.
#include <cstdint>
#include <random>
#include <vector>

namespace dem {

struct SizeDistribution {
  enum class Kind { Fixed, Uniform, Table };
  Kind kind = Kind::Fixed;
  double dMin = 0.0, dMax = 0.0;  // diameters, m (Fixed uses dMin)
  // Table: diameters ascending with cumulative number fraction from 0 to 1, inverse-sampled
  // with linear interpolation between rows.
  std::vector<double> tableD, tableF;

  double minDiameter() const;
  double maxDiameter() const;
  // Diameter at cumulative fraction u in [0, 1].
  double quantile(double u) const;
  double median() const { return quantile(0.5); }
  template <class Rng>
  double sample(Rng& rng) const {
    return quantile(std::uniform_real_distribution<double>(0.0, 1.0)(rng));
  }
};

}  // namespace dem
