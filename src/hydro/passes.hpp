#pragma once
// The particle passes of the meshless Godunov method (Hopkins 2015, MNRAS 450, 53; the paper's
// Sec. 2.2-3.1): density and h (Eq. 13), volumes V = 1/omega (Eq. 11), the matrix gradients of
// Eq. 9, effective faces A_ij (Eq. 10) and the face fluxes. Each pass is split into the per-leaf
// kernels that the self and pair tasks call; the ghosts finish what the sums started.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/compensated.hpp"
#include "core/particles.hpp"
#include "boundary/shearing_box.hpp"
#include "geometry/cells.hpp"
#include "geometry/linalg.hpp"
#include "geometry/pairs.hpp"
#include "geometry/walk.hpp"
#include "hydro/config.hpp"
#include "hydro/face.hpp"
#include "hydro/face_batch.hpp"
#include "hydro/slopes.hpp"
#include "kernels/kernels.hpp"

namespace vpmhd {

template <int Dim, class S>
struct Passes {
  Particles& p;
  const Cells& cs;
  const Kernel<Dim>& K;
  const PhysicsConfig& cfg;
  double hcap = 1e300;  // largest h the cell grid can serve this step
  std::atomic<bool>* h_capped = nullptr;
  FaceCounters* counters = nullptr;
  std::int64_t ti_now = 0;  // the integer time this step ends at
  double tick = 0;          // seconds per tick of the current timeline segment
  bool initial = false;     // the start-up evaluations: exchanges recorded, not applied

  static constexpr double Cnu = unit_ball_volume<Dim>();
  // The scheme's field counts, as the pair loops index them (the particles' strides are these:
  // src/time/startup.hpp sets them from the same scheme).
  static constexpr int kPrim = S::n_prim;
  static constexpr int kExtra = S::template n_extra<Dim>();
  static constexpr int kGrad = kPrim + kExtra;

  PairDriver pairs() const { return PairDriver{p, cs, 1.0}; }

  // ---------------------------------------------------------------- density (Eq. 13)
  void density_self(int c) {
    pairs().template self_task<Dim>(
        c, ActiveMask{p},
        [&](int i, int j, const double*, double r2, bool ui, bool uj) { density_ij(i, j, r2, ui, uj); },
        [&](int i) {
          double w, dwr, dwh;
          K.eval(0.0, p.h[i], w, dwr, dwh);
          with_sums(p.compensated, [&](auto add) {
            add(p.omega[i], p.omega_c, i, w);
            add(p.domega_dh[i], p.domega_dh_c, i, dwh);
          });
        });
  }
  void density_pair(const CellPair& pr) {
    pairs().template pair_task<Dim>(pr, ActiveMask{p}, [&](int i, int j, const double*, double r2, bool ui, bool uj) {
      density_ij(i, j, r2, ui, uj);
    });
  }
  inline void density_ij(int i, int j, double r2, bool ai, bool aj) {
    with_sums(p.compensated, [&](auto add) { density_ij(i, j, r2, ai, aj, add); });
  }
  template <class Add>
  inline void density_ij(int i, int j, double r2, bool ai, bool aj, Add add) {
    const double hi = p.h[i], hj = p.h[j];
    const double r = std::sqrt(r2);
    double w, dwr, dwh;
    if (ai && r < hi) {
      K.eval(r, hi, w, dwr, dwh);
      add(p.omega[i], p.omega_c, i, w);
      add(p.domega_dh[i], p.domega_dh_c, i, dwh);
    }
    if (aj && r < hj) {
      K.eval(r, hj, w, dwr, dwh);
      add(p.omega[j], p.omega_c, j, w);
      add(p.domega_dh[j], p.domega_dh_c, j, dwh);
    }
  }

