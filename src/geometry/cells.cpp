#include "geometry/cells.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace vpmhd {

namespace {

// Split cell `ci` into 2^dim children at its geometric centre, reordering the particles in
// `order` so that each child is contiguous.
void split_recursive(Cells& cs, int ci, const Particles& p, std::vector<std::uint32_t>& order, std::array<double, 3> lo,
                     std::array<double, 3> hi, int dim, int split_size) {
  Cell c = cs.cells[ci];
  if (c.count <= split_size || c.depth > 40) return;
  const int nch = 1 << dim;
  std::array<double, 3> mid{};
  for (int d = 0; d < 3; ++d) mid[d] = 0.5 * (lo[d] + hi[d]);
  auto octant = [&](std::uint32_t k) {
    int o = 0;
    for (int d = 0; d < dim; ++d)
      if (p.x[d][k] >= mid[d]) o |= 1 << d;
    return o;
  };
  std::array<int, 8> counts{};
  for (int k = c.first; k < c.first + c.count; ++k) counts[octant(order[k])]++;
  std::array<int, 8> start{};
  for (int o = 1; o < nch; ++o) start[o] = start[o - 1] + counts[o - 1];
  std::vector<std::uint32_t> tmp(c.count);
  std::array<int, 8> pos = start;
  for (int k = c.first; k < c.first + c.count; ++k) {
    const std::uint32_t id = order[k];
    tmp[pos[octant(id)]++] = id;
  }
  std::copy(tmp.begin(), tmp.end(), order.begin() + c.first);
  const int first_child = static_cast<int>(cs.cells.size());
  cs.cells[ci].child_first = first_child;
  cs.cells[ci].n_children = nch;
  for (int o = 0; o < nch; ++o) {
    Cell ch;
    ch.first = c.first + start[o];
    ch.count = counts[o];
    ch.depth = c.depth + 1;
    ch.top = c.top;
    cs.cells.push_back(ch);
  }
  for (int o = 0; o < nch; ++o) {
    std::array<double, 3> clo = lo, chi = hi;
    for (int d = 0; d < dim; ++d) {
      if (o & (1 << d))
        clo[d] = mid[d];
      else
        chi[d] = mid[d];
    }
    split_recursive(cs, first_child + o, p, order, clo, chi, dim, split_size);
  }
}

}  // namespace

