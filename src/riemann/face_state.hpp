#pragma once
// Shared types and exact-flux helpers of the face Riemann solvers (hllc.hpp, hlld.hpp).
// Ideal MHD in Heaviside-Lorentz units (magnetic pressure B^2/2), as in the paper's Eq. 1;
// fast magnetosonic speed of the paper's Eq. 17 (the + root); HLL flux of Harten, Lax &
// van Leer (1983) as written in Toro, "Riemann Solvers and Numerical Methods", eq. 10.21.
//
// Everything here is in the FACE FRAME: index 0 is along the face normal, 1 and 2 tangential.
// Called in the innermost pair loop, so all of it is inline, allocation- and exception-free.
#include <algorithm>
#include <cmath>

namespace vpmhd::riemann {

// Primitive state on one side of the face. For HLLD the caller passes the same B[0] on both
// sides (the normal field is single-valued on a face: div B = 0).
struct FaceState {
  double rho, P;
  double v[3];
  double B[3];
};

// Eulerian: the face is at rest in this frame, the fan is sampled at x/t = 0.
// Lagrangian (MFM, Hopkins 2015 Sec. 2.4): the face moves with the contact speed S_M, so the
// mass flux vanishes identically and only p dV work and the magnetic stresses remain.
enum class FaceMotion { Eulerian, Lagrangian };

struct RiemannFlux {
  // Flux per unit area in the face frame; energy is the TOTAL energy density flux,
  // E = rho u + rho v^2/2 + B^2/2. B[0] is always 0: the normal field is continuous across the
  // face and is not changed by the face flux (in Lagrangian mode the face frame's -w Bn term is
  // left to the caller, which knows the face velocity).
  double mass, mom[3], energy, B[3];
  double S_M;         // contact (entropy-wave) speed; in Lagrangian mode the face moves with it
  double smax;        // max |wave speed| of the fan (time steps, Dedner cleaning speed)
  bool hll_fallback;  // the HLLC/HLLD intermediate states were not admissible; HLL was used
  bool ok;            // false if even HLL failed (non-positive or non-finite input states)
};

namespace detail {

// Conserved variables in the face frame, (rho, rho v, E, B), as one array so that the
// wave-jump formulas can loop over components.
enum : int { RHO = 0, MX = 1, EN = 4, BX = 5, NCONS = 8 };
struct Cons {
  double q[NCONS];
};

inline double total_pressure(const FaceState& s) {
  return s.P + 0.5 * (s.B[0] * s.B[0] + s.B[1] * s.B[1] + s.B[2] * s.B[2]);
}

inline Cons conserved(const FaceState& s, double gamma) {
  Cons u;
  u.q[RHO] = s.rho;
  for (int k = 0; k < 3; ++k) {
    u.q[MX + k] = s.rho * s.v[k];
    u.q[BX + k] = s.B[k];
  }
  const double v2 = s.v[0] * s.v[0] + s.v[1] * s.v[1] + s.v[2] * s.v[2];
  const double b2 = s.B[0] * s.B[0] + s.B[1] * s.B[1] + s.B[2] * s.B[2];
  u.q[EN] = s.P / (gamma - 1.0) + 0.5 * s.rho * v2 + 0.5 * b2;
  return u;
}

// Gas pressure implied by a conserved state; the admissibility test of the star states uses it
// because HLLC/HLLD star energies come from the jump conditions, not from the equation of state.
inline double gas_pressure(const Cons& u, double gamma) {
  double m2 = 0.0, b2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    m2 += u.q[MX + k] * u.q[MX + k];
    b2 += u.q[BX + k] * u.q[BX + k];
  }
  return (gamma - 1.0) * (u.q[EN] - 0.5 * m2 / u.q[RHO] - 0.5 * b2);
}

// The flux of a contact at rest in the face (S_M = 0), where the star fluxes of the two sides
// agree but for rounding: their mean, since taking one would make the face prefer a side. A
// problem and its mirror image (L and R swapped and reflected) then get fluxes of opposite sign
// bit for bit, and a mirror-symmetric pair exchanges exactly no mass.
inline Cons mean(const Cons& a, const Cons& b) {
  Cons m;
  for (int k = 0; k < NCONS; ++k) m.q[k] = 0.5 * (a.q[k] + b.q[k]);
  return m;
}

inline void set_flux(RiemannFlux& out, const Cons& f) {
  out.mass = f.q[RHO];
  out.energy = f.q[EN];
  for (int k = 0; k < 3; ++k) {
    out.mom[k] = f.q[MX + k];
    out.B[k] = f.q[BX + k];
  }
}

inline Cons physical(const FaceState& s, const Cons& u) {
  const double un = s.v[0], bn = s.B[0];
  const double pt = total_pressure(s);
  const double vb = s.v[0] * s.B[0] + s.v[1] * s.B[1] + s.v[2] * s.B[2];
  Cons f;
  f.q[RHO] = u.q[RHO] * un;
  f.q[MX] = u.q[MX] * un + pt - bn * bn;
  f.q[MX + 1] = u.q[MX + 1] * un - bn * s.B[1];
  f.q[MX + 2] = u.q[MX + 2] * un - bn * s.B[2];
  f.q[EN] = (u.q[EN] + pt) * un - bn * vb;
  f.q[BX] = 0.0;
  f.q[BX + 1] = s.B[1] * un - bn * s.v[1];
  f.q[BX + 2] = s.B[2] * un - bn * s.v[2];
  return f;
}

inline bool finite_positive(const FaceState& s) {
  bool fin = std::isfinite(s.rho) && std::isfinite(s.P);
  for (int k = 0; k < 3; ++k) fin = fin && std::isfinite(s.v[k]) && std::isfinite(s.B[k]);
  return fin && s.rho > 0.0 && s.P >= 0.0;
}

inline bool finite(const Cons& u) {
  bool fin = true;
  for (int k = 0; k < NCONS; ++k) fin = fin && std::isfinite(u.q[k]);
  return fin;
}

inline void fail(RiemannFlux& out) {
  out = RiemannFlux{};
  out.ok = false;
  out.hll_fallback = true;
}

// HLL with the caller's wave speeds. The fallback of both solvers: positivity preserving for
// speeds that bound the fan (Einfeldt et al. 1991, JCP 92, 273).
inline RiemannFlux hll(const Cons& uL, const Cons& uR, const Cons& fL, const Cons& fR, double sL, double sR,
                       FaceMotion motion) {
  RiemannFlux out{};
  if (!(sR > sL)) {
    fail(out);
    return out;
  }
  out.smax = std::max(std::fabs(sL), std::fabs(sR));
  out.hll_fallback = true;
  out.ok = true;
  const double inv = 1.0 / (sR - sL);
  Cons us, fs;
  for (int k = 0; k < NCONS; ++k) {
    us.q[k] = (sR * uR.q[k] - sL * uL.q[k] - (fR.q[k] - fL.q[k])) * inv;
    fs.q[k] = (sR * fL.q[k] - sL * fR.q[k] + sL * sR * (uR.q[k] - uL.q[k])) * inv;
  }
  if (!finite(fs) || !(us.q[RHO] > 0.0)) {
    fail(out);
    return out;
  }
  const double w = us.q[MX] / us.q[RHO];
  out.S_M = w;
  if (motion == FaceMotion::Eulerian) {
    set_flux(out, sL >= 0.0 ? fL : (sR <= 0.0 ? fR : fs));
  } else {
    // The HLL state has no contact, so its own velocity stands in for the face speed.
    for (int k = 0; k < NCONS; ++k) fs.q[k] -= w * us.q[k];
    set_flux(out, fs);
    out.mass = 0.0;
  }
  out.B[0] = 0.0;
  return out;
}

}  // namespace detail

