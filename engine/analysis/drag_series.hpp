#pragma once
// The plate-drag measurements of Kobayakawa et al. (2018) §4, as pure functions of recorded
// series, so that the CLI, sweeps and tests compute them the same way.
#include <vector>

namespace dem {

// One averaged sample of the drag series: time, plate displacement X, force components.
struct DragSample {
  double t = 0.0;   // s, mean time of the window's steps
  double X = 0.0;   // m, mean plate displacement over the window
  double fx = 0.0, fy = 0.0, fz = 0.0;  // N, mean force on the plate over the window
};

// Averages per-step (t, X, F) into windows of 1/rate seconds (the paper: 200 Hz). The mean
// force of a window is the time-average of the per-step forces it holds (impulse / time).
class DragAverager {
 public:
  explicit DragAverager(double rate) : window_(1.0 / rate) {}
  void add(double t, double dt, double X, double fx, double fy, double fz);
  const std::vector<DragSample>& samples() const { return samples_; }
  std::vector<DragSample>& samples() { return samples_; }
  double window() const { return window_; }
  // State of the window in progress, for checkpoints.
  struct Partial {
    double t0 = 0, tw = 0, ts = 0, xw = 0, fx = 0, fy = 0, fz = 0;
    bool open = false;
  };
  Partial& partial() { return cur_; }

 private:
  double window_;
  Partial cur_;
  std::vector<DragSample> samples_;
};

struct DragSummary {
  double meanDrag = 0.0;   // <F_D> over the steady window, N
  double sigmaDrag = 0.0;  // standard deviation over the same window, N
  double sigmaOverMean = 0.0;
  double fmax = 0.0;       // max F_D over X in [0, yieldX], N
  double f10 = 0.0;        // F_D at X = yieldX (linear interpolation), N
  double fmaxOverF10 = 0.0;
  double steadyFrom = 0.0, steadyTo = 0.0;  // m
  int steadySamples = 0;
};

// <F_D> and sigma_F over X in [steadyFrom, steadyTo]; F_max over X in [0, yieldX] and F_D at
// yieldX (the paper: 260-360 mm and 10 mm). Drag is the x component.
DragSummary summarizeDrag(const std::vector<DragSample>& s, double steadyFrom, double steadyTo,
                          double yieldX);

// Least-squares line y = a + b x with standard errors (for phi_c and the slopes of Figs. 3, 5).
struct LineFit {
  double a = 0.0, b = 0.0;      // intercept, slope
  double sa = 0.0, sb = 0.0;    // standard errors
  double cov = 0.0;             // covariance of a and b
  double zero = 0.0;            // x where the line crosses zero, -a/b
  double sZero = 0.0;           // its standard error by error propagation
  int n = 0;
};
LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y);

// The bulk volume fraction after the drag from the surface change behind the plate (paper §4).
// The swept cross-section, of area A (plate width x tip depth below the initial surface),
// holds the same particle volume before and after, and its bulk volume changes by dA (the
// mean surface change times the width it was measured over): phi_f (A + dA) = phi_0 A.
// Negative dA: the surface fell, the material compacted.
double volumeFractionAfterDrag(double phi0, double sweptArea, double areaChange);

// The same balance without assuming the cross-section keeps its particles: their volume per
// unit length changes by particleAreaChange (counted from the particles, before and after),
// e.g. where the pile ahead of the plate carries swept material out of the section:
// phi_f (A + dA) = phi_0 A + dA_p. With dA_p = 0 it is volumeFractionAfterDrag. Whatever A
// is taken to be, phi_f - phi_0 has the sign of dA_p - phi_0 dA: compaction exactly when the
// section holds more particle volume than phi_0 would fill its new bulk volume with.
double volumeFractionAfterDragCounted(double phi0, double sweptArea, double areaChange,
                                      double particleAreaChange);

}  // namespace dem
