#pragma once
// Tree walks behind the self and pair tasks: recurse into sub-cell pairs and prune those
// whose bounding boxes are farther apart than the larger support radius inside them.
#include <algorithm>
#include <array>
#include <cmath>

#include "geometry/cells.hpp"

namespace vpmhd {

// f(cell) on a cell and every cell of its tree, parent before children (the order in which
// the halo exchanges pack and unpack a tree's bounds).
template <class F>
void visit_tree(const Cells& cs, int c, F&& f) {
  f(c);
  const Cell& C = cs.cells[c];
  if (!C.leaf())
    for (int o = 0; o < C.n_children; ++o) visit_tree(cs, C.child_first + o, f);
}

template <int Dim>
inline double box_distance2(const Cell& a, const Cell& b, const std::array<double, 3>& shift) {
  double d2 = 0;
  for (int d = 0; d < Dim; ++d) {
    const double gap = std::max(a.lo[d] - (b.hi[d] + shift[d]), (b.lo[d] + shift[d]) - a.hi[d]);
    if (gap > 0) d2 += gap * gap;
  }
  return d2;
}

// Squared distance from particle k, moved by `kshift`, to cell C's bounding box moved by
// `cshift`. Each side is rounded as a pair's separation is (x_j + shift, then minus x_i), so the
// distance never exceeds that separation in floating point either: a prune by it drops no pair.
template <int Dim>
inline double point_box_distance2(const Particles& p, int k, const double* kshift, const Cell& C,
                                  const double* cshift) {
  double d2 = 0;
  for (int d = 0; d < Dim; ++d) {
    const double x = p.x[d][k] + kshift[d];
    const double gap = std::max((C.lo[d] + cshift[d]) - x, x - (C.hi[d] + cshift[d]));
    if (gap > 0) d2 += gap * gap;
  }
  return d2;
}

// f(cell_a, cell_b) is called on leaf pairs that may interact; `extra` widens the reach
// (used by the density pass, whose h may still grow).
template <int Dim, class F>
void walk_pair(const Cells& cs, int a, int b, const std::array<double, 3>& shift, double extra, F&& f) {
  const Cell& ca = cs.cells[a];
  const Cell& cb = cs.cells[b];
  if (ca.count == 0 || cb.count == 0) return;
  const double reach = std::max(ca.hmax, cb.hmax) * extra;
  if (box_distance2<Dim>(ca, cb, shift) > reach * reach) return;
  if (ca.leaf() && cb.leaf()) {
    f(a, b);
    return;
  }
  // Open the larger (or the only splittable) cell, so that leaf pairs stay balanced.
  const bool open_a = !ca.leaf() && (cb.leaf() || ca.count >= cb.count);
  if (open_a) {
    for (int o = 0; o < ca.n_children; ++o) walk_pair<Dim>(cs, ca.child_first + o, b, shift, extra, f);
  } else {
    for (int o = 0; o < cb.n_children; ++o) walk_pair<Dim>(cs, a, cb.child_first + o, shift, extra, f);
  }
}

// fself(cell) on leaves, fpair(cell_a, cell_b) on distinct leaf pairs within a cell (no shift).
template <int Dim, class FS, class FP>
void walk_self(const Cells& cs, int a, double extra, FS&& fself, FP&& fpair) {
  const Cell& ca = cs.cells[a];
  if (ca.count == 0) return;
  if (ca.leaf()) {
    fself(a);
    return;
  }
  static constexpr std::array<double, 3> zero{0, 0, 0};
  for (int o = 0; o < ca.n_children; ++o) {
    walk_self<Dim>(cs, ca.child_first + o, extra, fself, fpair);
    for (int q = o + 1; q < ca.n_children; ++q)
      walk_pair<Dim>(cs, ca.child_first + o, ca.child_first + q, zero, extra, fpair);
  }
}

}  // namespace vpmhd
