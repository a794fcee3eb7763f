#pragma once
// Continuum fields from particle data, for the plate-drag analysis of Kobayakawa et al.
// (2018) §4 (Figs. 7-14): coarse-grained velocity u and volume fraction (Goldhirsch, Granular
// Matter 12, 239, 2010; Weinhart et al., Granular Matter 14, 289, 2012), the maximal shear
// strain rate gamma_dot of Eqs. 11-14, and the local volume fraction phi_local in a sphere of
// radius R (the paper: R = 4 D50) counting the exact volume of each particle cut by the
// sphere (sphere-sphere lens). See docs/fields.md.
//
// Coarse graining. With a normalised kernel W (1/m^3) of width w:
//   phi(r) = sum_i V_i W(r - r_i),  rho(r) = sum_i m_i W(r - r_i),
//   u(r) = sum_i m_i v_i W(r - r_i) / rho(r)   (momentum density over mass density),
//   grad u(r) = sum_i m_i (v_i - u(r)) (x) grad W(r - r_i) / rho(r),
// the last being the exact derivative of the u above (the analytic kernel gradient). It is
// used instead of finite differences of u on the grid because (1) it needs no neighbouring
// grid points, so the horizontal section z = const gets d/dz (Eqs. 12-14) without extra
// planes, (2) it does not depend on the grid spacing, and (3) it is the derivative of the
// same smooth field that is plotted, with no truncation error of its own.
//
// Everything here is a pure function of a ParticleState snapshot: it runs for tests and
// offline on saved states as well as in the FieldProbe effect (fields_probe.hpp). Results do
// not depend on the particles' slot order or on the OpenMP thread count (each point sums its
// particles on one thread, in a fixed order: cell by cell, id order within a cell).
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "dem/error.hpp"
#include "dem/fields.hpp"
#include "dem/math.hpp"
#include "dem/particle_state.hpp"

namespace dem {

struct CgParams {
  CgKernel kernel = CgKernel::Gaussian;
  double width = 0.0;      // m, w above; > 0
  double phiRadius = 0.0;  // m, R of phi_local; 0: phi_local is not computed (NaN)
  // u and gamma_dot are NaN where the coarse-grained phi is below this (no material to
  // speak of: above the free surface, inside the plate)
  double minPhi = 0.05;
};

// Kernel value W(r), 1/m^3, integrating to 1 over space; 0 at and beyond cgKernelCutoff.
double cgKernel(CgKernel k, double width, double r);
// dW/dr divided by r (1/m^5), so that grad W(d) = cgKernelGradOverR(r) * d.
double cgKernelGradOverR(CgKernel k, double width, double r);
// Support radius: 3w (Gaussian) or w (Lucy), m.
double cgKernelCutoff(CgKernel k, double width);

// Volume (m^3) common to a sphere of radius R and one of radius r whose centres are d apart:
// the whole smaller sphere when one holds the other, the lens
//   pi (R + r - d)^2 (d^2 + 2d(R + r) - 3(R - r)^2) / (12 d)
// when they cut, 0 when apart.
double sphereIntersectionVolume(double R, double r, double d);

// The maximal shear strain rate of Eq. 11 from the x-z components of grad u
// (g(a, b) = du_a/dx_b): sqrt(((e_xx - e_zz)/2)^2 + e_xz^2), e_xx = du_x/dx (12),
// e_zz = du_z/dz (13), e_xz = (du_x/dz + du_z/dx)/2 (14). 1/s. Zero for any rigid motion.
double maxShearRateXZ(const Mat3& g);

// All fields at one point.
struct PointFields {
  double phi = 0.0;                   // coarse-grained volume fraction
  Vec3 u = Vec3::Constant(kNaN);      // m/s (NaN where phi < minPhi)
  Mat3 gradU = Mat3::Constant(kNaN);  // 1/s, gradU(a, b) = du_a/dx_b
  double gammaDot = kNaN;             // 1/s, Eq. 11
  double phiLocal = kNaN;             // phi_local in the sphere of radius phiRadius
};

// The particles that can reach a region, copied once (sorted by id, binned in cells), so
// that any number of points inside the region are evaluated at O(neighbours) each. Holds
// no reference to the ParticleState.
class FieldSampler {
 public:
  // region: a box holding every point that will be asked (points outside it miss
  // particles). prm.width must be > 0.
  FieldSampler(const ParticleState& p, const Aabb& region, const CgParams& prm);

