#pragma once
// The contact law of Kobayakawa et al. (2018) §1, for one contact, shared by particle-particle,
// particle-wall and particle-tool contacts so that all three obey exactly the same law.
//
// Conventions (paper §1): n points from the other body to particle i; overlap > 0 when the
// bodies touch; v is the velocity of i's contact point relative to the other body's;
// dw = w_i - w_j. The lever arm of i is its radius (|R_ij| = r_i, Eq. 6).
// Damping (Eqs. 9-10) uses the reduced mass m_i m_j / (m_i + m_j) for a particle pair and
// m_i for a wall or tool contact: that is the mass of the two-body oscillator whose
// restitution must equal e.
#include <cmath>

#include "dem/material.hpp"

namespace dem {

// Flat, read-only view of a pair table (MaterialTable) for the kernels: row (a, b) is
// rows[a * nMaterials + b].
struct PairTableView {
  const PairParams* rows = nullptr;
  int nMaterials = 0;
};
inline PairTableView viewOf(const MaterialTable& t) { return {&t.pair(0, 0), int(t.size())}; }

struct ContactGeometry {
  double nx, ny, nz;     // unit normal, from the other body to i
  double overlap;        // m, > 0
  double vx, vy, vz;     // relative velocity at the contact, m/s
  double dwx, dwy, dwz;  // relative angular velocity w_i - w_j, rad/s (rolling only)
  double sqrtMass;       // sqrt of the damping mass, sqrt(kg)
  double rollRadius;     // r_i r_j / (r_i + r_j) for pairs, r_i for walls and tools
};

// What the law returns: the force on i (normal + tangential), and the two torque
// directions per unit lever arm, ut = -n x F_t and ur = -n x F_r, from which
// T_i = r_i (ut + ur) and, for a particle partner, T_j = r_j (ut - ur) (Eq. 6).
struct ContactForce {
  double fx, fy, fz;
  double utx, uty, utz;
  double urx, ury, urz;
};

namespace detail {

// The law is written branch-free: each "if" of the model is a select between values that
// are both computed, with the same operations as the branch they stand for, so results are
// those of the branching form bit for bit, and a loop over many contacts vectorises (an
// unselected value may be inf or NaN; it is never used).

// Rotates an accumulated displacement into the current tangent plane, keeping its length,
// so the history follows the pair as it rotates (the spring neither grows nor shrinks).
// A zero spring stays as it is; a spring along n (no tangential part) is only projected.
[[gnu::always_inline]] inline void rotateIntoPlane(double& hx, double& hy, double& hz, double nx, double ny,
                            double nz) {
  const double h2 = hx * hx + hy * hy + hz * hz;
  const double hn = hx * nx + hy * ny + hz * nz;
  const double px = hx - hn * nx, py = hy - hn * ny, pz = hz - hn * nz;
  const double p2 = px * px + py * py + pz * pz;
  const double s = std::sqrt(h2 / p2);
  const bool keep = h2 == 0.0, scale = p2 > 0.0;
  hx = keep ? hx : (scale ? px * s : px);
  hy = keep ? hy : (scale ? py * s : py);
  hz = keep ? hz : (scale ? pz * s : pz);
}

// A spring-dashpot-slider in the tangent plane, shared by Eqs. (3)-(4) and (7)-(8):
// F = -k h - eta u; if |F| > mu |F_n| then F = -mu |F_n| u/|u| (Eq. 4: opposite to the
// sliding velocity; at rest but over the limit, along the spring's force) and the spring is
// set back to the value consistent with the slip, h = -(F + eta u)/k.
// (Deferring the slip to a second, scalar pass does not pay: in a bed at rest many rolling
// springs sit at their limit, so the limit is evaluated in every lane.)
[[gnu::always_inline]] inline void springDashpotSlider(double& hx, double& hy, double& hz,
                                                       double ux, double uy, double uz,
                                                       double k, double eta, double limit,
                                                       double dt, double& Fx, double& Fy,
                                                       double& Fz) {
  hx += ux * dt;
  hy += uy * dt;
  hz += uz * dt;
  const double ex = -k * hx - eta * ux, ey = -k * hy - eta * uy, ez = -k * hz - eta * uz;
  const double F2 = ex * ex + ey * ey + ez * ez;
  const double u2 = ux * ux + uy * uy + uz * uz;
  const bool slip = F2 > limit * limit, moving = u2 > 0.0;
  const double su = -limit / std::sqrt(u2);  // along -u
  const double sf = limit / std::sqrt(F2);   // along the spring force
  const double sx = moving ? su * ux : ex * sf;
  const double sy = moving ? su * uy : ey * sf;
  const double sz = moving ? su * uz : ez * sf;
  const double ik = 1.0 / k;
  Fx = slip ? sx : ex;
  Fy = slip ? sy : ey;
  Fz = slip ? sz : ez;
  hx = slip ? -(sx + eta * ux) * ik : hx;
  hy = slip ? -(sy + eta * uy) * ik : hy;
  hz = slip ? -(sz + eta * uz) * ik : hz;
}

}  // namespace detail

// One contact. ht/hr are the tangential and rolling histories (3 doubles each), read and
// updated in place; they are ignored (may be null) when the sub-model is compiled out.
// Always inlined: a loop over contacts vectorises only with the law inside it.
template <bool kFriction, bool kRolling>
[[gnu::always_inline]] inline ContactForce contactLaw(const PairParams& pp, double dt,
                                                      const ContactGeometry& g, double* ht,
                                                      double* hr) {
  ContactForce out{};
  const double nx = g.nx, ny = g.ny, nz = g.nz;
  // normal spring-dashpot, Eq. (2): F_n = -k_n delta_n - eta_n v_n, delta_n = -overlap n
  const double vn = g.vx * nx + g.vy * ny + g.vz * nz;
  const double etaN = pp.dampN * g.sqrtMass;  // Eq. (9)
  const double fn = pp.kn * g.overlap - etaN * vn;               // along n
  out.fx = fn * nx;
  out.fy = fn * ny;
  out.fz = fn * nz;
  const double fnAbs = std::fabs(fn);

  if constexpr (kFriction || kRolling) {
    const double etaT = pp.dampT * g.sqrtMass;  // Eq. (10), eta_r = eta_t
    if constexpr (kFriction) {
      // tangential spring-dashpot with history, Eq. (3), and Coulomb slider, Eq. (4)
      const double vtx = g.vx - vn * nx, vty = g.vy - vn * ny, vtz = g.vz - vn * nz;
      detail::rotateIntoPlane(ht[0], ht[1], ht[2], nx, ny, nz);
      double Ftx, Fty, Ftz;
      detail::springDashpotSlider(ht[0], ht[1], ht[2], vtx, vty, vtz, pp.kt, etaT,
                                  pp.muS * fnAbs, dt, Ftx, Fty, Ftz);
      out.fx += Ftx;
      out.fy += Fty;
      out.fz += Ftz;
      // ut = -n x F_t
      out.utx = -(ny * Ftz - nz * Fty);
      out.uty = -(nz * Ftx - nx * Ftz);
      out.utz = -(nx * Fty - ny * Ftx);
    }
    if constexpr (kRolling) {
      // Iwashita-Oda rolling resistance, Eqs. (7)-(8), with k_r = k_t and eta_r = eta_t.
      // Rolling velocity v_r = r_roll (n x dw): the contact-point velocity that relative
      // rotation alone would produce, with the reduced radius (objective for unequal sizes).
      const double a = g.rollRadius;
      const double vrx = a * (ny * g.dwz - nz * g.dwy);
      const double vry = a * (nz * g.dwx - nx * g.dwz);
      const double vrz = a * (nx * g.dwy - ny * g.dwx);
      detail::rotateIntoPlane(hr[0], hr[1], hr[2], nx, ny, nz);
      double Frx, Fry, Frz;
      detail::springDashpotSlider(hr[0], hr[1], hr[2], vrx, vry, vrz, pp.kt, etaT,
                                  pp.muR * fnAbs, dt, Frx, Fry, Frz);
      // F_r makes no net force, only the torque R_ij x F_r (Eq. 6); ur = -n x F_r
      out.urx = -(ny * Frz - nz * Fry);
      out.ury = -(nz * Frx - nx * Frz);
      out.urz = -(nx * Fry - ny * Frx);
    }
  }
  return out;
}

}  // namespace dem
