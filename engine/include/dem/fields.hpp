#pragma once
// What a scene asks of the continuum-field probe (analysis/fields_probe.hpp): coarse-grained
// packing fraction, velocity and shear rate on a line and two sections that follow a tool
// (docs/fields.md). A plate drag's `fields:` section (dem/studies/plate_drag.hpp) is one.
#include <limits>
#include <string>

#include "dem/error.hpp"
#include "dem/math.hpp"

namespace dem {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

enum class CgKernel {
  Gaussian,  // exp(-r^2 / 2w^2), cut at 3w, shifted to 0 there and renormalised: w = std dev
  Lucy,      // (1 + 3s)(1 - s)^3, s = r/w: compact, C2, w = support radius (Weinhart: w = 2 std)
};

// What a scene asks of the probe. Lengths marked D50 are multiples of the median particle
// diameter (spec.d50, or measured at the first sample).
struct FieldSpec {
  double rate = 50.0;        // Hz of centreline samples, > 0 (X resolution V / rate)
  int sectionEvery = 10;     // samples between section frames; 0: the first frame only
  double spacing = 1.0;      // D50, grid spacing of the line and both sections
  CgKernel kernel = CgKernel::Gaussian;
  double width = 1.0;        // D50: Gaussian standard deviation, or Lucy support radius
  double phiRadius = 4.0;    // D50: R of phi_local (paper: 4)
  double d50 = 0.0;          // m; 0: the median diameter at the first sample
  std::string tool;          // the tool (plate) followed; empty: none (fixed sections, X = 0)
  double speed = 0.0;        // m/s, V of |v|/V; 0: |v| in m/s
  double startTime = 0.0;    // s: the first sample, which is the reference phi_local(0)
  double surface = kNaN;     // m, free-surface height; NaN: measured at the first sample
  double sectionY = kNaN;    // m, y of the vertical section and line; NaN: plate centre
  double sectionZ = kNaN;    // m, z of the horizontal section and line; NaN: mid plate depth
  Aabb region;               // grid extent; empty: the model's container, else the particles'
  double windowFrom = 0.0;   // m of X: the plate-frame average window [from, to];
  double windowTo = -1.0;    //   to < from: no average
  double bandFrom = 2.0;     // D50 of xi where the band search starts (skips the plate face)
  double flowThreshold = 0.1;  // |v|/V bounding the flow region
};

// Checks a spec: an Error naming the bad field.
Status validateFieldSpec(const FieldSpec& spec);

}  // namespace dem
