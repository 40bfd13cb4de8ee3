#pragma once
// What the vector-potential (vp) and Euler-potential (ep) schemes share: B is never evolved by
// the fluxes; each step B_d is built from the potentials' Eq. 9 gradients, then smoothed by
// the kernel convolution of the paper's Eq. 19-20 (normalised so that a uniform field is
// reproduced exactly) in its own task pass (vp_smooth self/pair, smooth_ghost), so that a cell's
// fluxes wait only for the smoothing of that cell and its neighbours.
// A mean field B0 is kept apart from the periodic potentials (docs/vp.md), so neighbours seen
// across a periodic boundary need no special case.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/compensated.hpp"
#include "geometry/pairs.hpp"
#include "hydro/dual_energy.hpp"
#include "hydro/slopes.hpp"
#include "mhd/direct/scheme.hpp"
#include "tasks/task_types.hpp"

namespace vpmhd::mhd {

template <class Derived>
struct SmoothedPotential : FieldFaces {
  // aux layout: B_d (3), smoothing numerator (3), denominator, specific energy without the
  // magnetic part at the predicted state; for a scheme that can carry a resistivity on A_z
  // (`resistive`: MHD.resistivity, MHD.vp_resistivity), the Laplacian of A_z and then the rate
  // eta lap A_z the next drifts apply, and J_z = curl B_d and then the Ohmic heating V eta J_z^2
  // of the step.
  static constexpr int AUX_BD = 0, AUX_NUM = 3, AUX_DEN = 6, AUX_EK = 7, AUX_LAP = 8, AUX_OHM = 9;
  static constexpr bool resistive = false;
  // B is rebuilt from the potentials each step, so psi corrects only the face's normal field;
  // damped faster, it cut vp-MFM's Brio-Wu L1(By) by 5 % (docs/vp.md, "Dedner's damping").
  static constexpr double dedner_cr = 0.2;
  // That B, smoothed, limited with the hydro's wider reach made vp-MFV worse on Orszag-Tang and
  // Brio-Wu and vp-MFM on Brio-Wu (docs/accuracy.md, "The slope limiters against GIZMO's figures").
  static constexpr double field_reach_max = 1.0;
  template <int Dim>
  static constexpr int n_aux() {
    return Derived::resistive ? 10 : 8;
  }
  // The V B slots hold the field the face fluxes induce (MHD.vp_energy: induction): B itself
  // always follows from the potentials.
  static constexpr int n_cons = N_CONS_MAX;

  // (With a resistivity on A_z the pairs also read A_z and sum its Laplacian, which the ghost
  // turns into the rate the next drifts apply.)
  static constexpr tasks::Pass smooth_pass{100,
                                           "vp_smooth",
                                           "smooth_ghost",
                                           "x h volume B_d [A_z]",
                                           "aux(B sums [lap A_z])",
                                           "aux(B sums [lap A_z]) prim",
                                           "prim(B P) [aux(eta lap A_z)]"};
  // With MHD.vp_same_step_slopes the smoothed B and the pressure it gives are reconstructed with
  // their own Eq. 9 gradients, taken after the smoothing (the paper's Sec. 3.1, 3.3: each
  // variable with the gradient of the current state); otherwise with the gradient pass's, which
  // saw last step's smoothed B and the pressure computed with it.
  static constexpr tasks::Pass slope_pass{102,
                                          "vp_slopes",
                                          "vp_slopes_ghost",
                                          "x h omega prim(B P)",
                                          "grad(B P) gmin gmax",
                                          "grad(B P) T gmin gmax rmax",
                                          "grad(B P)"};
  static constexpr int slope_fields[4] = {W_P, W_BX, W_BY, W_BZ};
  static std::vector<const tasks::Pass*> passes(const PhysicsConfig& cfg) {
    if (cfg.vp_same_step_slopes) return {&smooth_pass, &slope_pass};
    return {&smooth_pass};
  }
  // The smoothing adds nothing beyond its own support, MHD.vp_smoothing_length of the kernel's,
  // so its pair loops need not test the candidates between the two; the Laplacian of A_z and
  // the slopes take the kernel's.
  static double pass_reach(const tasks::Pass& pass, const PhysicsConfig& cfg) {
    return pass.id == smooth_pass.id && !(Derived::resistive && cfg.resistive()) ? cfg.vp_smoothing_length : 1.0;
  }

