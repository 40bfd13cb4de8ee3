#pragma once
// What the pair driver tests against what it keeps, counted in a build configured with
// -DVPMHD_COUNT_PAIRS=ON (docs/performance.md, "Candidates per neighbour pair"). Per pass: the
// candidates whose separation a row takes, those within reach, and, of the candidates between
// two leaves, how many a sorted-interaction window would leave (SWIFT's sorted interactions:
// the separation projected on the axis between the two leaves' centres, within the row's reach
// of the other leaf's box). That last count is what sorting each leaf along each axis could at
// best save, and it is why the driver does not sort. Without the option none of this is
// compiled into the pair loops; the counts print to standard error when the program ends.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <string_view>

#include "core/particles.hpp"
#include "geometry/cells.hpp"

namespace vpmhd::pair_counts {

#ifdef VPMHD_COUNT_PAIRS
inline constexpr bool on = true;
#else
inline constexpr bool on = false;
#endif

struct PassCount {
  std::atomic<long> candidates{0}, kept{0}, between_leaves{0}, window{0};
  std::string name;
};

struct Table {
  static constexpr int kOther = 255;  // tasks of no pass (drift, kick, time step with the limiter)
  std::array<PassCount, 256> pass;
  std::mutex names;
  ~Table() {
    if constexpr (on) print();
  }
  void print() {
    bool any = false;
    for (const PassCount& c : pass) any = any || c.candidates.load() > 0;
    if (!any) return;
    std::fprintf(stderr,
                 "pair counts: pass, candidates, within reach, per pair within reach; between two leaves: "
                 "candidates, within a sorted window\n");
    for (const PassCount& c : pass) {
      const long n = c.candidates.load(), k = c.kept.load();
      if (n == 0) continue;
      std::fprintf(stderr, "  %s %ld %ld %.3f; %ld %ld\n", c.name.c_str(), n, k, k > 0 ? double(n) / k : 0.0,
                   c.between_leaves.load(), c.window.load());
    }
  }
};
inline Table table;
inline thread_local int current = Table::kOther;

// The task about to run belongs to pass `id` (negative: none).
inline void enter(int id, std::string_view name) {
  current = id >= 0 && id < Table::kOther ? id : Table::kOther;
  PassCount& c = table.pass[current];
  std::lock_guard<std::mutex> lock(table.names);
  if (c.name.empty()) c.name = id >= 0 ? std::string(name) : std::string("other");
}

inline void row(int candidates, int kept) {
  PassCount& c = table.pass[current];
  c.candidates.fetch_add(candidates, std::memory_order_relaxed);
  c.kept.fetch_add(kept, std::memory_order_relaxed);
}

// The rows and columns of a leaf pair that passed the box filters: how many of their candidates
// have a separation along the axis between the leaves' centres within the row's reach.
template <int Dim>
void window(const Particles& p, const Cell& A, const Cell& B, const double* shift, const int* rows, int nr,
            const int* cols, int nc, double reach) {
  double u[3] = {0, 0, 0}, norm = 0;
  for (int d = 0; d < Dim; ++d) {
    u[d] = 0.5 * (B.lo[d] + B.hi[d]) + shift[d] - 0.5 * (A.lo[d] + A.hi[d]);
    norm += u[d] * u[d];
  }
  norm = std::sqrt(norm);
  if (norm > 0)
    for (int d = 0; d < Dim; ++d) u[d] /= norm;
  long inside = 0;
  for (int m = 0; m < nr; ++m) {
    const int i = rows[m];
    const double R = reach * std::max(p.h[i], B.hmax);
    double pi = 0;
    for (int d = 0; d < Dim; ++d) pi += p.x[d][i] * u[d];
    for (int k = 0; k < nc; ++k) {
      double pj = 0;
      for (int d = 0; d < Dim; ++d) pj += (p.x[d][cols[k]] + shift[d]) * u[d];
      inside += std::fabs(pj - pi) < R;
    }
  }
  PassCount& c = table.pass[current];
  c.between_leaves.fetch_add(static_cast<long>(nr) * nc, std::memory_order_relaxed);
  c.window.fetch_add(inside, std::memory_order_relaxed);
}

}  // namespace vpmhd::pair_counts
