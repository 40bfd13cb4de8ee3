#pragma once
// The flux through one effective face (Hopkins 2015, Sec. 2.3-2.5; the paper's Eq. 10 and 26):
// linear reconstruction of the primitives to the face, GIZMO's pairwise slope limiter, rotation
// into the face frame, the Riemann solve in the frame of the face (Lagrangian for MFM, the
// pair's mean velocity for MFV), and the boost back to the lab frame.
#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/particles.hpp"
#include "hydro/config.hpp"
#include "kernels/kernels.hpp"
#include "riemann/face_state.hpp"

namespace vpmhd {

// Events of the face solves of a run, counted from every thread.
struct FaceCounters {
  std::atomic<long> retries{0};    // first-order retries of a failed or inadmissible solve
  std::atomic<long> fallbacks{0};  // HLLC/HLLD star states not admissible: HLL used
};

struct FaceFlux {
  double F[N_CONS_MAX] = {};  // lab-frame flux per unit area, conserved components
  double vsig = 0;            // pairwise signal speed
  double Bn = 0, psi = 0;     // Eq. 15 and 16 face values (MHD)
  double Bn_own = 0;          // Eq. 15's mean of the two states without psi's jump: B's own
  double psiL = 0, psiR = 0;  // the particles' psi, carried by an MFV mass flux
  double ch = 0;
};

// GIZMO's pairwise limiter: keep the face value between the two particle values, allowing a
// bounded overshoot, and never let a positive quantity change sign.
[[gnu::always_inline]] inline double pairwise_limit(double q_rec, double qi, double qj, bool positive, double psi2) {
  if (qi == qj) return qi;
  constexpr double psi1 = 0.5;
  const double dq = std::fabs(qi - qj);
  const double qmin = std::min(qi, qj), qmax = std::max(qi, qj);
  const double qbar = 0.5 * (qi + qj);
  double lo = qmin - psi1 * dq, hi = qmax + psi1 * dq;
  if (positive && lo <= 0) lo = qmin * qmin / (qmin + psi1 * dq);
  if (qi < qj) return std::max(lo, std::min(q_rec, qbar + psi2 * dq));
  return std::min(hi, std::max(q_rec, qbar - psi2 * dq));
}

template <int Dim>
inline void face_basis(const double* n, double* t1, double* t2) {
  if constexpr (Dim == 1) {
    t1[0] = 0;
    t1[1] = 1;
    t1[2] = 0;
    t2[0] = 0;
    t2[1] = 0;
    t2[2] = 1;
  } else if constexpr (Dim == 2) {
    t1[0] = -n[1];
    t1[1] = n[0];
    t1[2] = 0;
    t2[0] = 0;
    t2[1] = 0;
    t2[2] = 1;
  } else {
    double a[3] = {0, 0, 0};
    if (std::fabs(n[0]) < 0.9)
      a[0] = 1;
    else
      a[1] = 1;
    t1[0] = a[1] * n[2] - a[2] * n[1];
    t1[1] = a[2] * n[0] - a[0] * n[2];
    t1[2] = a[0] * n[1] - a[1] * n[0];
    const double inv = 1.0 / std::sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
    for (int d = 0; d < 3; ++d) t1[d] *= inv;
    t2[0] = n[1] * t1[2] - n[2] * t1[1];
    t2[1] = n[2] * t1[0] - n[0] * t1[2];
    t2[2] = n[0] * t1[1] - n[1] * t1[0];
  }
}

// The effective face of Eq. 10, A_ij = V_i psi~_j(x_i) - V_j psi~_i(x_j)
//   = (V_i^2 W(r,h_i) T_i + V_j^2 W(r,h_j) T_j) (x_j - x_i),
// written so that swapping i and j negates it bit for bit. Where E is ill-conditioned the
// SPH-like radial face of GIZMO is used instead.
template <int Dim>
inline void face_area(const Particles& p, const Kernel<Dim>& K, int i, int j, const double* dx, double r, double* A) {
  const double Vi = p.volume[i], Vj = p.volume[j];
  const double hi = p.h[i], hj = p.h[j];
  A[0] = A[1] = A[2] = 0;
  if ((p.flags[i] | p.flags[j]) & 1) {
    double w, dwi = 0, dwj = 0, tmp;
    if (r < hi) K.eval(r, hi, w, dwi, tmp);
    if (r < hj) K.eval(r, hj, w, dwj, tmp);
    const double s = (Vi * Vi * std::fabs(dwi) + Vj * Vj * std::fabs(dwj)) / r;
    for (int d = 0; d < Dim; ++d) A[d] = s * dx[d];
    return;
  }
  const double wi = r < hi ? K.W(r, hi) * Vi * Vi : 0.0;
  const double wj = r < hj ? K.W(r, hj) * Vj * Vj : 0.0;
  const double* Ti = &p.T[i * 9];
  const double* Tj = &p.T[j * 9];
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b) A[a] += (wi * Ti[3 * a + b] + wj * Tj[3 * a + b]) * dx[b];
}