  // omega and its h-derivative of one particle at trial support H, by a walk over the
  // neighbouring top cells (used by the ghost for particles whose h has not converged).
  void density_at(int i, double H, double& om, double& dom) const {
    double sum[2] = {0, 0}, comp[2] = {0, 0};  // omega, d omega / dh
    const int top = find_top(i);
    with_sums(p.compensated, [&](auto add) {
      for (const auto& [c, img] : cs.neighbours[top]) density_point_walk(i, H, c, img.dx, sum, comp, add);
    });
    om = sum[0] + comp[0];
    dom = sum[1] + comp[1];
  }
  int find_top(int i) const {
    // top cells are contiguous and ordered: binary search on first index
    int lo = 0, hi = cs.n_top - 1;
    while (lo < hi) {
      const int mid = (lo + hi + 1) / 2;
      if (cs.cells[mid].first <= i)
        lo = mid;
      else
        hi = mid - 1;
    }
    while (lo > 0 && cs.cells[lo].count == 0) --lo;
    return lo;
  }
  template <class Add>
  void density_point_walk(int i, double H, int c, const std::array<double, 3>& sh, double* sum, double* comp,
                          Add add) const {
    const Cell& C = cs.cells[c];
    if (C.count == 0) return;
    static constexpr double none[3] = {0, 0, 0};
    if (point_box_distance2<Dim>(p, i, none, C, sh.data()) >= H * H) return;
    if (!C.leaf()) {
      for (int o = 0; o < C.n_children; ++o) density_point_walk(i, H, C.child_first + o, sh, sum, comp, add);
      return;
    }
    // The distances first, the kernel on those within H after a branch-free compaction, in
    // the leaf's order (as PairDriver::visit_row does).
    constexpr int kChunk = PairDriver::kRow;
    double r2s[kChunk];
    for (int j0 = C.first; j0 < C.first + C.count; j0 += kChunk) {
      const int n = std::min(kChunk, C.first + C.count - j0);
      int nk = 0;
      for (int k = 0; k < n; ++k) {
        double r2 = 0;
        for (int d = 0; d < Dim; ++d) {
          const double dx = (p.x[d][j0 + k] - p.x[d][i]) + sh[d];
          r2 += dx * dx;
        }
        r2s[nk] = r2;
        nk += static_cast<int>(r2 < H * H);
      }
      for (int m = 0; m < nk; ++m) {
        double w, dwr, dwh;
        K.eval(std::sqrt(r2s[m]), H, w, dwr, dwh);
        add(sum[0], comp, 0, w);
        add(sum[1], comp, 1, dwh);
      }
    }
  }

  // Safeguarded Newton iteration of Eq. 13 on h for one particle; returns iterations used.
  int converge_h(int i) {
    const double N = cfg.n_ngb;
    fold_sums(p.omega, p.omega_c, i, 1);
    fold_sums(p.domega_dh, p.domega_dh_c, i, 1);
    double h = p.h[i], om = p.omega[i], dom = p.domega_dh[i];
    double lo = 0, hi = 1e300;
    int it = 0;
    for (; it < cfg.h_max_iter; ++it) {
      const double hd = std::pow(h, Dim);
      const double f = Cnu * hd * om - N;
      if (std::fabs(f) <= cfg.h_tol * N) break;
      if (f < 0)
        lo = h;
      else
        hi = h;
      if (f < 0 && h >= hcap) {  // cannot grow further on this grid: ask for a rebuild
        if (h_capped) h_capped->store(true, std::memory_order_relaxed);
        p.flags[i] |= 2;
        break;
      }
      const double fp = Cnu * (Dim * hd / h * om + hd * dom);
      double hn = fp > 0 ? h - f / fp : -1.0;
      if (!(hn > lo && hn < hi) || hn > 2 * h || hn < 0.5 * h) {
        if (hi < 1e300 && lo > 0)
          hn = 0.5 * (lo + hi);
        else
          hn = f < 0 ? 1.26 * h : 0.8 * h;
      }
      h = std::min(hn, hcap);
      density_at(i, h, om, dom);
    }
    if (it == cfg.h_max_iter)
      throw std::runtime_error("h iteration did not converge for particle " + std::to_string(p.id[i]) +
                               " (Kernel.h_max_iterations=" + std::to_string(cfg.h_max_iter) + ")");
    p.h[i] = h;
    p.omega[i] = om;
    p.domega_dh[i] = dom;
    return it;
  }

