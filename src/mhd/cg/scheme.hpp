#pragma once
// MHD.scheme: cg — the direct scheme with a constrained-gradient correction of grad B in the
// spirit of Hopkins (2016, MNRAS 462, 576): before the fluxes, grad B of each particle is
// nudged so that the face-integrated divergence of the reconstructed field, the (V div B)* of
// the paper's Eq. 14, vanishes. docs/cg.md gives the derivation in our own words.
#include <array>
#include <cmath>
#include <vector>

#include "geometry/walk.hpp"
#include "hydro/face.hpp"
#include "mhd/direct/scheme.hpp"
#include "tasks/graph.hpp"

namespace vpmhd::mhd {

struct CG : Direct {
  static constexpr const char* name = "cg";
  static constexpr int AUX_D = 0;  // sum_j B_face . A_ij
  static constexpr int AUX_M = 1;  // M_ab = sum_j A_a s_b (Dim x Dim in a 3x3 block)
  template <int Dim> static constexpr int n_aux() { return 10; }

  static std::vector<tasks::TaskGraph::ExtraPass> extra_passes(const PhysicsConfig& cfg) {
    using tasks::TaskType;
    return std::vector<tasks::TaskGraph::ExtraPass>(static_cast<std::size_t>(cfg.cg_iterations),
                                                    {TaskType::cg_self, TaskType::cg_pair, TaskType::cg_ghost});
  }

  template <int Dim>
  static void gradient_ghost(Particles& p, const PhysicsConfig&, std::size_t i) {
    std::fill(&p.aux[i * p.n_aux], &p.aux[i * p.n_aux] + p.n_aux, 0.0);
  }

  template <int Dim, class Passes>
  static void cg_pair_ij(Passes& P, int i, int j, const std::array<double, 3>* sh) {
    Particles& p = P.p;
    double dx[3] = {0, 0, 0}, r2 = 0;
    for (int d = 0; d < Dim; ++d) {
      dx[d] = p.x[d][j] + (sh ? (*sh)[d] : 0.0) - p.x[d][i];
      r2 += dx[d] * dx[d];
    }
    if (r2 >= p.h[i] * p.h[i] && r2 >= p.h[j] * p.h[j]) return;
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
    double* ai = &p.aux[i * p.n_aux];
    double* aj = &p.aux[j * p.n_aux];
    const bool act_i = p.active(i), act_j = p.active(j);
    if (act_i) ai[AUX_D] += flux;
    if (act_j) aj[AUX_D] -= flux;
    // d(flux)/d(grad_b B_a) = A_a s_b / 2 with s = dx/2 from i and -dx/2 from j: the same M.
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) {
        const double m = A[a] * 0.5 * dx[b];
        if (act_i) ai[AUX_M + 3 * a + b] += m;
        if (act_j) aj[AUX_M + 3 * a + b] += m;
      }
  }

  // Minimum-norm change of grad B that cancels the particle's share (one half) of the face
  // divergence, relaxed by one half because the neighbours correct the same faces.
  template <int Dim>
  static void cg_correct(Particles& p, const PhysicsConfig& cfg, std::size_t i) {
    double* ai = &p.aux[i * p.n_aux];
    const double D = ai[AUX_D];
    double m2 = 0;
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) m2 += ai[AUX_M + 3 * a + b] * ai[AUX_M + 3 * a + b];
    const double* q = &p.prim[i * p.n_prim];
    const double bmag = std::sqrt(q[W_BX] * q[W_BX] + q[W_BY] * q[W_BY] + q[W_BZ] * q[W_BZ]);
    const double area = std::pow(p.volume[i], (Dim - 1.0) / Dim);
    if (m2 > 0 && std::fabs(D) > cfg.cg_tolerance * bmag * area) {
      constexpr double relax = 0.5;
      const double c = -relax * 2.0 * D / m2;  // dD = (1/2) <dGrad, M> = -relax D
      const int ng = p.n_grad;
      for (int a = 0; a < Dim; ++a)
        for (int b = 0; b < Dim; ++b) p.grad[(i * ng + W_BX + a) * 3 + b] += c * ai[AUX_M + 3 * a + b];
    }
    std::fill(ai, ai + p.n_aux, 0.0);
  }

  template <int Dim, class Passes, class Cells_, class Task>
  static void extra_task(Passes& P, const Cells_& cs, const Task& t) {
    static constexpr std::array<double, 3> zero{0, 0, 0};
    auto leaf_pair = [&](int a, int b, const std::array<double, 3>* sh) {
      const Cell& A = cs.cells[a];
      const Cell& B = cs.cells[b];
      for (int i = A.first; i < A.first + A.count; ++i)
        for (int j = B.first; j < B.first + B.count; ++j) cg_pair_ij<Dim>(P, i, j, sh);
    };
    switch (t.type) {
      case tasks::TaskType::cg_self:
        walk_self<Dim>(
            cs, t.ci, 1.0,
            [&](int a) {
              const Cell& A = cs.cells[a];
              for (int i = A.first; i < A.first + A.count; ++i)
                for (int j = i + 1; j < A.first + A.count; ++j) cg_pair_ij<Dim>(P, i, j, nullptr);
            },
            [&](int a, int b) { leaf_pair(a, b, &zero); });
        break;
      case tasks::TaskType::cg_pair: {
        const CellPair& pr = cs.pairs[t.pair];
        walk_pair<Dim>(cs, pr.ci, pr.cj, pr.shift, 1.0, [&](int a, int b) { leaf_pair(a, b, &pr.shift); });
        break;
      }
      case tasks::TaskType::cg_ghost:
        P.for_particles(t.ci, [&](int i) { cg_correct<Dim>(P.p, P.cfg, static_cast<std::size_t>(i)); });
        break;
      default: break;
    }
  }
};

}  // namespace vpmhd::mhd