// Reconstructed primitives q + g s of a particle at displacement s (from it to the face).
template <int Dim, int NPrim>
inline void reconstruct(const double* q, const double* g, const double* s, double* w) {
  for (int f = 0; f < NPrim; ++f) {
    double v = q[f];
    for (int d = 0; d < Dim; ++d) v += g[3 * f + d] * s[d];
    w[f] = v;
  }
}

template <int Dim, class S>
inline bool face_flux(const Particles& p, const PhysicsConfig& cfg, int i, int j, const double* dx, double r,
                      const double* A, double amag, const double* qj, const double* gj, FaceFlux& out,
                      FaceCounters* counters) {
  // The scheme's field count, known here at compile time (the particles' stride is the same).
  constexpr int np = S::n_prim;
  double n[3] = {0, 0, 0}, t1[3], t2[3];
  for (int d = 0; d < Dim; ++d) n[d] = A[d] / amag;
  face_basis<Dim>(n, t1, t2);
  const double* qi = &p.prim[i * p.n_prim];
  double wL[N_PRIM_MAX], wR[N_PRIM_MAX];
  {
    double si[3] = {0, 0, 0}, sj[3] = {0, 0, 0};
    for (int d = 0; d < Dim; ++d) {
      si[d] = 0.5 * dx[d];
      sj[d] = -0.5 * dx[d];
    }
    reconstruct<Dim, np>(qi, &p.grad[i * p.n_grad * 3], si, wL);
    reconstruct<Dim, np>(qj, gj, sj, wR);
  }
  if (cfg.pairwise_limiter) {
    for (int f = 0; f < np; ++f) {
      const bool pos = (f == W_RHO || f == W_P);
      wL[f] = pairwise_limit(wL[f], qi[f], qj[f], pos, cfg.pairwise_midpoint);
      wR[f] = pairwise_limit(wR[f], qj[f], qi[f], pos, cfg.pairwise_midpoint);
    }
  }
  // The face moves with the pair's mean velocity; MFM then follows the contact within it.
  double vf[3];
  for (int d = 0; d < 3; ++d) vf[d] = 0.5 * (qi[W_VX + d] + qj[W_VX + d]);

  auto make_state = [&](const double* w) {
    riemann::FaceState s;
    s.rho = w[W_RHO];
    s.P = w[W_P];
    double u[3];
    for (int d = 0; d < 3; ++d) u[d] = w[W_VX + d] - vf[d];
    s.v[0] = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
    s.v[1] = u[0] * t1[0] + u[1] * t1[1] + u[2] * t1[2];
    s.v[2] = u[0] * t2[0] + u[1] * t2[1] + u[2] * t2[2];
    S::face_field(w, n, t1, t2, s);
    return s;
  };
  const riemann::FaceMotion motion = cfg.mfv ? riemann::FaceMotion::Eulerian : riemann::FaceMotion::Lagrangian;
  riemann::FaceState L = make_state(wL), R = make_state(wR);
  S::template face_normal_field<Dim>(p, cfg, i, j, L, R, out);
  auto solve = [&](const riemann::FaceState& a, const riemann::FaceState& b) {
    return S::solve(a, b, cfg.gamma, motion);
  };
  riemann::RiemannFlux rf;
  const bool admissible = L.rho > 0 && R.rho > 0 && L.P > 0 && R.P > 0;
  if (admissible) rf = solve(L, R);
  if (!admissible || !rf.ok) {
    if (!cfg.first_order_retry) return false;
    if (counters) counters->retries.fetch_add(1, std::memory_order_relaxed);
    L = make_state(qi);
    R = make_state(qj);
    S::template face_normal_field<Dim>(p, cfg, i, j, L, R, out);
    rf = solve(L, R);
    if (!rf.ok) return false;
  }
  if (rf.hll_fallback && counters) counters->fallbacks.fetch_add(1, std::memory_order_relaxed);

  // Back to lab axes and the lab frame.
  double mom[3];
  for (int d = 0; d < 3; ++d) mom[d] = rf.mom[0] * n[d] + rf.mom[1] * t1[d] + rf.mom[2] * t2[d];
  const double mass = rf.mass;
  const double vf2 = vf[0] * vf[0] + vf[1] * vf[1] + vf[2] * vf[2];
  out.F[C_MASS] = mass;
  for (int d = 0; d < 3; ++d) out.F[C_MOMX + d] = mom[d] + vf[d] * mass;
  out.F[C_ENERGY] = rf.energy + vf[0] * mom[0] + vf[1] * mom[1] + vf[2] * mom[2] + 0.5 * vf2 * mass;
  S::template face_induction_flux<Dim>(rf, n, t1, t2, vf, L, motion, out);

  // Pairwise signal speed for the CFL condition (Hopkins 2015, Eq. 31).
  const double ci = S::signal_speed(qi, cfg.gamma), cj = S::signal_speed(qj, cfg.gamma);
  double vr = 0;
  for (int d = 0; d < Dim; ++d) vr += (qj[W_VX + d] - qi[W_VX + d]) * dx[d];
  vr /= r;
  out.vsig = ci + cj - std::min(0.0, vr);
  return true;
}

}  // namespace vpmhd