  // ---------------------------------------------------------------- gradients (Eq. 9)
  // A planar flow's zero potentials (S::planar_zero_extras) are left out of the sums, chosen
  // once per task; their gradients stay the +0 they start at, as the sums of zeros would be.
  static constexpr int kPlanarZero = S::template planar_zero_extras<Dim>();
  void gradient_self(int c) {
    if (kPlanarZero > 0 && cfg.planar) return gradient_self_from<kPlanarZero>(c);
    gradient_self_from<0>(c);
  }
  template <int E0>
  void gradient_self_from(int c) {
    pairs().template self_task<Dim>(c, ActiveMask{p}, [&](int i, int j, const double* dx, double r2, bool ui, bool uj) {
      gradient_ij<E0>(i, j, dx, r2, ui, uj);
    });
  }
  void gradient_pair(const CellPair& pr) {
    if (pr.image.transforms) return gradient_pair_seen(pr);
    if (kPlanarZero > 0 && cfg.planar) return gradient_pair_from<kPlanarZero>(pr);
    gradient_pair_from<0>(pr);
  }
  template <int E0>
  void gradient_pair_from(const CellPair& pr) {
    pairs().template pair_task<Dim>(
        pr, ActiveMask{p},
        [&](int i, int j, const double* dx, double r2, bool ui, bool uj) { gradient_ij<E0>(i, j, dx, r2, ui, uj); });
  }
  // Across an image that transforms (the shearing box), each side sees the other's state through it.
  void gradient_pair_seen(const CellPair& pr) {
    pairs().template pair_task<Dim>(pr, ActiveMask{p},
                                    [&](int i, int j, const double* dx, double r2, bool ui, bool uj) {
                                      const SeenNeighbour sj(p, j, pr.image, 1.0), si(p, i, pr.image, -1.0);
                                      gradient_seen(i, j, dx, r2, ui, uj, sj.q, sj.e, si.q, si.e);
                                    });
  }
  template <int E0 = 0>
  inline void gradient_ij(int i, int j, const double* dx, double r2, bool ai, bool aj) {
    const int np = p.n_prim, ne = p.n_extra;
    gradient_seen<E0>(i, j, dx, r2, ai, aj, &p.prim[j * np], p.extra.data() + j * ne, &p.prim[i * np],
                      p.extra.data() + i * ne);
  }
  // qj, ej: j's primitives and potentials as i sees them; qi, ei: i's as j sees them.
  template <int E0 = 0>
  inline void gradient_seen(int i, int j, const double* dx, double r2, bool ai, bool aj, const double* qj,
                            const double* ej, const double* qi, const double* ei) {
    const double hi = p.h[i], hj = p.h[j];
    const double r = std::sqrt(r2);
    // Extrema and reach over every particle sharing a face, for the slope limiter.
    // (Only the primitives are limited, so only theirs are tracked.)
    constexpr int np = kPrim;
    if (ai) {
      p.rmax[i] = std::max(p.rmax[i], r);
      for (int f = 0; f < np; ++f) {
        p.gmin[i * np + f] = std::min(p.gmin[i * np + f], qj[f]);
        p.gmax[i * np + f] = std::max(p.gmax[i * np + f], qj[f]);
      }
    }
    if (aj) {
      p.rmax[j] = std::max(p.rmax[j], r);
      for (int f = 0; f < np; ++f) {
        p.gmin[j * np + f] = std::min(p.gmin[j * np + f], qi[f]);
        p.gmax[j * np + f] = std::max(p.gmax[j * np + f], qi[f]);
      }
    }
    with_sums(p.compensated, [&](auto add) {
      if (ai && r < hi) {
        const double psi = K.W(r, hi) / p.omega[i];  // psi_j(x_i)
        accumulate_moment<E0>(i, dx, psi, qj, ej, 1.0, add);
      }
      if (aj && r < hj) {
        const double psi = K.W(r, hj) / p.omega[j];  // psi_i(x_j)
        accumulate_moment<E0>(j, dx, psi, qi, ei, -1.0, add);
      }
    });
  }
  // E_i += dx dx psi and the raw moments sum (q_j - q_i) dx psi; the T of Eq. 9 is applied in
  // the gradient ghost, once, since it does not depend on j.
  template <int E0, class Add>
  inline void accumulate_moment(int i, const double* dx, double psi, const double* qj, const double* ej, double sign,
                                Add add) {
    const std::size_t e0 = static_cast<std::size_t>(i) * 9, g0 = static_cast<std::size_t>(i) * kGrad * 3;
    double* E = &p.T[e0];
    for (int r = 0; r < Dim; ++r)
      for (int s = 0; s < Dim; ++s) add(E[3 * r + s], p.T_c, e0 + 3 * r + s, dx[r] * dx[s] * psi);
    double* g = &p.grad[g0];
    const double* qi = &p.prim[i * kPrim];
    const double* ei = p.extra.data() + i * kExtra;
    for (int f = 0; f < kPrim; ++f) {
      const double dq = (qj[f] - qi[f]) * psi * sign;
      for (int d = 0; d < Dim; ++d) add(g[3 * f + d], p.grad_c, g0 + 3 * f + d, dq * dx[d]);
    }
    for (int f = E0; f < kExtra; ++f) {
      const double dq = (ej[f] - ei[f]) * psi * sign;
      for (int d = 0; d < Dim; ++d) add(g[3 * (kPrim + f) + d], p.grad_c, g0 + 3 * (kPrim + f) + d, dq * dx[d]);
    }
  }