// Fast magnetosonic speed along the normal (index 0): the + root of the paper's Eq. 17.
inline double fast_speed(double rho, double P, double gamma, const double B[3]) {
  const double irho = 1.0 / rho;
  const double a2 = gamma * P * irho;
  const double b2 = (B[0] * B[0] + B[1] * B[1] + B[2] * B[2]) * irho;
  const double bn2 = B[0] * B[0] * irho;
  const double s = a2 + b2;
  // Written as the sum of squares so that it stays >= 0 under rounding when a ~ b_n.
  const double d = std::sqrt(std::max(0.0, (a2 - b2) * (a2 - b2) + 4.0 * a2 * (b2 - bn2)));
  return std::sqrt(0.5 * (s + d));
}

// Exact ideal-MHD flux F(U) along the normal. S_M is set to the flow speed, smax to |u| + c_f.
inline void physical_flux(const FaceState& s, double gamma, RiemannFlux& out) {
  const detail::Cons u = detail::conserved(s, gamma);
  detail::set_flux(out, detail::physical(s, u));
  out.S_M = s.v[0];
  out.smax = std::fabs(s.v[0]) + fast_speed(s.rho, s.P, gamma, s.B);
  out.hll_fallback = false;
  out.ok = detail::finite_positive(s);
}

}  // namespace vpmhd::riemann