  template <int Dim>
  static void load(Particles& p, const PhysicsConfig&, const InitialConditions& ic, std::size_t i, double V) {
    double* c = &p.cons[i * p.n_cons];
    double b2 = 0;
    for (int d = 0; d < 3; ++d) {
      p.prim[i * p.n_prim + W_BX + d] = ic.B[i][d];
      b2 += ic.B[i][d] * ic.B[i][d];
    }
    c[C_ENERGY] += 0.5 * V * b2;
    c[C_MPSI] = 0;
    for (int d = 0; d < 3; ++d) c[C_VBX + d] = V * ic.B[i][d];  // the induced field starts as B
    Derived::template load_potentials<Dim>(p, ic, i);
  }

  // The predicted state's B, until smooth_ghost has the new one, is the last smoothed B advanced
  // dt since (predicted_field). The pressure takes the magnetic energy of the induced field V B
  // (MHD.vp_energy: induction) or of B (total); in the second case the specific energy without
  // its magnetic part is stashed so the pressure can be redone with the smoothed B.
  template <int Dim>
  static double predict_field(Particles& p, const PhysicsConfig& cfg, std::size_t i, const double* up, double V,
                              double dt, double* w) {
    if (dt > 0) predicted_field<Dim>(p, cfg, i, dt, &w[W_BX]);
    double b2 = 0, v2 = 0;
    for (int d = 0; d < 3; ++d) {
      b2 += w[W_BX + d] * w[W_BX + d];
      v2 += w[W_VX + d] * w[W_VX + d];
    }
    w[W_PSI] = up[C_MPSI] / up[C_MASS];
    const double em = cfg.vp_induction_energy ? field_energy(&up[C_VBX], V) : 0.5 * V * b2;
    p.aux[i * p.n_aux + AUX_EK] =
        (up[C_ENERGY] - 0.5 * up[C_MASS] * v2 - (cfg.vp_induction_energy ? em : 0.0)) / up[C_MASS];
    return em;
  }

  // The smoothed B of Eq. 19-20 from a particle's completed sums (B_d without the smoothing).
  static void smoothed_field(const double* a, const PhysicsConfig& cfg, double* B) {
    for (int d = 0; d < 3; ++d) B[d] = cfg.vp_smoothing && a[AUX_DEN] > 0 ? a[AUX_NUM + d] / a[AUX_DEN] : a[AUX_BD + d];
  }

  // B between evaluations: B is rebuilt from the potentials only when the particle is active, so
  // an inactive one would otherwise keep its last B while its energy follows the rate of its last
  // evaluation, and its pressure would take up the field's change. The field moves as the ideal
  // induction equation for a fluid element, dB/dt = (B.grad) v - B (div v), with the velocity
  // gradient of the last evaluation, from the last smoothed B (the smoothing sums stay in aux
  // until the particle's next gradient ghost): the extrapolation direct makes of V B with its rate.
  template <int Dim>
  static void predicted_field(const Particles& p, const PhysicsConfig& cfg, std::size_t i, double dt, double* B) {
    smoothed_field(&p.aux[i * p.n_aux], cfg, B);
    const double* gv = &p.grad[(i * p.n_grad + W_VX) * 3];  // d v_k / d x_d at gv[3 k + d]
    const double div = velocity_divergence<Dim>(p, i);
    double dB[3];
    for (int k = 0; k < 3; ++k) {
      double s = 0;
      for (int d = 0; d < Dim; ++d) s += B[d] * gv[3 * k + d];
      dB[k] = s - B[k] * div;
    }
    for (int k = 0; k < 3; ++k) B[k] += dt * dB[k];
  }