namespace {

// Top cells as many as the target occupancy asks for, but never narrower than the reach.
void choose_grid(Cells& cs, const Box& box, std::size_t n, double reach, int target) {
  const int dim = box.dim;
  const double npart = static_cast<double>(std::max<std::size_t>(n, 1));
  const double vol = box.L[0] * (dim > 1 ? box.L[1] : 1.0) * (dim > 2 ? box.L[2] : 1.0);
  const double want_width = std::pow(vol * std::max(target, 1) / npart, 1.0 / dim);
  for (int d = 0; d < 3; ++d) {
    if (d >= dim) {
      cs.n[d] = 1;
      cs.width[d] = box.L[d];
      continue;
    }
    const int by_reach = static_cast<int>(std::floor(box.L[d] / reach));
    const int by_target = std::max(1, static_cast<int>(std::floor(box.L[d] / want_width)));
    cs.n[d] = std::min(by_reach, std::max(by_target, 2));
    if (cs.n[d] < 2)
      throw std::runtime_error("box side " + std::to_string(box.L[d]) + " along axis " + std::to_string(d) +
                               " is shorter than twice the kernel reach " + std::to_string(reach) +
                               ": use more particles or a larger box");
    cs.width[d] = box.L[d] / cs.n[d];
  }
  cs.n_top = cs.n[0] * cs.n[1] * cs.n[2];
  cs.lo = box.lo;
}

// Counting sort into top cells, then the tree of each; returns the permutation it implies.
std::vector<std::uint32_t> sort_into_cells(Cells& cs, const Particles& p, int dim, int split_size) {
  std::vector<int> cell_of(p.n);
  std::vector<int> counts(cs.n_top, 0);
  for (std::size_t i = 0; i < p.n; ++i) {
    cell_of[i] = top_cell_of(cs, p, i, dim);
    counts[cell_of[i]]++;
  }
  std::vector<int> start(cs.n_top + 1, 0);
  for (int c = 0; c < cs.n_top; ++c) start[c + 1] = start[c] + counts[c];
  std::vector<std::uint32_t> order(p.n);
  {
    std::vector<int> pos(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < p.n; ++i) order[pos[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }
  cs.cells.resize(cs.n_top);
  for (int c = 0; c < cs.n_top; ++c) {
    cs.cells[c].first = start[c];
    cs.cells[c].count = counts[c];
    cs.cells[c].top = c;
  }
  for (int c = 0; c < cs.n_top; ++c) {
    std::array<int, 3> ijk{c % cs.n[0], (c / cs.n[0]) % cs.n[1], c / (cs.n[0] * cs.n[1])};
    std::array<double, 3> lo{}, hi{};
    for (int d = 0; d < 3; ++d) {
      lo[d] = cs.lo[d] + ijk[d] * cs.width[d];
      hi[d] = lo[d] + cs.width[d];
    }
    split_recursive(cs, c, p, order, lo, hi, dim, split_size);
  }
  return order;
}

// Unordered neighbour pairs: offsets in the positive half-space of {-1,0,1}^dim, each paired
// with a distinct (cell, image); with >= 2 cells per side no pair appears twice.
void build_pairs(Cells& cs, const Box& box) {
  const int dim = box.dim;
  std::vector<std::array<int, 3>> offsets;
  for (int oz = (dim > 2 ? -1 : 0); oz <= (dim > 2 ? 1 : 0); ++oz)
    for (int oy = (dim > 1 ? -1 : 0); oy <= (dim > 1 ? 1 : 0); ++oy)
      for (int ox = -1; ox <= 1; ++ox) {
        const std::array<int, 3> o{ox, oy, oz};
        // lexicographically positive: first non-zero component from the last axis is > 0
        int s = 0;
        for (int d = 2; d >= 0 && s == 0; --d) s = o[d];
        if (s > 0) offsets.push_back(o);
      }
  cs.neighbours.assign(cs.n_top, {});
  for (int c = 0; c < cs.n_top; ++c) cs.neighbours[c].push_back({c, Image{}});
  for (int c = 0; c < cs.n_top; ++c) {
    std::array<int, 3> ijk{c % cs.n[0], (c / cs.n[0]) % cs.n[1], c / (cs.n[0] * cs.n[1])};
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      std::array<int, 3> nb{};
      Image img;
      for (int d = 0; d < 3; ++d) nb[d] = periodic_image(ijk[d] + offsets[k][d], cs.n[d], box.L[d], img.dx[d]);
      shear_image(box.shear, img);
      const int cj = cs.top_index(nb);
      cs.pairs.push_back({c, cj, img, static_cast<int>(k)});
      cs.neighbours[c].push_back({cj, img});
      Image back = img;
      for (int d = 0; d < 3; ++d) back.dx[d] = -img.dx[d], back.dv[d] = -img.dv[d], back.dA[d] = -img.dA[d];
      cs.neighbours[cj].push_back({c, back});
    }
  }
}

}  // namespace

int top_cell_of(const Cells& cs, const Particles& p, std::size_t i, int dim) {
  std::array<int, 3> c{0, 0, 0};
  for (int d = 0; d < dim; ++d) {
    const int k = static_cast<int>(std::floor((p.x[d][i] - cs.lo[d]) / cs.width[d]));
    c[d] = std::clamp(k, 0, cs.n[d] - 1);
  }
  return cs.top_index(c);
}

Cells cell_grid(const Box& box, std::size_t n_grid, double reach, int target) {
  Cells cs;
  choose_grid(cs, box, n_grid, reach, target);
  build_pairs(cs, box);
  return cs;
}

Cells build_cells(Particles& p, const Box& box, double reach, int target, int split_size, std::size_t n_grid) {
  Cells cs;
  choose_grid(cs, box, n_grid > 0 ? n_grid : p.n, reach, target);
  p.permute(sort_into_cells(cs, p, box.dim, split_size));
  build_pairs(cs, box);
  for (int c = 0; c < cs.n_top; ++c) refresh_cell_bounds(cs, c, p, box.dim);
  return cs;
}

namespace {
void refresh_recursive(Cells& cs, int ci, const Particles& p, int dim) {
  Cell& c = cs.cells[ci];
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  double hmax = 0;
  if (c.leaf()) {
    for (int k = c.first; k < c.first + c.count; ++k) {
      for (int d = 0; d < dim; ++d) {
        lo[d] = std::min(lo[d], p.x[d][k]);
        hi[d] = std::max(hi[d], p.x[d][k]);
      }
      hmax = std::max(hmax, p.h[k]);
    }
  } else {
    for (int o = 0; o < c.n_children; ++o) {
      const int ch = c.child_first + o;
      refresh_recursive(cs, ch, p, dim);
      const Cell& cc = cs.cells[ch];
      if (cc.count == 0) continue;
      for (int d = 0; d < dim; ++d) {
        lo[d] = std::min(lo[d], cc.lo[d]);
        hi[d] = std::max(hi[d], cc.hi[d]);
      }
      hmax = std::max(hmax, cc.hmax);
    }
  }
  for (int d = dim; d < 3; ++d) {
    lo[d] = 0;
    hi[d] = 0;
  }
  Cell& cw = cs.cells[ci];
  cw.lo = lo;
  cw.hi = hi;
  cw.hmax = hmax;
}
}  // namespace

void shear_images(Cells& cells, const ShearingBox& sb) {
  for (auto& pr : cells.pairs) shear_image(sb, pr.image);
  for (auto& list : cells.neighbours)
    for (auto& entry : list) shear_image(sb, entry.second);
}

void refresh_cell_bounds(Cells& cells, int top, const Particles& p, int dim) { refresh_recursive(cells, top, p, dim); }

void mark_active_cells(Cells& cs, const Particles& p) {
  cs.has_active.assign(cs.cells.size(), 0);
  // Children follow their parent in Cells::cells, so a backward sweep sees them first.
  for (std::size_t c = cs.cells.size(); c-- > 0;) {
    const Cell& C = cs.cells[c];
    char any = 0;
    if (C.leaf())
      for (int i = C.first; i < C.first + C.count; ++i) any |= static_cast<char>(p.active(i));
    else
      for (int o = 0; o < C.n_children; ++o) any |= cs.has_active[C.child_first + o];
    cs.has_active[c] = any;
  }
}

}  // namespace vpmhd