  // T = E^-1, gradients = T * moments, per-particle slope limiter (Hopkins 2015, Sec. 2.4).
  void finish_gradients(int i) {
    const int ng = p.n_grad;
    fold_sums(p.T, p.T_c, static_cast<std::size_t>(i) * 9, 9);
    fold_sums(p.grad, p.grad_c, static_cast<std::size_t>(i) * ng * 3, static_cast<std::size_t>(ng) * 3);
    double E[9];
    std::copy(&p.T[i * 9], &p.T[i * 9] + 9, E);
    double cond = 0;
    const bool ok = invert_sym<Dim>(E, &p.T[i * 9], cond);
    p.cond[i] = ok ? cond : 1e300;
    p.flags[i] = static_cast<std::uint8_t>((p.flags[i] & ~1u) | ((!ok || cond > cfg.cond_max) ? 1u : 0u));
    const double* T = &p.T[i * 9];
    for (int f = 0; f < ng; ++f) apply_gradient_matrix<Dim>(T, ok, &p.grad[(i * ng + f) * 3]);
    limit_gradients(i);
  }
  void limit_gradients(int i) {
    const int ng = p.n_grad;
    const double reach = 0.5 * p.rmax[i];
    // Only the reconstructed primitives: potentials' gradients define B and stay unlimited.
    for (int f = 0; f < p.n_prim; ++f)
      limit_slope<Dim>(&p.grad[(i * ng + f) * 3], p.prim[i * p.n_prim + f], p.gmin[i * p.n_prim + f],
                       p.gmax[i * p.n_prim + f], reach, limiter_beta(cfg, f));
  }