  template <int Dim>
  static void gradient_ghost(Particles& p, const PhysicsConfig& cfg, std::size_t i) {
    double* a = &p.aux[i * p.n_aux];
    double bd[3];
    Derived::template field_from_potentials<Dim>(p, i, bd);
    for (int d = 0; d < 3; ++d) {
      a[AUX_BD + d] = bd[d] + cfg.B0[d];
      a[AUX_NUM + d] = 0;
    }
    a[AUX_DEN] = 0;
    if constexpr (Derived::resistive) a[AUX_LAP] = a[AUX_OHM] = 0;
    if (p.compensated) std::fill(&p.aux_c[i * p.n_aux], &p.aux_c[i * p.n_aux] + p.n_aux, 0.0);
  }

  // The smoothing sums of Eq. 19-20: the particle's own term, each neighbour pair, the ghost.
  template <int Dim, class Passes>
  static void pass_self(Passes& P, const tasks::Pass& pass, int i) {
    if (pass.id == slope_pass.id) return;  // q_i - q_i = 0
    Particles& p = P.p;
    const std::size_t a0 = static_cast<std::size_t>(i) * p.n_aux;
    double* ai = &p.aux[a0];
    const double w = (P.cfg.vp_volume_weights ? p.volume[i] : 1.0) * P.K.W(0.0, P.cfg.vp_smoothing_length * p.h[i]);
    with_sums(p.compensated, [&](auto add) {
      for (int d = 0; d < 3; ++d) add(ai[AUX_NUM + d], p.aux_c, a0 + AUX_NUM + d, w * ai[AUX_BD + d]);
      add(ai[AUX_DEN], p.aux_c, a0 + AUX_DEN, w);
    });
  }
  template <int Dim, class Passes>
  [[gnu::always_inline]] static inline void pass_pair(Passes& P, const tasks::Pass& pass, int i, int j,
                                                      const double* dx, double r2, bool ui, bool uj) {
    if (pass.id == slope_pass.id) return slope_pair<Dim>(P, i, j, dx, r2, ui, uj);
    const SmoothingConfig s{P.cfg.vp_smoothing_length, P.cfg.vp_volume_weights,
                            Derived::resistive && P.cfg.resistive()};
    const double r = std::sqrt(r2);
    with_sums(P.p.compensated, [&](auto add) {
      if (ui) smooth_side(P, s, i, j, r, dx, 1.0, add);
      if (uj) smooth_side(P, s, j, i, r, dx, -1.0, add);
    });
  }
  // A row of smoothing pairs (PairDriver::visit_row): i's sums stay in registers over the row
  // and its support is inverted once. Each sum takes its terms in the pair-by-pair order.
  template <int Dim, class Passes>
  static void pass_row(Passes& P, const tasks::Pass& pass, const PairRow& row) {
    const SmoothingConfig s{P.cfg.vp_smoothing_length, P.cfg.vp_volume_weights,
                            Derived::resistive && P.cfg.resistive()};
    if (pass.id == slope_pass.id || s.laplacian) {
      for (int m = 0; m < row.n; ++m) {
        double dx[3] = {0, 0, 0};
        for (int d = 0; d < Dim; ++d) dx[d] = row.dx[d][m];
        pass_pair<Dim>(P, pass, row.i, row.j[m], dx, row.r2[m], row.ui, row.uj[m]);
      }
      return;
    }
    Particles& p = P.p;
    const int i = row.i;
    double r[PairRow::kMax];
    for (int m = 0; m < row.n; ++m) r[m] = std::sqrt(row.r2[m]);
    with_sums(p.compensated, [&](auto add) {
      const std::size_t a0 = static_cast<std::size_t>(i) * p.n_aux;
      double* ai = &p.aux[a0];
      if (row.ui) {
        const double hs = s.length * p.h[i], hinv = 1.0 / hs;
        double sum[4] = {ai[AUX_NUM], ai[AUX_NUM + 1], ai[AUX_NUM + 2], ai[AUX_DEN]};
        for (int m = 0; m < row.n; ++m) {
          const int o = row.j[m];
          const double W = r[m] < hs ? P.K.W_of_inverse(r[m], hinv) : 0.0;
          const double w = (s.volume_weights ? p.volume[o] : 1.0) * W;
          const double* ao = &p.aux[static_cast<std::size_t>(o) * p.n_aux];
          for (int d = 0; d < 3; ++d) add(sum[d], p.aux_c, a0 + AUX_NUM + d, w * ao[AUX_BD + d]);
          add(sum[3], p.aux_c, a0 + AUX_DEN, w);
        }
        for (int d = 0; d < 3; ++d) ai[AUX_NUM + d] = sum[d];
        ai[AUX_DEN] = sum[3];
      }
      const double wi = s.volume_weights ? p.volume[i] : 1.0;
      const double bi[3] = {ai[AUX_BD], ai[AUX_BD + 1], ai[AUX_BD + 2]};
      for (int m = 0; m < row.n; ++m) {
        if (!row.uj[m]) continue;
        const int k = row.j[m];
        const double hs = s.length * p.h[k];
        const double W = r[m] < hs ? P.K.W(r[m], hs) : 0.0;
        const double w = wi * W;
        const std::size_t ak0 = static_cast<std::size_t>(k) * p.n_aux;
        double* ak = &p.aux[ak0];
        for (int d = 0; d < 3; ++d) add(ak[AUX_NUM + d], p.aux_c, ak0 + AUX_NUM + d, w * bi[d]);
        add(ak[AUX_DEN], p.aux_c, ak0 + AUX_DEN, w);
      }
    });
  }
  // The run's smoothing settings, read once per pair: the sums are doubles, and a store to one
  // might alias the configuration's, so the compiler would read them again for every side.
  struct SmoothingConfig {
    double length;
    bool volume_weights, laplacian;
  };
  // One side of a smoothing pair: k's sums from its neighbour o. With a resistivity the
  // same kernel evaluation's W' also gives Brookshaw's (1985, Proc. Astron. Soc. Aust. 6, 207)
  // Laplacian of A_z, lap A_k = 2 sum_o V_o (A_k - A_o) W'(r, h_k) / r: exact for quadratics in
  // the continuum and summed in this one pass, where two applications of Eq. 9 would need a
  // second pass over a twice-wider stencil.
  template <class Passes, class Add>
  [[gnu::always_inline]] static inline void smooth_side(Passes& P, const SmoothingConfig& s, int k, int o, double r,
                                                        const double* dx, double sign, Add add) {
    Particles& p = P.p;
    const std::size_t a0 = static_cast<std::size_t>(k) * p.n_aux;
    double* ak = &p.aux[a0];
    const double* ao = &p.aux[o * p.n_aux];
    // The smoothing's own support (within the kernel's, MHD.vp_smoothing_length <= 1); the
    // Laplacian keeps the kernel's.
    const double hs = s.length * p.h[k];
    const double W = r < hs ? P.K.W(r, hs) : 0.0;
    const double w = (s.volume_weights ? p.volume[o] : 1.0) * W;
    for (int d = 0; d < 3; ++d) add(ak[AUX_NUM + d], p.aux_c, a0 + AUX_NUM + d, w * ao[AUX_BD + d]);
    add(ak[AUX_DEN], p.aux_c, a0 + AUX_DEN, w);
    if constexpr (Derived::resistive)
      if (s.laplacian && r < p.h[k]) {
        double Wh, dW, dWdH;
        P.K.eval(r, p.h[k], Wh, dW, dWdH);
        add(ak[AUX_LAP], p.aux_c, a0 + AUX_LAP,
            2 * p.volume[o] * (p.extra[k * p.n_extra + 2] - p.extra[o * p.n_extra + 2]) * dW / r);
        // and J_z = curl B_d for the Ohmic heat, as SPH takes a curl (x_k - x_o = -sign dx)
        const double f = -sign * p.volume[o] * dW / r;
        add(ak[AUX_OHM], p.aux_c, a0 + AUX_OHM,
            f * ((ao[AUX_BD + 1] - ak[AUX_BD + 1]) * dx[0] - (ao[AUX_BD] - ak[AUX_BD]) * dx[1]));
      }
  }
  template <int Dim, class Passes>
  static void pass_ghost(Passes& P, const tasks::Pass& pass, int i) {
    if (pass.id == slope_pass.id) return finish_slopes<Dim>(P.p, P.cfg, i);
    fold_sums(P.p.aux, P.p.aux_c, static_cast<std::size_t>(i) * P.p.n_aux, P.p.n_aux);
    finish_smoothing<Dim>(P.p, P.cfg, static_cast<std::size_t>(i));
    if (P.cfg.vp_same_step_slopes) start_slopes(P.p, i);
  }

