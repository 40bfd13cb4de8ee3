#pragma once
// HLLD approximate Riemann solver for ideal MHD: Miyoshi & Kusano (2005), JCP 208, 315
// ("M&K"); equation numbers below are theirs. Four intermediate states separated by the
// Alfven waves S_L*, S_R* (eq. 51) and the contact S_M (eq. 38), with the total pressure p_T*
// (eq. 41) constant across the fan.
//
// Outer wave speeds: the Davis-type bounds S_L = min(u_L - c_fL, u_R - c_fR),
// S_R = max(u_L + c_fL, u_R + c_fR) with the fast speed of the paper's Eq. 17, the choice of
// hllc.hpp, so that HLLD at B = 0 is exactly HLLC. They need not bound the Alfven waves of the
// star states (near the degenerate c_f = c_A, B_t -> 0, the star Alfven speed can exceed
// S_R); where S_L* < S_L or S_R* > S_R the solve is repeated with M&K's wider eq. 67,
// S_L = min(u_L,u_R) - max(c_fL,c_fR), S_R = max(u_L,u_R) + max(c_fL,c_fR), before HLL.
//
// Lagrangian mode (MFM): the face moves with S_M and the flux is F(U**) - S_M U** of the
// states next to the contact, whose tangential v and B are continuous (eqs. 59, 61).
//
// Fallback to HLL only where the intermediate states are not admissible: non-positive star
// density, non-positive gas pressure (p_T* - B*^2/2 or from the star energy), wave ordering
// S_L <= S_L* <= S_M <= S_R* <= S_R violated, or non-finite values.
#include "riemann/face_state.hpp"

