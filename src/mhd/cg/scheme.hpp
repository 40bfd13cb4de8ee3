#pragma once
// MHD.scheme: cg — the direct scheme with a constrained-gradient correction of grad B in the
// spirit of Hopkins (2016, MNRAS 462, 576): before the fluxes, grad B of each particle is
// nudged so that the face-integrated divergence of the reconstructed field, the (V div B)* of
// the paper's Eq. 14, vanishes. docs/cg.md gives the derivation in our own words.
#include <array>
#include <cmath>
#include <vector>

#include "hydro/face.hpp"
#include "mhd/direct/scheme.hpp"
#include "tasks/task_types.hpp"

namespace vpmhd::mhd {

struct CG : Direct {
  static constexpr const char* name = "cg";
  static constexpr int AUX_D = 0;  // sum_j B_face . A_ij
  static constexpr int AUX_M = 1;  // M_ab = sum_j A_a s_b (Dim x Dim in a 3x3 block)
  template <int Dim>
  static constexpr int n_aux() {
    return 10;
  }

  static constexpr tasks::Pass cg_pass{101,           "cg",       "cg_ghost", "x h volume T prim grad",
                                       "aux(div, M)", "aux grad", "grad(B)"};
  // One pass per iteration of the correction.
  static std::vector<const tasks::Pass*> passes(const PhysicsConfig& cfg) {
    return std::vector<const tasks::Pass*>(static_cast<std::size_t>(cfg.cg_iterations), &cg_pass);
  }

  template <int Dim>
  static void gradient_ghost(Particles& p, const PhysicsConfig&, std::size_t i) {
    clear_sums(p.aux, p.aux_c, i * p.n_aux, p.n_aux);
  }

  template <int Dim, class Passes>
  static void pass_pair(Passes& P, const tasks::Pass&, int i, int j, const double* dx, double r2, bool act_i,
                        bool act_j) {
    Particles& p = P.p;
    const double r = std::sqrt(r2);
    double A[3];
    face_area<Dim>(p, P.K, i, j, dx, r, A);
    const int ng = p.n_grad, np = p.n_prim;
    double flux = 0;  // (B_L + B_R)/2 . A
    for (int a = 0; a < 3; ++a) {
      const double* gi = &p.grad[(i * ng + W_BX + a) * 3];
      const double* gj = &p.grad[(j * ng + W_BX + a) * 3];
      double bl = p.prim[i * np + W_BX + a], br = p.prim[j * np + W_BX + a];
      for (int d = 0; d < Dim; ++d) {
        bl += gi[d] * 0.5 * dx[d];
        br -= gj[d] * 0.5 * dx[d];
      }
      flux += 0.5 * (bl + br) * A[a];
    }
    const std::size_t i0 = static_cast<std::size_t>(i) * p.n_aux, j0 = static_cast<std::size_t>(j) * p.n_aux;
    with_sums(p.compensated, [&](auto add) {
      if (act_i) add(p.aux[i0 + AUX_D], p.aux_c, i0 + AUX_D, flux);
      if (act_j) add(p.aux[j0 + AUX_D], p.aux_c, j0 + AUX_D, -flux);
      // d(flux)/d(grad_b B_a) = A_a s_b / 2 with s = dx/2 from i and -dx/2 from j: the same M.
      for (int a = 0; a < Dim; ++a)
        for (int b = 0; b < Dim; ++b) {
          const double m = A[a] * 0.5 * dx[b];
          const int at = AUX_M + 3 * a + b;
          if (act_i) add(p.aux[i0 + at], p.aux_c, i0 + at, m);
          if (act_j) add(p.aux[j0 + at], p.aux_c, j0 + at, m);
        }
    });
  }

  // Minimum-norm change of grad B that cancels the particle's share (one half) of the face
  // divergence, relaxed by one half because the neighbours correct the same faces.
  template <int Dim>
  static void cg_correct(Particles& p, const PhysicsConfig& cfg, std::size_t i) {
    fold_sums(p.aux, p.aux_c, i * p.n_aux, p.n_aux);
    double* ai = &p.aux[i * p.n_aux];
    const double D = ai[AUX_D];
    double m2 = 0;
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) m2 += ai[AUX_M + 3 * a + b] * ai[AUX_M + 3 * a + b];
    const double* q = &p.prim[i * p.n_prim];
    const double bmag = std::sqrt(q[W_BX] * q[W_BX] + q[W_BY] * q[W_BY] + q[W_BZ] * q[W_BZ]);
    const double size = dim_root<Dim>(p.volume[i]);
    const double area = Dim == 1 ? 1.0 : (Dim == 2 ? size : size * size);  // V^((Dim-1)/Dim)
    if (m2 > 0 && std::fabs(D) > cfg.cg_tolerance * bmag * area) {
      constexpr double relax = 0.5;
      const double c = -relax * 2.0 * D / m2;  // dD = (1/2) <dGrad, M> = -relax D
      const int ng = p.n_grad;
      for (int a = 0; a < Dim; ++a)
        for (int b = 0; b < Dim; ++b) p.grad[(i * ng + W_BX + a) * 3 + b] += c * ai[AUX_M + 3 * a + b];
    }
    clear_sums(p.aux, p.aux_c, i * p.n_aux, p.n_aux);
  }

  template <int Dim, class Passes>
  static void pass_self(Passes&, const tasks::Pass&, int) {}
  template <int Dim, class Passes>
  static void pass_ghost(Passes& P, const tasks::Pass&, int i) {
    cg_correct<Dim>(P.p, P.cfg, static_cast<std::size_t>(i));
  }
};

}  // namespace vpmhd::mhd