  // The Eq. 9 moments of the new B and P, as the gradient pass takes them (psi_j(x_i) =
  // W(r, h_i) / omega_i, the matrix T = E^-1 it already inverted), and their neighbour extrema.
  static void start_slopes(Particles& p, int i) {
    const int ng = p.n_grad, np = p.n_prim;
    for (int f : slope_fields) {
      clear_sums(p.grad, p.grad_c, (static_cast<std::size_t>(i) * ng + f) * 3, 3);
      p.gmin[i * np + f] = p.gmax[i * np + f] = p.prim[i * np + f];
    }
  }
  template <int Dim, class Passes>
  static inline void slope_pair(Passes& P, int i, int j, const double* dx, double r2, bool ui, bool uj) {
    const double r = std::sqrt(r2);
    with_sums(P.p.compensated, [&](auto add) {
      if (ui) slope_side<Dim>(P, i, j, dx, r, 1.0, add);
      if (uj) slope_side<Dim>(P, j, i, dx, r, -1.0, add);
    });
  }
  // One side of a pair: k's moments and extrema from its neighbour o (dx points from i to j).
  template <int Dim, class Passes, class Add>
  static inline void slope_side(Passes& P, int k, int o, const double* dx, double r, double sign, Add add) {
    Particles& p = P.p;
    const int ng = p.n_grad, np = p.n_prim;
    const double* qk = &p.prim[k * np];
    const double* qo = &p.prim[o * np];
    const double psi = r < p.h[k] ? P.K.W(r, p.h[k]) / p.omega[k] : 0.0;
    for (int f : slope_fields) {
      p.gmin[k * np + f] = std::min(p.gmin[k * np + f], qo[f]);
      p.gmax[k * np + f] = std::max(p.gmax[k * np + f], qo[f]);
      const double dq = (qo[f] - qk[f]) * psi * sign;
      const std::size_t g0 = (static_cast<std::size_t>(k) * ng + f) * 3;
      for (int d = 0; d < Dim; ++d) add(p.grad[g0 + d], p.grad_c, g0 + d, dq * dx[d]);
    }
  }
  // Gradient = T * moments, then the slope limiter of the gradient pass (src/hydro/slopes.hpp).
  template <int Dim>
  static void finish_slopes(Particles& p, const PhysicsConfig& cfg, int i) {
    const int ng = p.n_grad, np = p.n_prim;
    const bool ok = p.cond[i] < 1e300;  // the gradient pass inverted E
    for (int f : slope_fields) {
      double* g = &p.grad[(i * ng + f) * 3];
      fold_sums(p.grad, p.grad_c, (static_cast<std::size_t>(i) * ng + f) * 3, 3);
      apply_gradient_matrix<Dim>(&p.T[i * 9], ok, g);
      limit_slope<Dim>(g, p.prim[i * np + f], p.gmin[i * np + f], p.gmax[i * np + f], 0.5 * p.rmax[i],
                       limiter_beta(cfg, f));
    }
  }

