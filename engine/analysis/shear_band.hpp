#pragma once
// Shear-band measures of Kobayakawa et al. (2018) §5 (Figs. 9-14), from profiles along the
// centreline at mid plate depth, in the plate frame xi = x - x_front (m; x_front is the
// plate's leading face, so xi = x - X with x measured from the face's start): the position
// of the gamma_dot peak, its full width at half maximum (m and D50), the mean phi_local
// inside the band, and the extent of the flow region (where |v|/V stays above a threshold).
// Pure functions of profiles; the FieldProbe (fields_probe.hpp) calls them per sample and on
// the window-averaged profile.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace dem {

struct BandSearch {
  double from = 0.0;  // m of xi: the search starts here (skips the layer on the plate face)
  double to = std::numeric_limits<double>::infinity();  // m of xi
  double d50 = 0.0;   // m: widths are also given in D50 when > 0
  double flowThreshold = 0.1;  // |v|/V: the flow region is where the speed is at least this
};

struct ShearBand {
  // A peak whose half-maximum crossings both lie inside the search range (a profile that
  // only falls away from the plate, as in the paper's loose bed, has none).
  bool found = false;
  double position = std::numeric_limits<double>::quiet_NaN();  // m, xi of the peak (parabola
                                                               // through the top 3 samples)
  double peak = std::numeric_limits<double>::quiet_NaN();      // 1/s
  // 1/s: the smallest gamma_dot in the range; half maximum = baseline + (peak - baseline)/2
  double baseline = std::numeric_limits<double>::quiet_NaN();
  double left = std::numeric_limits<double>::quiet_NaN();   // m, half-maximum crossings
  double right = std::numeric_limits<double>::quiet_NaN();  // (linear interpolation)
  double fwhm = std::numeric_limits<double>::quiet_NaN();   // m, right - left
  double fwhmD50 = std::numeric_limits<double>::quiet_NaN();
  double phiBand = std::numeric_limits<double>::quiet_NaN();  // mean phi_local in [left, right]
  // m of xi: where |v|/V first falls below the threshold going forward from the plate face
  // (NaN: it never does inside the profile, or there is no speed profile)
  double flowExtent = std::numeric_limits<double>::quiet_NaN();
};

// xi increasing (m); gammaDot (1/s) of the same length; phiLocal and speedOverV either of
// the same length or empty. NaN samples are skipped for the peak and end a half-maximum walk.
ShearBand detectShearBand(const std::vector<double>& xi, const std::vector<double>& gammaDot,
                          const std::vector<double>& phiLocal,
                          const std::vector<double>& speedOverV, const BandSearch& search);

// One sample's band, with the time and plate displacement it belongs to.
struct BandSample {
  double t = 0.0, X = 0.0;  // s, m
  ShearBand band;
};

// Means and standard deviations over the samples with X in [from, to] (those with a band
// found for the band measures; all for the flow extent).
struct BandStats {
  int samples = 0, found = 0;
  double position = 0.0, positionStd = 0.0;  // m
  double fwhm = 0.0, fwhmStd = 0.0;          // m
  double phiBand = 0.0;
  double flowExtent = 0.0;                   // m (over samples where it is finite)
};
BandStats summarizeBands(const std::vector<BandSample>& s, double from, double to);

// Profiles averaged in the plate frame (the paper's Fig. 14: Delta_phi against x - X
// averaged over X = 260-360 mm): columns of values binned by xi on bins of `bin` m centred
// on k * bin, NaN values skipped.
class PlateFrameAverage {
 public:
  PlateFrameAverage() = default;
  PlateFrameAverage(double bin, double xiMin, double xiMax, int columns);
  // xi and each column of one profile (columns.size() == columns()).
  void add(const std::vector<double>& xi, const std::vector<const std::vector<double>*>& cols);
  int columns() const { return cols_; }
  std::size_t bins() const { return count_.size() / std::max(1, cols_); }
  double xi(std::size_t b) const { return (kMin_ + double(b)) * bin_; }
  // mean of a column in a bin (NaN when empty), and the samples it holds
  double mean(std::size_t b, int col) const;
  int64_t count(std::size_t b, int col) const { return count_[b * cols_ + col]; }
  int profiles() const { return profiles_; }
  // raw sums, for checkpoints
  std::vector<double>& sums() { return sum_; }
  std::vector<int64_t>& counts() { return count_; }
  int& profileCount() { return profiles_; }
  const std::vector<double>& sums() const { return sum_; }
  const std::vector<int64_t>& counts() const { return count_; }

 private:
  double bin_ = 0.0;
  int64_t kMin_ = 0;
  int cols_ = 0;
  int profiles_ = 0;
  std::vector<double> sum_;
  std::vector<int64_t> count_;
};

}  // namespace dem
