// How many candidates the pair driver tests for each pair it keeps (docs/performance.md,
// "Candidates per neighbour pair"): the leaf loops' box filters are what keep most of the
// particles of two neighbouring leaves from ever having their separation taken. Losing them
// would still give every sum right (tests/test_kernels.cpp checks the pairs), only slower, so
// the count itself is pinned here.
#include <catch2/catch.hpp>

#include <algorithm>

#include "geometry/pairs.hpp"
#include "harness.hpp"

using namespace vpmhd;

namespace {

struct Tally {
  long* tested;
  long* kept;
  void operator()(int, int, const double*, double, bool, bool) const { ++*kept; }
  void candidates(int n, int) const { *tested += n; }
};

template <int Dim>
struct Counts {
  long candidates = 0, kept = 0, leaf_loops = 0, brute = 0;
};

// The run's cells (Runtime.task_size 256, Runtime.cell_split_size 32) over a disordered lattice
// at the dimension's default neighbour number, every particle active.
template <int Dim>
Counts<Dim> count(int n) {
  auto parts = test::disordered_set<Dim>(n, 0.45, 19, default_neighbours<Dim>());
  double hmax = 0;
  for (std::size_t i = 0; i < parts.n; ++i) hmax = std::max(hmax, parts.h[i]);
  Box box;
  box.dim = Dim;
  const Cells cs = build_cells(parts, box, 1.15 * hmax, 256, 32);
  const Particles& p = parts;
  Counts<Dim> c;
  const PairDriver drv{p, cs, 1.0};
  const ActiveMask upd{p};
  const Tally t{&c.candidates, &c.kept};
  for (int top = 0; top < cs.n_top; ++top) {
    drv.self_task<Dim>(top, upd, t);
    // What the leaf loops would test without their filters: every pair of the leaves walked.
    walk_self<Dim>(
        cs, top, 1.0, [&](int a) { c.leaf_loops += long(cs.cells[a].count) * (cs.cells[a].count - 1) / 2; },
        [&](int a, int b) { c.leaf_loops += long(cs.cells[a].count) * cs.cells[b].count; });
  }
  for (const CellPair& pr : cs.pairs) {
    drv.pair_task<Dim>(pr, upd, t);
    walk_pair<Dim>(cs, pr.ci, pr.cj, pr.image.dx, 1.0,
                   [&](int a, int b) { c.leaf_loops += long(cs.cells[a].count) * cs.cells[b].count; });
  }
  test::brute_force_pairs<Dim>(p, [&](int, int, const auto&, double) { ++c.brute; });
  return c;
}

}  // namespace

TEST_CASE("the leaf loops test few candidates per pair within reach", "[unit][kernels]") {
  // Bounds: a tenth above the counts of these sets (2D 2.26, 3D 2.95 per pair); a whole run of
  // orszag_tang_2d at 128^2 counts 2.35. Without the box filters the same leaves would test 7.0
  // (2D) and 6.3 (3D) per pair, more than one and a half times the bounds, so they fail if the
  // filters are lost.
  const auto c2 = count<2>(64);
  const auto c3 = count<3>(16);
  const double per2 = double(c2.candidates) / c2.kept, per3 = double(c3.candidates) / c3.kept;
  INFO("2D: " << c2.candidates << " candidates, " << c2.kept << " pairs (" << per2 << " per pair), " << c2.leaf_loops
              << " in the unfiltered leaf loops; 3D: " << c3.candidates << ", " << c3.kept << " (" << per3 << "), "
              << c3.leaf_loops);
  CHECK(c2.kept == c2.brute);
  CHECK(c3.kept == c3.brute);
  CHECK(per2 < 2.5);
  CHECK(per3 < 3.25);
  CHECK(double(c2.leaf_loops) / c2.kept > 1.5 * 2.5);
  CHECK(double(c3.leaf_loops) / c3.kept > 1.5 * 3.25);
}