  // B = sum_j V_j B_d,j W_ij / sum_j V_j W_ij (or, MHD.vp_smoothing_weights=kernel, the paper's
  // V_i sum_j B_d,j W_ij = sum_j B_d,j W_ij / sum_j W_ij, since 1/V_i is the kernel sum), then the
  // pressure of the predicted state with it.
  template <int Dim>
  static void finish_smoothing(Particles& p, const PhysicsConfig& cfg, std::size_t i) {
    double* a = &p.aux[i * p.n_aux];
    double* w = &p.prim[i * p.n_prim];
    smoothed_field(a, cfg, &w[W_BX]);
    double b2 = 0;
    for (int d = 0; d < 3; ++d) b2 += w[W_BX + d] * w[W_BX + d];
    const double m = w[W_RHO] * p.volume[i];
    const double v2 = w[W_VX] * w[W_VX] + w[W_VY] * w[W_VY] + w[W_VZ] * w[W_VZ];
    const double em = 0.5 * p.volume[i] * b2 / m;
    const double uE = cfg.vp_induction_energy ? a[AUX_EK] : a[AUX_EK] - em;  // induction: already without it
    const double u = thermal_energy(uE, 0.5 * v2 + em, p.entropy[i], w[W_RHO], cfg);
    w[W_P] = (cfg.gamma - 1.0) * w[W_RHO] * u;
    if constexpr (Derived::resistive)
      if (cfg.resistive()) {
        const double cf = std::sqrt((cfg.gamma * w[W_P] + b2) / w[W_RHO]);
        const double eta = resistivity<Dim>(p, cfg, i, std::sqrt(b2), cf, a[AUX_LAP]);
        a[AUX_OHM] = p.volume[i] * eta * a[AUX_OHM] * a[AUX_OHM];
        a[AUX_LAP] *= eta;
      }
  }

