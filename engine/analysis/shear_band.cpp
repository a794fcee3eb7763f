#include "analysis/shear_band.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace dem {

namespace {

// xi where the profile crosses `level` between samples a and b (linear interpolation)
double crossing(const std::vector<double>& xi, const std::vector<double>& g, std::size_t a,
                std::size_t b, double level) {
  const double dg = g[b] - g[a];
  const double t = dg != 0.0 ? (level - g[a]) / dg : 0.5;
  return xi[a] + std::clamp(t, 0.0, 1.0) * (xi[b] - xi[a]);
}

}  // namespace

ShearBand detectShearBand(const std::vector<double>& xi, const std::vector<double>& g,
                          const std::vector<double>& phiLocal,
                          const std::vector<double>& speed, const BandSearch& s) {
  ShearBand b;
  const std::size_t n = std::min(xi.size(), g.size());
  // the search range [i0, i1) and its peak and baseline
  std::size_t i0 = 0;
  while (i0 < n && xi[i0] < s.from) ++i0;
  std::size_t i1 = i0;
  while (i1 < n && xi[i1] <= s.to) ++i1;
  std::size_t kmax = n;
  double lo = INFINITY;
  for (std::size_t k = i0; k < i1; ++k) {
    if (!std::isfinite(g[k])) continue;
    if (kmax == n || g[k] > g[kmax]) kmax = k;
    lo = std::min(lo, g[k]);
  }
  // the flow region: forward from the plate face while |v|/V >= threshold
  if (speed.size() == n) {
    std::size_t k = 0;
    while (k < n && (xi[k] < 0.0 || !std::isfinite(speed[k]))) ++k;
    if (k < n && speed[k] < s.flowThreshold) {
      b.flowExtent = std::max(0.0, xi[k]);
    } else {
      for (; k + 1 < n; ++k) {
        if (!std::isfinite(speed[k + 1]) || speed[k + 1] < s.flowThreshold) {
          b.flowExtent = std::isfinite(speed[k + 1]) ? crossing(xi, speed, k, k + 1, s.flowThreshold)
                                                     : xi[k];
          break;
        }
      }
    }
  }
  if (kmax == n) return b;
  b.peak = g[kmax];
  b.baseline = lo;
  // parabolic refinement of the peak through its two neighbours
  b.position = xi[kmax];
  if (kmax > i0 && kmax + 1 < i1 && std::isfinite(g[kmax - 1]) && std::isfinite(g[kmax + 1])) {
    const double den = g[kmax - 1] - 2.0 * g[kmax] + g[kmax + 1];
    if (den < 0.0) {
      const double t = std::clamp(0.5 * (g[kmax - 1] - g[kmax + 1]) / den, -0.5, 0.5);
      b.position += t * (t > 0 ? xi[kmax + 1] - xi[kmax] : xi[kmax] - xi[kmax - 1]);
    }
  }
  if (!(b.peak > b.baseline)) return b;
  // the half-maximum crossings: walk outward while the profile stays at or above half
  const double half = b.baseline + 0.5 * (b.peak - b.baseline);
  std::size_t l = kmax, r = kmax;
  while (l > i0 && std::isfinite(g[l - 1]) && g[l - 1] >= half) --l;
  while (r + 1 < i1 && std::isfinite(g[r + 1]) && g[r + 1] >= half) ++r;
  const bool closedL = l > i0 && std::isfinite(g[l - 1]);
  const bool closedR = r + 1 < i1 && std::isfinite(g[r + 1]);
  if (!closedL || !closedR) return b;
  b.left = crossing(xi, g, l - 1, l, half);
  b.right = crossing(xi, g, r, r + 1, half);
  b.fwhm = b.right - b.left;
  if (s.d50 > 0.0) b.fwhmD50 = b.fwhm / s.d50;
  b.found = true;
  if (phiLocal.size() == n) {
    double sum = 0.0;
    int m = 0;
    for (std::size_t k = l; k <= r; ++k)
      if (std::isfinite(phiLocal[k])) {
        sum += phiLocal[k];
        ++m;
      }
    if (m) b.phiBand = sum / m;
  }
  return b;
}

BandStats summarizeBands(const std::vector<BandSample>& s, double from, double to) {
  BandStats st;
  double p = 0, p2 = 0, w = 0, w2 = 0, ph = 0, fl = 0;
  int nph = 0, nfl = 0;
  for (const BandSample& b : s) {
    if (b.X < from || b.X > to) continue;
    ++st.samples;
    if (std::isfinite(b.band.flowExtent)) {
      fl += b.band.flowExtent;
      ++nfl;
    }
    if (!b.band.found) continue;
    ++st.found;
    p += b.band.position;
    p2 += b.band.position * b.band.position;
    w += b.band.fwhm;
    w2 += b.band.fwhm * b.band.fwhm;
    if (std::isfinite(b.band.phiBand)) {
      ph += b.band.phiBand;
      ++nph;
    }
  }
  if (st.found) {
    const double n = st.found;
    st.position = p / n;
    st.fwhm = w / n;
    st.positionStd = std::sqrt(std::max(0.0, p2 / n - st.position * st.position));
    st.fwhmStd = std::sqrt(std::max(0.0, w2 / n - st.fwhm * st.fwhm));
  }
  st.phiBand = nph ? ph / nph : 0.0;
  st.flowExtent = nfl ? fl / nfl : 0.0;
  return st;
}

PlateFrameAverage::PlateFrameAverage(double bin, double xiMin, double xiMax, int columns)
    : bin_(bin), cols_(columns) {
  kMin_ = int64_t(std::floor(xiMin / bin));
  const int64_t kMax = int64_t(std::ceil(xiMax / bin));
  const std::size_t nb = std::size_t(std::max<int64_t>(1, kMax - kMin_ + 1));
  sum_.assign(nb * cols_, 0.0);
  count_.assign(nb * cols_, 0);
}

void PlateFrameAverage::add(const std::vector<double>& xi,
                            const std::vector<const std::vector<double>*>& cols) {
  const std::size_t nb = bins();
  for (std::size_t k = 0; k < xi.size(); ++k) {
    const int64_t b = int64_t(std::lround(xi[k] / bin_)) - kMin_;
    if (b < 0 || std::size_t(b) >= nb) continue;
    for (int c = 0; c < cols_ && c < int(cols.size()); ++c) {
      const double v = (*cols[c])[k];
      if (!std::isfinite(v)) continue;
      sum_[std::size_t(b) * cols_ + c] += v;
      ++count_[std::size_t(b) * cols_ + c];
    }
  }
  ++profiles_;
}

double PlateFrameAverage::mean(std::size_t b, int col) const {
  const int64_t n = count_[b * cols_ + col];
  return n ? sum_[b * cols_ + col] / double(n) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace dem
