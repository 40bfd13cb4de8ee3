#pragma once
// The one pair driver behind every neighbour pass (density, gradients, the scheme passes,
// fluxes, the time-step limiter): the tree walk of a self or pair task down to leaf pairs, the
// image of the neighbour across a boundary, the distance and cut-off, and which side of a pair
// may be updated. A pass supplies only what happens for one pair (and, for sums that include
// the particle itself, one self term), so "update only local/active particles" and boundary
// images are decided here and nowhere else.
#include <algorithm>
#include <array>
#include <type_traits>

#include "core/particles.hpp"
#include "geometry/cells.hpp"
#include "geometry/pair_counts.hpp"
#include "geometry/walk.hpp"

namespace vpmhd {

// Which particles a pass may write: the active ones (every pass of a step) ...
struct ActiveMask {
  const Particles& p;
  bool operator()(int i) const { return p.active(i); }
};
// ... or those flagged in a per-particle list (the limiter's sweeps).
struct FlagMask {
  const char* flag;
  bool operator()(int i) const { return flag[i] != 0; }
};

struct NoSelfTerm {
  void operator()(int) const {}
};

// The pairs of one row that are within reach, packed in the order the driver visits them:
// particle i against j[0, n), with dx = x_j (imaged) - x_i (components 0 to Dim - 1). A pass
// that takes a whole row can keep i's sums in registers and evaluate i's side over the row in
// one loop; the terms reach every sum in the order of the pair-by-pair visit (i's own in the
// row's order, each j's once).
struct PairRow {
  static constexpr int kMax = 64;  // PairDriver::kRow
  int i = 0;
  bool ui = false;
  int n = 0;
  int j[kMax];
  bool uj[kMax];
  double r2[kMax];
  double dx[3][kMax];
};

// Pairs within reach * max(h_i, h_j) of which at least one side may be updated:
// fn(i, j, dx, r2, update_i, update_j), dx = x_j (imaged) - x_i.
struct PairDriver {
  const Particles& p;
  const Cells& cs;
  double reach = 1.0;

  template <int Dim, class Mask, class Fn>
  inline void visit(int i, int j, const double* shift, const Mask& upd, Fn& fn) const {
    double dx[3] = {0, 0, 0}, r2 = 0;
    for (int d = 0; d < Dim; ++d) {
      dx[d] = (p.x[d][j] - p.x[d][i]) + shift[d];
      r2 += dx[d] * dx[d];
    }
    const bool ui = upd(i), uj = upd(j);
    if (!ui && !uj) return;
    const double cut = reach * std::max(p.h[i], p.h[j]);
    if (r2 >= cut * cut) return;
    fn(i, j, dx, r2, ui, uj);
  }

  // A leaf with no particle the step's mask may update (Cells::has_active): a pair of two such
  // leaves, or a self task of one, would reject every candidate, so it is not visited. With
  // individual time steps most leaves of an active top cell are such.
  template <class Mask>
  bool idle(const Mask&, int c) const {
    if constexpr (std::is_same_v<Mask, ActiveMask>)
      return !cs.has_active.empty() && !cs.has_active[c];
    else
      return false;
  }

  // Row i against the candidates js[0, n), n <= kRow: every distance is taken first and the
  // pairs within reach are kept by a branch-free compaction, then visited in the order of js.
  // Once the initial lattice is gone, whether a candidate is within reach is a coin toss, and
  // a mispredicted branch per candidate cost more than the distances (docs/performance.md,
  // "Branch-free cut-offs"). A pass that takes whole rows (fn.row, see PairRow) gets the pairs
  // kept, packed, in the same order.
  static constexpr int kRow = PairRow::kMax;

  template <int Dim, class Mask, class Fn>
  inline void visit_row(int i, const int* js, int n, const double* shift, const Mask& upd, Fn& fn) const {
    double dxs[3][kRow], r2s[kRow];
    int keep[kRow];
    const bool ui = upd(i);
    const double hi = p.h[i];
    int nk = 0;
    for (int k = 0; k < n; ++k) {
      const int j = js[k];
      double r2 = 0;
      for (int d = 0; d < Dim; ++d) {
        dxs[d][k] = (p.x[d][j] - p.x[d][i]) + shift[d];
        r2 += dxs[d][k] * dxs[d][k];
      }
      r2s[k] = r2;
      const double cut = reach * std::max(hi, p.h[j]);
      keep[nk] = k;
      nk += static_cast<int>((ui | upd(j)) & (r2 < cut * cut));
    }
    // A pass that counts (fn.candidates, as a test does) sees what the row tested and kept.
    if constexpr (requires { fn.candidates(n, nk); }) fn.candidates(n, nk);
    if constexpr (pair_counts::on) pair_counts::row(n, nk);
    if constexpr (requires(const PairRow& r) { fn.row(r); }) {
      PairRow row;
      row.i = i;
      row.ui = ui;
      row.n = nk;
      for (int m = 0; m < nk; ++m) {
        const int k = keep[m];
        row.j[m] = js[k];
        row.uj[m] = upd(js[k]);
        row.r2[m] = r2s[k];
        for (int d = 0; d < Dim; ++d) row.dx[d][m] = dxs[d][k];
      }
      if (nk > 0) fn.row(row);
    } else {
      for (int m = 0; m < nk; ++m) {
        const int k = keep[m];
        double dx[3] = {0, 0, 0};
        for (int d = 0; d < Dim; ++d) dx[d] = dxs[d][k];
        fn(i, js[k], dx, r2s[k], ui, upd(js[k]));
      }
    }
  }

