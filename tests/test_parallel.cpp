// The decomposition over ranks without running MPI: the SFC and METIS splits balance and use
// every rank, the halo lists agree between each pair of ranks, and a cell's state survives the
// packing the exchanges use bit for bit. (Runs on several ranks: tests/mpi/test_mpi.py.)
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>

#include "harness.hpp"
#include "core/exact_sum.hpp"
#include "parallel/domain.hpp"

using namespace vpmhd;

namespace {
Cells grid_2d(int n_per_side) {
  Box box;
  box.dim = 2;
  // n_per_side^2 cells of 16 particles each, reach well below the cell width.
  return cell_grid(box, static_cast<std::size_t>(n_per_side * n_per_side * 16), 0.5 / n_per_side, 16);
}
double cut_of(const Cells& cs, const std::vector<int>& owner) {
  double cut = 0;
  for (const auto& pr : cs.pairs) cut += owner[pr.ci] != owner[pr.cj];
  return cut;
}
}  // namespace

TEST_CASE("the SFC split gives each rank a contiguous share of the weight within one cell", "[unit][parallel]") {
  const Cells cs = grid_2d(8);
  REQUIRE(cs.n_top == 64);
  std::vector<double> w(cs.n_top, 1.0);
  w[5] = 4.0;  // an uneven cell
  const double total = 67.0;
  for (int ranks : {2, 3, 5}) {
    const auto owner = parallel::partition_sfc(cs, w, ranks);
    std::vector<double> load(ranks, 0);
    for (int c = 0; c < cs.n_top; ++c) load[owner[c]] += w[c];
    for (int r = 0; r < ranks; ++r) {
      INFO(ranks << " ranks, rank " << r << " load " << load[r]);
      CHECK(std::fabs(load[r] - total / ranks) <= 4.0);  // at most the heaviest cell off
    }
  }
}

TEST_CASE("METIS uses every rank, balances within 5 %, and cuts fewer pairs than the SFC split", "[unit][parallel]") {
  const Cells cs = grid_2d(12);
  std::vector<double> w(cs.n_top, 1.0);
  for (int ranks : {2, 3, 4}) {
    const auto m = parallel::partition_metis(cs, w, ranks);
    const auto s = parallel::partition_sfc(cs, w, ranks);
    std::vector<int> load(ranks, 0);
    for (int o : m) load[o]++;
    const double mean = static_cast<double>(cs.n_top) / ranks;
    INFO(ranks << " ranks: METIS cut " << cut_of(cs, m) << ", SFC cut " << cut_of(cs, s));
    CHECK(*std::min_element(load.begin(), load.end()) > 0);
    CHECK(*std::max_element(load.begin(), load.end()) <= 1.05 * mean + 1);
    CHECK(cut_of(cs, m) <= cut_of(cs, s));
  }
}

TEST_CASE("what one rank sends another is what that one expects to receive", "[unit][parallel]") {
  const Cells cs = grid_2d(8);
  const auto owner = parallel::partition_sfc(cs, std::vector<double>(cs.n_top, 1.0), 3);
  std::vector<parallel::Domain> d(3);
  for (int r = 0; r < 3; ++r) {
    d[r].rank = r;
    d[r].size = 3;
    d[r].owner = owner;
    d[r].build_lists(cs);
  }
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      if (a == b) continue;
      const int qa = d[a].peer_index(b), qb = d[b].peer_index(a);
      REQUIRE((qa < 0) == (qb < 0));
      if (qa < 0) continue;
      CHECK(d[a].send_cells[qa] == d[b].recv_cells[qb]);
    }
  // Every pair touching an own cell finds its other cell own or received.
  for (int r = 0; r < 3; ++r) {
    std::set<int> have;
    for (const auto& list : d[r].recv_cells) have.insert(list.begin(), list.end());
    for (const auto& pr : cs.pairs) {
      if (owner[pr.ci] != r && owner[pr.cj] != r) continue;
      for (int c : {pr.ci, pr.cj}) CHECK((owner[c] == r || have.count(c) == 1));
    }
  }
}

