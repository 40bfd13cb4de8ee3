#pragma once
// The cell decomposition of SWIFT (Schaller et al. 2016, Sec. 2): a periodic top-level grid of
// cells no smaller than the largest search radius, each split into a 2^Dim tree until a leaf
// holds at most Runtime.cell_split_size particles. Pair tasks act on neighbouring top cells and
// recurse down the trees, pruning sub-cell pairs whose bounding boxes are out of reach.
#include <array>
#include <cstdint>
#include <vector>

#include "boundary/image.hpp"
#include "boundary/shearing_box.hpp"
#include "core/particles.hpp"

namespace vpmhd {

struct Box {
  std::array<double, 3> L{1, 1, 1};
  int dim = 3;
  // The lower corner in particle coordinates. A run stores positions about the box centre
  // (lo = -L/2, centre_box in time/startup.hpp): both halves then have the same spacing of
  // representable numbers, so the reflection x -> -x through the centre is exact in floating
  // point and a symmetric problem stays symmetric up to the order of its sums. Snapshots, ICs and
  // the user see [0, L).
  std::array<double, 3> lo{0, 0, 0};
  ShearingBox shear;  // off unless the scene is a shearing box
};

struct Cell {
  int first = 0, count = 0;  // particle range [first, first+count)
  int depth = 0;
  int top = 0;           // index of its top-level cell
  int child_first = -1;  // children are contiguous in Cells::cells; -1 for a leaf
  int n_children = 0;
  std::array<double, 3> lo{}, hi{};  // bounding box of its particles (refreshed after the drift)
  double hmax = 0;                   // largest support radius inside (refreshed by drift and ghost)
  int owner = 0;                     // the rank that updates its particles (top cells)
  bool leaf() const { return child_first < 0; }
};

// An unordered neighbouring pair of top cells. `image` brings cj's particles next to ci across
// a box boundary (src/boundary/image.hpp).
struct CellPair {
  int ci, cj;
  Image image;
  int offset_class;  // which of the (3^Dim - 1)/2 offsets produced it (used to colour tasks)
};

struct Cells {
  std::array<int, 3> n{1, 1, 1};  // top cells per dimension
  std::array<double, 3> width{1, 1, 1};
  std::array<double, 3> lo{0, 0, 0};  // the box's lower corner (Box::lo)
  int n_top = 0;
  std::vector<Cell> cells;  // top cells first, then all sub-cells
  std::vector<CellPair> pairs;
  // For each top cell: the top cells within reach (itself included) with their shifts, used by
  // the ghost to redo the density of particles whose h has not converged.
  std::vector<std::vector<std::pair<int, Image>>> neighbours;
  // While a step's graph runs with only some particles active: per cell, whether it holds one
  // (Engine::step marks them). The pair driver skips leaves without; empty, none is skipped.
  std::vector<char> has_active;

  int top_index(const std::array<int, 3>& c) const { return (c[2] * n[1] + c[1]) * n[0] + c[0]; }
};

// f(i) for every particle of the top cells `own` marks (every top cell when `own` is empty).
template <class F>
void for_own_particles(const Cells& cs, const std::vector<char>& own, F&& f) {
  for (int c = 0; c < cs.n_top; ++c)
    if (own.empty() || own[c])
      for (int i = cs.cells[c].first; i < cs.cells[c].first + cs.cells[c].count; ++i) f(i);
}

// Sort the particles into cells (they are permuted in place, stably) and build the trees.
// `reach` is the largest search radius any interaction may need before the next rebuild;
// `target` the wanted particles per top cell, of `n_grid` particles in all (0: p.n; with ranks,
// the count over all of them, so that every rank draws the same grid); throws if the box cannot
// hold 2 cells per side.
Cells build_cells(Particles& p, const Box& box, double reach, int target, int split_size, std::size_t n_grid = 0);
// The top grid and its pairs alone, as build_cells would draw it for n_grid particles.
Cells cell_grid(const Box& box, std::size_t n_grid, double reach, int target);
// The top cell that holds position i.
int top_cell_of(const Cells& cs, const Particles& p, std::size_t i, int dim);

// Fill the shearing box's transforms into every image of restored cells (the checkpoint keeps
// their offsets and velocity jumps, the box its parameters).
void shear_images(Cells& cells, const ShearingBox& sb);

// Recompute the bounding boxes and hmax of a top cell's tree from its particles.
void refresh_cell_bounds(Cells& cells, int top, const Particles& p, int dim);

// Cells::has_active from the particles' active flags (Particles::active), the ones the pair
// loops' ActiveMask reads, so that a leaf marked idle would have visited no pair.
void mark_active_cells(Cells& cs, const Particles& p);

}  // namespace vpmhd