  // eta = eta_0 + alpha s c_f L / 2. eta_0 is MHD.resistivity, a physical resistivity whose
  // solution a mesh code converges to as well (docs/vp.md, "The resistive Orszag-Tang centre").
  // The second term is the artificial resistivity of SPMHD (Price 2012, J. Comput. Phys. 231, 759,
  // Sec. 6; Tricco & Price 2013, MNRAS 436, 2810) with the fast speed c_f of the state just
  // smoothed as the signal speed, and a switch s that acts only on current sheets: L |lap A_z| / |B|
  // is L |J| / |B|, about half a jump's relative size at a shock resolved over two particles, and
  // large only where the field reverses over a particle, at a null or along a sheet. s ramps from 0
  // at the threshold to 1 two above it (docs/vp.md, "The Orszag-Tang centre").
  template <int Dim>
  static double resistivity(const Particles& p, const PhysicsConfig& cfg, std::size_t i, double absB, double cf,
                            double lap) {
    const double L = effective_size<Dim>(p.volume[i]);
    const double x = L * std::fabs(lap) / std::max(absB, 1e-300);
    const double s = std::clamp(0.5 * (x - cfg.vp_resistivity_threshold), 0.0, 1.0);
    return cfg.resistivity + 0.5 * cfg.vp_resistivity * s * cf * L;
  }