  // ---------------------------------------------------------------- fluxes (Eq. 10, 26)
  void flux_self(int c) {
    faces([&](auto& fn) { pairs().template self_task<Dim>(c, ActiveMask{p}, fn); });
  }
  void flux_pair(const CellPair& pr) {
    if (pr.image.transforms) return flux_pair_seen(pr);
    faces([&](auto& fn) { pairs().template pair_task<Dim>(pr, ActiveMask{p}, fn); });
  }
  // The faces of one task, in the walk's order, solved in batches where the scheme's faces
  // have a batched form (face_batch.hpp); the exchanges are applied face by face in that order.
  template <class Walk>
  void faces(Walk&& walk) {
    if (!(S::batched_faces && !cfg.mfv && cfg.pairwise_limiter)) {
      auto one = [&](int i, int j, const double* dx, double r2, bool ui, bool uj) { flux_ij(i, j, dx, r2, ui, uj); };
      return walk(one);
    }
    FaceBatch<Dim> b;
    auto batch = [&](int i, int j, const double* dx, double r2, bool ui, bool uj) {
      b.add(i, j, dx, r2, ui, uj);
      if (b.full()) flush_faces(b);
    };
    walk(batch);
    if (b.n) flush_faces(b);
  }
  [[gnu::flatten]] void flush_faces(FaceBatch<Dim>& b) {
    solve_faces(b, p, K, cfg);
    for (int l = 0; l < b.n; ++l) {
      if (b.status[l] == Lane::no_face) continue;
      if (b.status[l] == Lane::scalar) {
        const double dx[3] = {b.dx[0][l], b.dx[1][l], b.dx[2][l]};
        flux_ij(b.i[l], b.j[l], dx, b.r2[l], b.ai[l], b.aj[l]);
        continue;
      }
      FaceFlux ff;
      for (int k = 0; k < N_CONS_MAX; ++k) ff.F[k] = b.F[k][l];
      ff.vsig = b.vsig[l], ff.Bn = b.Bn[l], ff.Bn_own = b.Bn_own[l], ff.psi = b.psi[l];
      const double A[3] = {b.A[0][l], b.A[1][l], b.A[2][l]};
      exchange(b.i[l], b.j[l], b.ai[l], b.aj[l], A, b.amag[l], ff);
    }
    b.n = 0;
  }
  void flux_pair_seen(const CellPair& pr) {
    pairs().template pair_task<Dim>(pr, ActiveMask{p},
                                    [&](int i, int j, const double* dx, double r2, bool ui, bool uj) {
                                      const SeenNeighbour sj(p, j, pr.image, 1.0);
                                      flux_ij<true>(i, j, dx, r2, ui, uj, sj.q, sj.g, &pr.image);
                                    });
  }
  // The face is solved in i's frame, with j as i sees it (qj, gj); across a transforming image j
  // receives the exchange re-expressed in its own frame, which moves by -dv relative to i's: the
  // shearing box's boundary stresses do work there, so the energy exchange is not antisymmetric.
  template <bool Seen = false>
  inline void flux_ij(int i, int j, const double* dx, double r2, bool ai, bool aj, const double* qj = nullptr,
                      const double* gj = nullptr, const Image* img = nullptr) {
    const double r = std::sqrt(r2);
    double Aij[3];
    face_area<Dim>(p, K, i, j, dx, r, Aij);
    double amag2 = 0;
    for (int d = 0; d < Dim; ++d) amag2 += Aij[d] * Aij[d];
    if (!(amag2 > 0)) return;
    const double amag = std::sqrt(amag2);
    FaceFlux ff;
    if constexpr (!Seen) {
      qj = &p.prim[j * p.n_prim];
      gj = &p.grad[j * p.n_grad * 3];
    }
    const bool ok = face_flux<Dim, S>(p, cfg, i, j, dx, r, Aij, amag, qj, gj, ff, counters);
    if (!ok)
      throw std::runtime_error("Riemann solver failed at the face between particles " + std::to_string(p.id[i]) +
                               " and " + std::to_string(p.id[j]) + " even with first-order states");
    exchange<Seen>(i, j, ai, aj, Aij, amag, ff, img);
  }
  template <bool Seen = false>
  inline void exchange(int i, int j, bool ai, bool aj, const double* Aij, double amag, const FaceFlux& ff,
                       const Image* img = nullptr) {
    // An inactive particle banks its share until its own kick, so mixed bins stay conservative.
    const double dt_pair = exchange_window(i, j);
    constexpr int nc = S::n_cons;  // = p.n_cons
    const double* Fj = ff.F;
    double Fseen[N_CONS_MAX];
    if constexpr (Seen) {
      std::copy(ff.F, ff.F + nc, Fseen);
      const double back[3] = {-img->dv[0], -img->dv[1], -img->dv[2]};
      boost_conserved(Fseen, back);
      if (nc > C_VBZ)
        for (int d = 0; d < 3; ++d) Fseen[C_VBX + d] -= ff.Bn * back[d];
      Fj = Fseen;
    }
    with_sums(p.compensated, [&](auto add) {
      auto& si = ai ? p.dcons : p.pending;
      auto& sj = aj ? p.dcons : p.pending;
      auto& ci = ai ? p.dcons_c : p.pending_c;
      auto& cj = aj ? p.dcons_c : p.pending_c;
      const std::size_t i0 = static_cast<std::size_t>(i) * nc, j0 = static_cast<std::size_t>(j) * nc;
      for (int k = 0; k < nc; ++k) {
        const double F = ff.F[k] * amag * dt_pair;
        add(si[i0 + k], ci, i0 + k, -F);
        add(sj[j0 + k], cj, j0 + k, Seen ? Fj[k] * amag * dt_pair : F);
      }
      // The rate at this evaluation, for the predicted states and drift velocities of the step
      // each active side starts now.
      if (ai)
        for (int k = 0; k < nc; ++k) add(p.rate[i0 + k], p.rate_c, i0 + k, -(ff.F[k] * amag));
      if (aj)
        for (int k = 0; k < nc; ++k) add(p.rate[j0 + k], p.rate_c, j0 + k, Fj[k] * amag);
    });
    // Inactive particles keep the largest signal speed seen since their step began, so that a
    // shock arriving meanwhile sets their next step; waking them before their step ends is the
    // limiter's, from the neighbours' bins (src/time/bins.hpp; Saitoh & Makino 2009).
    p.vsig[i] = std::max(p.vsig[i], ff.vsig);
    p.vsig[j] = std::max(p.vsig[j], ff.vsig);
    p.min_ngb_bin[i] = std::min(p.min_ngb_bin[i], p.bin[j]);
    p.min_ngb_bin[j] = std::min(p.min_ngb_bin[j], p.bin[i]);
    S::template face_sources<Dim>(p, i, j, Aij, amag, ff);
  }