TEST_CASE("a cell's particles packed and unpacked are the same bits, positions left out on request",
          "[unit][parallel]") {
  Particles p = test::disordered_set<2>(8, 0.3, 7, 20.0);
  for (std::size_t i = 0; i < p.n; ++i) p.bin[i] = static_cast<int>(i % 5), p.id[i] = 1000 + i;
  Particles q = test::disordered_set<2>(8, 0.3, 8, 20.0);  // other positions
  for (std::size_t i = 0; i < p.n; ++i) p.min_ngb_bin[i] = 7, q.min_ngb_bin[i] = 3;
  std::vector<char> buf;
  parallel::pack_range(p, 10, 20, false, buf);
  CHECK(buf.size() == 20 * parallel::packed_bytes(p, false));
  const char* at = buf.data();
  parallel::unpack_range(q, 10, 20, false, at);
  CHECK(at == buf.data() + buf.size());
  for (int i = 10; i < 30; ++i) {
    CHECK(q.h[i] == p.h[i]);  // read by neighbours (F_HALO)
    CHECK(q.id[i] == p.id[i]);
    CHECK(q.bin[i] == p.bin[i]);
    CHECK(q.x[0][i] != p.x[0][i]);  // left out
  }
  // Fields no neighbour reads stay the receiver's within a step.
  for (int i = 10; i < 30; ++i) CHECK(q.min_ngb_bin[i] == 3);
  CHECK(q.id[9] != p.id[9]);
  CHECK(q.id[30] != p.id[30]);
}

TEST_CASE("exact sums do not depend on the order or the split of the terms and round once", "[unit][parallel]") {
  // Terms over 600 decades and both signs, with cancellations a rounded sum loses entirely.
  std::vector<double> x;
  std::uint64_t s = 12345;
  auto next = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  };
  for (int k = 0; k < 3000; ++k) x.push_back((next() - 0.5) * std::ldexp(1.0, static_cast<int>(next() * 2000) - 1000));
  x.push_back(1e300);
  x.push_back(1.0);
  x.push_back(-1e300);
  x.push_back(std::ldexp(1.0, -1074));  // the least subnormal
  auto sum = [](const std::vector<double>& v, std::size_t lo, std::size_t hi) {
    ExactSum e;
    for (std::size_t k = lo; k < hi; ++k) e.add(v[k]);
    return e;
  };
  const double ref = sum(x, 0, x.size()).value();
  std::vector<double> y = x;
  std::reverse(y.begin(), y.end());
  CHECK(sum(y, 0, y.size()).value() == ref);
  std::sort(y.begin(), y.end());
  CHECK(sum(y, 0, y.size()).value() == ref);
  // Split in three parts merged in two orders, as ranks would be.
  ExactSum a = sum(x, 0, 1000), b = sum(x, 1000, 2001), c = sum(x, 2001, x.size());
  ExactSum ab = a, cb = c;
  ab.merge(b);
  ab.merge(c);
  cb.merge(b);
  cb.merge(a);
  CHECK(ab.value() == ref);
  CHECK(cb.value() == ref);
  // 1e300 + 1 - 1e300 is exactly 1 plus the rest; a rounded sum of the big three gives 0.
  ExactSum t;
  for (double v : {1e300, 1.0, -1e300, 0.25}) t.add(v);
  CHECK(t.value() == 1.25);
  // Rounds to nearest: 1 + 2^-53 + 2^-80 lies above the midpoint of 1 and 1 + 2^-52.
  ExactSum r;
  for (double v : {1.0, std::ldexp(1.0, -53), std::ldexp(1.0, -80)}) r.add(v);
  CHECK(r.value() == 1.0 + std::ldexp(1.0, -52));
  ExactSum tie;  // the midpoint itself goes to the even neighbour, 1
  for (double v : {1.0, std::ldexp(1.0, -53)}) tie.add(v);
  CHECK(tie.value() == 1.0);
  ExactSum neg;
  for (double v : {-3.5, 1.25, -0.75}) neg.add(v);
  CHECK(neg.value() == -3.0);
}