  // Powell's momentum and energy terms as for direct. B is rebuilt from the potentials every
  // step, so the Dedner terms that act on B (and the energy term that pairs with them) have
  // nothing to act on: with them, psi only drains energy, and Brio-Wu 1D went unstable
  // (docs/vp.md). psi still evolves and enters the face field of Eq. 15-16.
  template <int Dim>
  static void end_flux(Particles& p, const PhysicsConfig& cfg, std::size_t i, double dt, double* du) {
    const double* q = &p.prim[i * p.n_prim];
    const double D = p.divB[i] * dt;
    if (cfg.powell) {
      const double* B = &q[W_BX];
      const double* v = &q[W_VX];
      const double vb = v[0] * B[0] + v[1] * B[1] + v[2] * B[2];
      for (int d = 0; d < 3; ++d) du[C_MOMX + d] -= D * B[d];
      du[C_ENERGY] -= D * vb;
      for (int d = 0; d < 3; ++d) du[C_VBX + d] -= D * v[d];  // the induced field's, as direct's
    }
    if (cfg.dedner) {
      const double ch = p.ch[i];
      double damp = 0;
      if (ch > 0) damp = p.cons[i * p.n_cons + C_MPSI] * cfg.cr * ch / effective_size<Dim>(p.volume[i]) * dt;
      du[C_MPSI] -= D * q[W_RHO] * ch * ch + damp;
    }
    // Ohmic heating: the total energy keeps the field energy the resistivity removes from A as
    // heat by itself; the induction energy moves E to A's field after the kick (after_kick), so
    // the heat, V eta J_z^2, is put back here. J_z is the curl of B_d, not -lap A_z: on OT 32^2
    // (alpha 0.1, t = 0.5) that heat is 1.1 times the energy the field loses, Brookshaw's
    // Laplacian's 2.6 times (it sees the particle-scale roughness of A that B does not).
    if constexpr (Derived::resistive)
      if (cfg.resistive() && cfg.vp_induction_energy) du[C_ENERGY] += dt * p.aux[i * p.n_aux + AUX_OHM];
  }

  // MHD.vp_energy: induction. The fluxes moved E as if the particle's field were the one they
  // induce, V B_ind, so E - E_kin - |V B_ind|^2 / 2V is the thermal energy they imply. The field
  // is the one A gives instead, and there the two differ most at the particle scale, where a
  // kernel gradient of A does not see what the face solves see: taken as heat, that difference
  // drives a checkerboard in the pressure wherever the field energy dwarfs the thermal one
  // (docs/vp.md, "The thermal energy"). Once the kick completes the state, E is moved to the
  // field from A at that thermal energy and the induced field restarts from it; the energy
  // moved is the only non-conservative term this adds.
  template <int Dim>
  static void after_kick(Particles& p, const PhysicsConfig& cfg, std::size_t i) {
    if (!cfg.vp_induction_energy) return;
    double* c = &p.cons[i * p.n_cons];
    const double* B = &p.prim[i * p.n_prim + W_BX];
    const double V = p.volume[i];
    const double es = field_energy(&c[C_VBX], V);
    double ea = 0;
    for (int d = 0; d < 3; ++d) {
      ea += B[d] * B[d];
      c[C_VBX + d] = V * B[d];
    }
    c[C_ENERGY] += 0.5 * V * ea - es;
  }

  // B is what the potentials give; the induced field starts from it on the kernel volume, so the
  // first step's pressure is the initial conditions' (reset_initial_energy has E with this B).
  template <int Dim>
  static void reset_field(Particles& p, const std::array<double, 3>&, std::size_t i) {
    for (int d = 0; d < 3; ++d) p.cons[i * p.n_cons + C_VBX + d] = p.volume[i] * p.prim[i * p.n_prim + W_BX + d];
  }

  template <int Dim>
  static void field_at(const Particles& p, const PhysicsConfig&, std::size_t i, double* b) {
    for (int d = 0; d < 3; ++d) b[d] = p.prim[i * p.n_prim + W_BX + d];
  }
  template <int Dim>
  static double magnetic_energy(const Particles& p, const PhysicsConfig&, std::size_t i) {
    const double* q = &p.prim[i * p.n_prim];
    return 0.5 * p.volume[i] * (q[W_BX] * q[W_BX] + q[W_BY] * q[W_BY] + q[W_BZ] * q[W_BZ]);
  }
};

}  // namespace vpmhd::mhd
