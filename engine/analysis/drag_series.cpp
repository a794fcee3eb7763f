#include "analysis/drag_series.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

void DragAverager::add(double t, double dt, double X, double fx, double fy, double fz) {
  if (!cur_.open) {
    cur_ = Partial{};
    cur_.t0 = t - dt;
    cur_.open = true;
  }
  // time-weighted sums: the window's mean force is its impulse over its duration
  cur_.tw += dt;
  cur_.ts += t * dt;
  cur_.xw += X * dt;
  cur_.fx += fx * dt;
  cur_.fy += fy * dt;
  cur_.fz += fz * dt;
  if (cur_.tw >= window_ * (1.0 - 1e-9)) {
    DragSample s;
    s.t = cur_.ts / cur_.tw;
    s.X = cur_.xw / cur_.tw;
    s.fx = cur_.fx / cur_.tw;
    s.fy = cur_.fy / cur_.tw;
    s.fz = cur_.fz / cur_.tw;
    samples_.push_back(s);
    cur_.open = false;
  }
}

DragSummary summarizeDrag(const std::vector<DragSample>& s, double from, double to,
                          double yieldX) {
  DragSummary out;
  out.steadyFrom = from;
  out.steadyTo = to;
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (const DragSample& d : s)
    if (d.X >= from && d.X <= to) {
      sum += d.fx;
      ++n;
    }
  if (n > 0) {
    out.meanDrag = sum / n;
    for (const DragSample& d : s)
      if (d.X >= from && d.X <= to) sum2 += (d.fx - out.meanDrag) * (d.fx - out.meanDrag);
    out.sigmaDrag = n > 1 ? std::sqrt(sum2 / (n - 1)) : 0.0;
    out.sigmaOverMean = out.meanDrag != 0.0 ? out.sigmaDrag / out.meanDrag : 0.0;
  }
  out.steadySamples = n;
  // initial yielding: the maximum up to yieldX, and the value at yieldX
  double fmax = -1e300;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s[k].X > yieldX) {
      if (k > 0) {
        const double t = (yieldX - s[k - 1].X) / (s[k].X - s[k - 1].X);
        out.f10 = s[k - 1].fx + t * (s[k].fx - s[k - 1].fx);
        fmax = std::max(fmax, out.f10);
      }
      break;
    }
    fmax = std::max(fmax, s[k].fx);
    out.f10 = s[k].fx;
  }
  out.fmax = fmax > -1e300 ? fmax : 0.0;
  out.fmaxOverF10 = out.f10 != 0.0 ? out.fmax / out.f10 : 0.0;
  return out;
}

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  const int n = int(std::min(x.size(), y.size()));
  f.n = n;
  if (n < 2) return f;
  double mx = 0, my = 0;
  for (int i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (int i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (sxx == 0.0) return f;
  f.b = sxy / sxx;
  f.a = my - f.b * mx;
  if (n > 2) {
    double rss = 0;
    for (int i = 0; i < n; ++i) rss += std::pow(y[i] - f.a - f.b * x[i], 2);
    const double s2 = rss / (n - 2);
    f.sb = std::sqrt(s2 / sxx);
    f.sa = std::sqrt(s2 * (1.0 / n + mx * mx / sxx));
    f.cov = -mx * s2 / sxx;
  }
  if (f.b != 0.0) {
    f.zero = -f.a / f.b;
    // x0 = -a/b: var = (var_a + x0^2 var_b + 2 x0 cov) / b^2
    const double v = (f.sa * f.sa + f.zero * f.zero * f.sb * f.sb + 2.0 * f.zero * f.cov) /
                     (f.b * f.b);
    f.sZero = std::sqrt(std::max(0.0, v));
  }
  return f;
}

double volumeFractionAfterDrag(double phi0, double sweptArea, double areaChange) {
  return phi0 * sweptArea / (sweptArea + areaChange);
}

double volumeFractionAfterDragCounted(double phi0, double sweptArea, double areaChange,
                                      double particleAreaChange) {
  return (phi0 * sweptArea + particleAreaChange) / (sweptArea + areaChange);
}

}  // namespace dem