  // Two leaves of up to Runtime.cell_split_size particles each: most of their |A| x |B|
  // candidates are out of reach, since an interacting i lies within reach * max(h_i, hmax_B) of
  // B's box (and j of A's). The rows and columns that cannot interact are dropped first; the
  // pairs left are visited in the order of the full double loop, so every sum is unchanged.
  template <int Dim, class Mask, class Fn>
  void leaf_pair(int a, int b, const Image& img, const Mask& upd, Fn& fn) const {
    if (idle(upd, a) && idle(upd, b)) return;
    const Cell& A = cs.cells[a];
    const Cell& B = cs.cells[b];
    const double* sh = img.dx.data();
    static constexpr double none[3] = {0, 0, 0};
    if (A.count > kRow || B.count > kRow) {  // a leaf that could not be split further: the plain loop
      for (int i = A.first; i < A.first + A.count; ++i)
        for (int j = B.first; j < B.first + B.count; ++j) visit<Dim>(i, j, sh, upd, fn);
      return;
    }
    int cols[kRow];
    int nc = 0;
    for (int j = B.first; j < B.first + B.count; ++j) {
      const double R = reach * std::max(p.h[j], A.hmax);
      cols[nc] = j;
      nc += static_cast<int>(point_box_distance2<Dim>(p, j, sh, A, none) < R * R);
    }
    if (nc == 0) return;
    int rows[kRow];
    int nr = 0;
    for (int i = A.first; i < A.first + A.count; ++i) {
      const double R = reach * std::max(p.h[i], B.hmax);
      rows[nr] = i;
      nr += static_cast<int>(point_box_distance2<Dim>(p, i, none, B, sh) < R * R);
    }
    if constexpr (pair_counts::on) pair_counts::window<Dim>(p, A, B, sh, rows, nr, cols, nc, reach);
    for (int m = 0; m < nr; ++m) visit_row<Dim>(rows[m], cols, nc, sh, upd, fn);
  }

  // Self terms come first in each row, so that every sum is taken in the same order as a
  // brute-force loop over i and then j > i.
  template <int Dim, class Mask, class Fn, class SelfFn>
  void leaf_self(int a, const Mask& upd, Fn& fn, SelfFn& self) const {
    static constexpr double zero[3] = {0, 0, 0};
    if (idle(upd, a)) return;
    const Cell& A = cs.cells[a];
    if (A.count > kRow) {
      for (int i = A.first; i < A.first + A.count; ++i) {
        if (upd(i)) self(i);
        for (int j = i + 1; j < A.first + A.count; ++j) visit<Dim>(i, j, zero, upd, fn);
      }
      return;
    }
    int js[kRow];
    for (int k = 0; k < A.count; ++k) js[k] = A.first + k;
    for (int k = 0; k < A.count; ++k) {
      const int i = A.first + k;
      if (upd(i)) self(i);
      visit_row<Dim>(i, js + k + 1, A.count - k - 1, zero, upd, fn);
    }
  }

  // Every interacting pair inside top cell c.
  template <int Dim, class Mask, class Fn, class SelfFn = NoSelfTerm>
  void self_task(int c, const Mask& upd, Fn&& fn, SelfFn&& self = {}) const {
    static const Image none{};
    walk_self<Dim>(
        cs, c, reach, [&](int a) { leaf_self<Dim>(a, upd, fn, self); },
        [&](int a, int b) { leaf_pair<Dim>(a, b, none, upd, fn); });
  }

  // Every interacting pair between the two top cells of a neighbouring pair.
  template <int Dim, class Mask, class Fn>
  void pair_task(const CellPair& pr, const Mask& upd, Fn&& fn) const {
    walk_pair<Dim>(cs, pr.ci, pr.cj, pr.image.dx, reach,
                   [&](int a, int b) { leaf_pair<Dim>(a, b, pr.image, upd, fn); });
  }
};

}  // namespace vpmhd