  PointFields evaluate(const Vec3& point) const;
  // In parallel over points (OpenMP); the same as evaluate() point by point.
  std::vector<PointFields> evaluate(const std::vector<Vec3>& points) const;

  std::size_t particles() const { return x_.size(); }
  const CgParams& params() const { return prm_; }

 private:
  CgParams prm_;
  double kernelCut_ = 0.0, phiCut_ = 0.0, cell_ = 0.0;
  int reachK_ = 0, reachPhi_ = 0;  // cells to search each side
  Vec3 origin_ = Vec3::Zero();
  int n_[3] = {0, 0, 0};
  std::vector<int32_t> cellStart_;  // CSR: particles of each cell, in id order
  std::vector<double> x_, y_, z_, vx_, vy_, vz_, mass_, volume_, radius_;
};

// A plane section: a regular grid of points in the vertical plane y = level (axes x, z) or
// the horizontal plane z = level (axes x, y). Points sit at the centres of cells of size
// about `spacing` covering [lo, hi] of the two in-plane axes; the first axis runs fastest.
struct SectionSpec {
  enum class Plane { XZ, XY };
  Plane plane = Plane::XZ;
  double level = 0.0;            // m: y (XZ) or z (XY)
  double lo[2] = {0.0, 0.0};     // m: (x, z) or (x, y)
  double hi[2] = {0.0, 0.0};
  double spacing = 0.0;          // m, > 0

  // Points along each axis and the exact spacing along it.
  int count(int axis) const;
  double step(int axis) const;
  Vec3 point(int i, int j) const;
  std::vector<Vec3> points() const;
  // The box holding the points.
  Aabb bounds() const;
};

// The fields on a section, one value per point, first in-plane axis fastest.
struct SectionFields {
  SectionSpec spec;
  int n[2] = {0, 0};
  std::vector<double> ux, uy, uz, phi, gammaDot, phiLocal;
  std::size_t size() const { return phi.size(); }
};
SectionFields computeSection(const ParticleState& p, const SectionSpec& spec,
                             const CgParams& prm);
// The same from a sampler whose region holds spec.bounds().
SectionFields computeSection(const FieldSampler& s, const SectionSpec& spec);

// The median particle diameter (D50, number-based as in the paper), m; 0 with no particles.
double medianDiameter(const ParticleState& p);

// --- output ------------------------------------------------------------------------------

// Extra per-point data written with a section: Delta_phi = phi_local - phi_local(0) (empty:
// not written) and a 0/1 mask of points inside the tool (empty: not written).
struct SectionExtras {
  std::vector<double> deltaPhi;
  std::vector<uint8_t> insideTool;
  double speedScale = 1.0;  // V: speed_over_V = |u| / speedScale
};

// VTK XML ImageData (.vti) of a section for ParaView: a 2-D image (extent 1 in the plane's
// normal direction), point data velocity (3), speed_over_V, phi_cg, gamma_dot, phi_local,
// and the extras; Float64, appended raw.
std::string sectionVti(const SectionFields& f, const SectionExtras& extras);
// CSV of a section: columns x_m, z_m (or y_m), ux, uy, uz (m/s), speed_over_V, phi_cg,
// gamma_dot_per_s, phi_local[, delta_phi][, inside_tool]; "nan" where undefined.
std::string sectionCsv(const SectionFields& f, const SectionExtras& extras);

}  // namespace dem