namespace vpmhd::riemann {

namespace detail {

enum class Fan { ok, alfven_order, inadmissible };

// One HLLD solve with given outer speeds; fills out only when the fan is admissible.
inline Fan hlld_fan(const FaceState& L, const FaceState& R, const Cons& uL, const Cons& uR, const Cons& fL,
                    const Cons& fR, double gamma, FaceMotion m, double sL, double sR, RiemannFlux& out) {
  const double bn = 0.5 * (L.B[0] + R.B[0]);  // the caller passes equal values
  const double bn2 = bn * bn;
  const double ptL = total_pressure(L), ptR = total_pressure(R);

  // dL, dR: mass fluxes through the outer waves in their own frames (dL < 0 < dR). Grouped so
  // that the mirrored problem (x -> -x, L <-> R) gives bit-identical magnitudes.
  const double dL = L.rho * (sL - L.v[0]);
  const double dR = R.rho * (sR - R.v[0]);
  // Divisions are the solve's bottleneck (docs/performance.md, "Roofline"): each divisor is
  // inverted once and the star states' own velocities are kept rather than divided back out.
  const double den = dR - dL;
  const double iden = 1.0 / den;
  const double sM = ((dR * R.v[0] - dL * L.v[0]) + (ptL - ptR)) * iden;               // eq. 38
  const double ptS = ((dR * ptL - dL * ptR) + (dL * dR) * (R.v[0] - L.v[0])) * iden;  // eq. 41

  // Outer star states U*_L, U*_R (eqs. 43-48).
  Cons aL, aR;
  // v_t* and v*.B* of each star state, for the inner states and the admissibility test.
  struct StarV {
    double vt[2], vb;
  } wL, wR;
  auto star = [&](const FaceState& s, const Cons& u, double S, double d, double pt, Cons& a, StarV& w) {
    const double e = S - sM;
    const double ie = 1.0 / e;
    const double rhoS = d * ie;  // eq. 43
    // rho (S-u)(S-S_M) - Bn^2 vanishes where S* -> S (Bn != 0, B_t -> 0, c_f -> c_A): then the
    // tangential components pass the fast wave unchanged, the limit M&K describe below eq. 47.
    const double q = d * e - bn2;
    const double scale = d * (S - s.v[0]) + bn2;
    double vt[2], bt[2];
    if (std::fabs(q) > 1e-10 * scale) {
      const double iq = 1.0 / q;
      const double cv = bn * (sM - s.v[0]) * iq;        // eq. 44
      const double cb = (d * (S - s.v[0]) - bn2) * iq;  // eq. 45
      for (int k = 0; k < 2; ++k) {
        vt[k] = s.v[k + 1] - s.B[k + 1] * cv;
        bt[k] = s.B[k + 1] * cb;
      }
    } else {
      for (int k = 0; k < 2; ++k) {
        vt[k] = s.v[k + 1];
        bt[k] = s.B[k + 1];
      }
    }
    const double vb = s.v[0] * s.B[0] + s.v[1] * s.B[1] + s.v[2] * s.B[2];
    const double vbS = sM * bn + vt[0] * bt[0] + vt[1] * bt[1];
    a.q[RHO] = rhoS;
    a.q[MX] = rhoS * sM;
    a.q[MX + 1] = rhoS * vt[0];
    a.q[MX + 2] = rhoS * vt[1];
    a.q[EN] = (((S - s.v[0]) * u.q[EN] - pt * s.v[0]) + (ptS * sM + bn * (vb - vbS))) * ie;  // 48
    a.q[BX] = bn;
    a.q[BX + 1] = bt[0];
    a.q[BX + 2] = bt[1];
    w.vt[0] = vt[0];
    w.vt[1] = vt[1];
    w.vb = vbS;
  };
  star(L, uL, sL, dL, ptL, aL, wL);
  star(R, uR, sR, dR, ptR, aR, wR);

  // Inner states U**_L, U**_R (eqs. 59-63) and the Alfven speeds (eq. 51). With Bn -> 0 the
  // rotational waves merge with the contact and the ** states drop out (hydro-like limit).
  const double sqL = std::sqrt(std::max(aL.q[RHO], 0.0));
  const double sqR = std::sqrt(std::max(aR.q[RHO], 0.0));
  const double sLs = sM - std::fabs(bn) / sqL;
  const double sRs = sM + std::fabs(bn) / sqR;
  const bool rotational = 0.5 * bn2 > 1e-12 * std::max(std::fabs(ptS), ptL + ptR);
  Cons cL = aL, cR = aR;
  double vtt[2] = {0.0, 0.0}, btt[2] = {0.0, 0.0};
  if (rotational) {
    const double sg = bn > 0.0 ? 1.0 : -1.0;
    const double inv = 1.0 / (sqL + sqR);
    for (int k = 0; k < 2; ++k) {
      const double vl = wL.vt[k], vr = wR.vt[k];
      const double bl = aL.q[BX + 1 + k], br = aR.q[BX + 1 + k];
      vtt[k] = ((sqL * vl + sqR * vr) + (br - bl) * sg) * inv;                // eqs. 59-60
      btt[k] = ((sqL * br + sqR * bl) + (sqL * sqR) * (vr - vl) * sg) * inv;  // eqs. 61-62
    }
    const double vbtt = sM * bn + vtt[0] * btt[0] + vtt[1] * btt[1];
    auto inner = [&](Cons& c, double sq, double side, const StarV& w) {
      for (int k = 0; k < 2; ++k) {
        c.q[MX + 1 + k] = c.q[RHO] * vtt[k];
        c.q[BX + 1 + k] = btt[k];
      }
      c.q[EN] = c.q[EN] + side * sq * (w.vb - vbtt) * sg;  // eq. 63
    };
    inner(cL, sqL, -1.0, wL);
    inner(cR, sqR, +1.0, wR);
  }

  // Admissibility; the tolerance absorbs rounding in the degenerate S* = S, S* = S_M limits.
  const double tol = 1e-12 * (std::fabs(sL) + std::fabs(sR));
  // The gas pressure of a star state from its energy (the jump conditions, not the equation of
  // state), with its velocity (S_M, v_t) as solved rather than divided out of the momentum.
  auto pgas_ok = [&](const Cons& c, const double* vt) {
    const double b2 = c.q[BX] * c.q[BX] + c.q[BX + 1] * c.q[BX + 1] + c.q[BX + 2] * c.q[BX + 2];
    const double v2 = sM * sM + vt[0] * vt[0] + vt[1] * vt[1];
    const double pg = (gamma - 1.0) * (c.q[EN] - 0.5 * c.q[RHO] * v2 - 0.5 * b2);
    return ptS - 0.5 * b2 > 0.0 && pg > 0.0 && finite(c);
  };
  const bool admissible_but_order = den > 0.0 && std::isfinite(sM) && std::isfinite(ptS) && aL.q[RHO] > 0.0 &&
                                    aR.q[RHO] > 0.0 && sL < sM && sM < sR && pgas_ok(aL, wL.vt) &&
                                    pgas_ok(aR, wR.vt) && (!rotational || (pgas_ok(cL, vtt) && pgas_ok(cR, vtt)));
  const bool admissible = admissible_but_order && sLs >= sL - tol && sRs <= sR + tol;
  if (!admissible) {
    const bool order_only = admissible_but_order && !(sLs >= sL - tol && sRs <= sR + tol);
    return order_only ? Fan::alfven_order : Fan::inadmissible;
  }

  out.S_M = sM;
  out.smax = std::max(std::fabs(sL), std::fabs(sR));
  out.hll_fallback = false;
  out.ok = true;
  if (m == FaceMotion::Lagrangian) {
    // F(U**) - S_M U** at the contact; without rotational waves (Bn ~ 0) the tangential
    // terms carry the factor Bn and vanish whichever side's tangential state is used.
    out.mass = 0.0;
    out.mom[0] = ptS - bn2;
    out.mom[1] = -bn * btt[0];
    out.mom[2] = -bn * btt[1];
    out.energy = ptS * sM - bn * (sM * bn + vtt[0] * btt[0] + vtt[1] * btt[1]);
    out.B[0] = 0.0;
    out.B[1] = -bn * vtt[0];
    out.B[2] = -bn * vtt[1];
    return Fan::ok;
  }
  // Eulerian: sample the fan at x/t = 0 (eqs. 64-66).
  if (sL >= 0.0) {
    set_flux(out, fL);
  } else if (sR <= 0.0) {
    set_flux(out, fR);
  } else {
    auto side_flux = [&](bool left) {
      const Cons& u = left ? uL : uR;
      const Cons& f = left ? fL : fR;
      const Cons& a = left ? aL : aR;
      const Cons& c = left ? cL : cR;
      const double S = left ? sL : sR;
      const double Ss = left ? sLs : sRs;
      // Between the outer and the Alfven wave (F*) or between the Alfven wave and the contact
      // (F** = F* + S*(U** - U*)).
      const bool outer = rotational ? (left ? Ss >= 0.0 : Ss <= 0.0) : true;
      Cons g;
      for (int k = 0; k < NCONS; ++k) {
        g.q[k] = f.q[k] + S * (a.q[k] - u.q[k]);
        if (!outer) g.q[k] += Ss * (c.q[k] - a.q[k]);
      }
      return g;
    };
    set_flux(out, sM != 0.0 ? side_flux(sM > 0.0) : mean(side_flux(true), side_flux(false)));
  }
  out.B[0] = 0.0;
  return Fan::ok;
}

}  // namespace detail

inline RiemannFlux hlld(const FaceState& L, const FaceState& R, double gamma, FaceMotion m) {
  using detail::Cons, detail::Fan;
  RiemannFlux out;  // every field is written by the fan, the fallback or fail()
  if (!detail::finite_positive(L) || !detail::finite_positive(R)) {
    detail::fail(out);
    return out;
  }
  const Cons uL = detail::conserved(L, gamma), uR = detail::conserved(R, gamma);
  // The Lagrangian fan reads only p_T*, S_M and the ** tangential states: F(U_L), F(U_R) are
  // needed there only by the HLL fallback.
  Cons fL, fR;
  const bool euler = m == FaceMotion::Eulerian;
  auto physical_fluxes = [&] {
    fL = detail::physical(L, uL);
    fR = detail::physical(R, uR);
  };
  if (euler) physical_fluxes();
  const double cfL = fast_speed(L.rho, L.P, gamma, L.B);
  const double cfR = fast_speed(R.rho, R.P, gamma, R.B);
  double sL = std::min(L.v[0] - cfL, R.v[0] - cfR);
  double sR = std::max(L.v[0] + cfL, R.v[0] + cfR);
  Fan fan = detail::hlld_fan(L, R, uL, uR, fL, fR, gamma, m, sL, sR, out);
  if (fan == Fan::alfven_order) {  // M&K eq. 67
    const double cf = std::max(cfL, cfR);
    sL = std::min(L.v[0], R.v[0]) - cf;
    sR = std::max(L.v[0], R.v[0]) + cf;
    fan = detail::hlld_fan(L, R, uL, uR, fL, fR, gamma, m, sL, sR, out);
  }
  if (fan != Fan::ok) {
    if (!euler) physical_fluxes();
    return detail::hll(uL, uR, fL, fR, sL, sR, m);
  }
  return out;
}

}  // namespace vpmhd::riemann
