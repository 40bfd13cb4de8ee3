#pragma once
// HLLC approximate Riemann solver for hydrodynamics: Toro, Spruce & Speares (1994), Shock Waves
// 4, 25; as written in Toro, "Riemann Solvers and Numerical Methods" (3rd ed.), Sec. 10.4:
// contact speed eq. 10.37, star states eq. 10.39, fluxes eq. 10.26 (sampled at x/t = 0).
// Wave speeds: Davis (1988) / Einfeldt bounds S_L = min(u_L - c_L, u_R - c_R),
// S_R = max(u_L + c_L, u_R + c_R) (Toro eq. 10.48), the same choice hlld.hpp makes, so that
// HLLD with B = 0 is this solver. The star pressure is written in the symmetric form of
// Miyoshi & Kusano (2005) eq. 41 with B = 0 (identical to Toro eq. 10.36 in exact arithmetic):
// it makes the solver exactly mirror-symmetric in floating point.
// Magnetic fields in the input are ignored.
#include "riemann/face_state.hpp"

namespace vpmhd::riemann {

inline RiemannFlux hllc(const FaceState& L, const FaceState& R, double gamma, FaceMotion m) {
  using detail::Cons;
  RiemannFlux out{};
  if (!detail::finite_positive(L) || !detail::finite_positive(R)) {
    detail::fail(out);
    return out;
  }
  // Hydro-only copies: B is ignored, including in the fallback and the exact fluxes.
  FaceState l = L, r = R;
  for (int k = 0; k < 3; ++k) l.B[k] = r.B[k] = 0.0;
  const Cons uL = detail::conserved(l, gamma), uR = detail::conserved(r, gamma);
  const Cons fL = detail::physical(l, uL), fR = detail::physical(r, uR);

  const double cL = std::sqrt(gamma * l.P / l.rho), cR = std::sqrt(gamma * r.P / r.rho);
  const double sL = std::min(l.v[0] - cL, r.v[0] - cR);
  const double sR = std::max(l.v[0] + cL, r.v[0] + cR);

  // Mass fluxes through the outer waves in their frames; dL < 0 < dR for bounding speeds.
  const double dL = l.rho * (sL - l.v[0]);
  const double dR = r.rho * (sR - r.v[0]);
  const double den = dR - dL;
  const double sM = ((dR * r.v[0] - dL * l.v[0]) + (l.P - r.P)) / den;
  const double pS = ((dR * l.P - dL * r.P) + (dL * dR) * (r.v[0] - l.v[0])) / den;

  // Star states (Toro eq. 10.39, energy in the p* form of M&K eq. 48 with B = 0).
  using detail::RHO, detail::MX, detail::EN, detail::BX, detail::NCONS;
  const double eL = sL - sM, eR = sR - sM;
  Cons aL{}, aR{};
  aL.q[RHO] = dL / eL;
  aR.q[RHO] = dR / eR;
  aL.q[MX] = aL.q[RHO] * sM;
  aR.q[MX] = aR.q[RHO] * sM;
  for (int k = 1; k < 3; ++k) {
    aL.q[MX + k] = aL.q[RHO] * l.v[k];
    aR.q[MX + k] = aR.q[RHO] * r.v[k];
  }
  aL.q[EN] = ((sL - l.v[0]) * uL.q[EN] - l.P * l.v[0] + pS * sM) / eL;
  aR.q[EN] = ((sR - r.v[0]) * uR.q[EN] - r.P * r.v[0] + pS * sM) / eR;

  // Admissible: bounding wave ordering, positive star density and (face and thermodynamic)
  // pressures; otherwise HLL, whose single state is positive for these speeds.
  const bool admissible = den > 0.0 && sL < sM && sM < sR && aL.q[RHO] > 0.0 && aR.q[RHO] > 0.0 && pS > 0.0 &&
                          detail::gas_pressure(aL, gamma) > 0.0 && detail::gas_pressure(aR, gamma) > 0.0 &&
                          detail::finite(aL) && detail::finite(aR) && std::isfinite(sM) && std::isfinite(pS);
  if (!admissible) return detail::hll(uL, uR, fL, fR, sL, sR, m);

  out.S_M = sM;
  out.smax = std::max(std::fabs(sL), std::fabs(sR));
  out.hll_fallback = false;
  out.ok = true;
  if (m == FaceMotion::Lagrangian) {
    // F(U*) - S_M U* at the contact: only the pressure and its work survive.
    out.mass = 0.0;
    out.mom[0] = pS;
    out.mom[1] = out.mom[2] = 0.0;
    out.energy = pS * sM;
    out.B[0] = out.B[1] = out.B[2] = 0.0;
    return out;
  }
  if (sL >= 0.0) {
    detail::set_flux(out, fL);
  } else if (sR <= 0.0) {
    detail::set_flux(out, fR);
  } else {
    auto side_flux = [&](bool left) {
      const Cons& u = left ? uL : uR;
      const Cons& a = left ? aL : aR;
      const Cons& f = left ? fL : fR;
      const double s = left ? sL : sR;
      Cons g;
      for (int k = 0; k < NCONS; ++k) g.q[k] = f.q[k] + s * (a.q[k] - u.q[k]);
      return g;
    };
    detail::set_flux(out, sM != 0.0 ? side_flux(sM > 0.0) : detail::mean(side_flux(true), side_flux(false)));
  }
  out.B[0] = out.B[1] = out.B[2] = 0.0;
  return out;
}

}  // namespace vpmhd::riemann
