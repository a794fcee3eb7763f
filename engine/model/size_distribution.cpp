#include <algorithm>

#include "dem/size_distribution.hpp"

namespace dem {

double SizeDistribution::minDiameter() const {
  return kind == Kind::Table ? tableD.front() : dMin;
}

double SizeDistribution::maxDiameter() const {
  switch (kind) {
    case Kind::Fixed: return dMin;
    case Kind::Uniform: return dMax;
    case Kind::Table: return tableD.back();
  }
  return dMin;
}

double SizeDistribution::quantile(double u) const {
  switch (kind) {
    case Kind::Fixed: return dMin;
    case Kind::Uniform: return dMin + u * (dMax - dMin);
    case Kind::Table: {
      // inverse of the piecewise-linear cumulative fraction
      if (u <= tableF.front()) return tableD.front();
      for (std::size_t k = 1; k < tableF.size(); ++k)
        if (u <= tableF[k]) {
          const double span = tableF[k] - tableF[k - 1];
          const double t = span > 0 ? (u - tableF[k - 1]) / span : 0.0;
          return tableD[k - 1] + t * (tableD[k] - tableD[k - 1]);
        }
      return tableD.back();
    }
  }
  return dMin;
}

}  // namespace dem