  // The weight of this evaluation's flux in the pair's exchange. The window W is the time since
  // the pair was last evaluated: the later of the two step starts (a smaller-bin partner
  // evaluates it every one of its steps). Half of each exchange waits for the next step's first
  // kick, which gives the trapezoid rule only while W stays the same; where it changes from
  // W_prev, the half applied last time covered W_prev/2 of a window that is W long, and
  // F (3W - W_prev)/2 makes it up with this evaluation's flux, so the exchange stays second order
  // in time (docs/method.md). W_prev is the pair's previous window: back to the later of the two
  // particles' step boundaries before this window began. The weight is kept at W/2 or more, so
  // that a particle woken early by a shock never takes the new flux back.
  double exchange_window(int i, int j) const {
    const std::int64_t start = std::max(p.ti_begin[i], p.ti_begin[j]);
    const double w = static_cast<double>(ti_now - start) * tick;
    if (initial || !(w > 0)) return w;
    auto back = [&](int k) {
      return p.ti_begin[k] == start ? p.dt_prev[k] : static_cast<double>(start - p.ti_begin[k]) * tick;
    };
    const double w_prev = std::min(back(i), back(j));
    return std::max(w + 0.5 * (w - w_prev), 0.5 * w);
  }

  // ---------------------------------------------------------------- per-cell tasks
  // The active particles of a top cell (per-cell tasks update only those).
  template <class Fn>
  void for_particles(int top, Fn&& fn) {
    const Cell& C = cs.cells[top];
    for (int i = C.first; i < C.first + C.count; ++i)
      if (p.active(i)) fn(i);
  }
  double dt_own(int i) const { return static_cast<double>(ti_now - p.ti_begin[i]) * tick; }
};

}  // namespace vpmhd
