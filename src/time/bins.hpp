#pragma once
// Hierarchical time bins (SWIFT, GIZMO): each particle whose step just ended gets the largest
// bin its CFL step allows, at most 2 above any neighbour's, on a multiple of the bin; and the
// time-step limiter (Saitoh & Makino 2009; SWIFT's limiter tasks) wakes inactive neighbours of
// much faster particles.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <vector>

#include "geometry/pairs.hpp"
#include "tasks/owner_queues.hpp"
#include "time/run_state.hpp"

namespace vpmhd {

template <int Dim>
struct TimeBins {
  RunState& st;
  const Cells& cs;
  bool global_step;
  // With ranks: the own top cells, the refresh of the halo's bins and times (and of the
  // limiter's sweep flags when given) from their owners, and the reductions over ranks.
  const std::vector<char>* own = nullptr;
  std::function<void(std::vector<char>*)> sync = [](std::vector<char>*) {};
  std::function<int(int)> min_all = [](int b) { return b; };
  std::function<bool(bool)> any_all = [](bool a) { return a; };

  // The threads' domains of the step's graphs: the per-cell sweeps below run on the owner
  // queues, each cell on its thread (none: one after another).
  const std::vector<int>* owner = nullptr;

  bool owned(int c) const { return !own || (*own)[c]; }
  const std::vector<int>& domains() const {
    static const std::vector<int> serial;
    return owner ? *owner : serial;
  }
  // f(i) for each particle of the own top cells, one after another.
  template <class F>
  void for_own(F&& f) const {
    static const std::vector<char> every;
    for_own_particles(cs, own ? *own : every, f);
  }
  // f(c, first, end) for each own top cell and its particles [first, end).
  template <class F>
  void for_own_cells(F&& f) const {
    tasks::for_each_owned(cs.n_top, domains(), [&](int c) {
      if (owned(c)) f(c, cs.cells[c].first, cs.cells[c].first + cs.cells[c].count);
    });
  }

  // New bins for the active particles at tick ti_now; `segment_end` when ti_now is an output
  // time (ticks restart at 0); `initial` for the start-up assignment, before any neighbour bin
  // is known.
  void assign(std::int64_t ti_now, bool segment_end, bool initial) {
    Particles& p = st.p;
    const std::int64_t start = segment_end ? 0 : ti_now;
    // Per cell: the largest bin difference across a face evaluated this step (the limiter's,
    // from the bins before this assignment) and the smallest new bin.
    std::vector<int> gap(cs.n_top, 0), low(cs.n_top, Timeline::max_depth);
    for_own_cells([&](int c, int first, int end) {
      for (int i = first; i < end; ++i) {
        if (p.min_ngb_bin[i] < Timeline::max_depth) gap[c] = std::max(gap[c], p.bin[i] - p.min_ngb_bin[i]);
        if (!p.active(i)) continue;
        int b = st.timeline.bin_for(p.dt_want[i], start);
        if (!global_step && !initial) b = std::min(b, p.min_ngb_bin[i] + 2);
        p.bin[i] = std::max(b, 0);
        low[c] = std::min(low[c], p.bin[i]);
      }
    });
    st.bin_gap = 0;
    int bmin = Timeline::max_depth;
    for (int c = 0; c < cs.n_top; ++c) {
      st.bin_gap = std::max(st.bin_gap, gap[c]);
      bmin = std::min(bmin, low[c]);
    }
    if (global_step) bmin = min_all(bmin);
    if (!global_step && !initial) {
      sync(nullptr);
      limit(ti_now);
    }
    std::vector<char> unsynchronised(cs.n_top, 0);
    for_own_cells([&](int c, int first, int end) {
      for (int i = first; i < end; ++i) {
        if (global_step) p.bin[i] = bmin;
        if (p.active(i)) {
          p.ti_begin[i] = start;
          p.ti_end[i] = start + (std::int64_t{1} << p.bin[i]);
          if (segment_end) p.ti_drift[i] = 0;
        } else if (segment_end) {
          unsynchronised[c] = 1;
        }
        p.min_ngb_bin[i] = Timeline::max_depth;
      }
    });
    if (std::find(unsynchronised.begin(), unsynchronised.end(), char{1}) != unsynchronised.end())
      throw std::logic_error("a particle was not synchronised at an output time");
    sync(nullptr);
  }

  // No particle may sit more than 2 bins above a neighbour. Sweeps start from the particles
  // whose bins were just set and spread to the neighbours they lowered: an active neighbour
  // takes the smaller bin, an inactive one is woken to end its step early. Runs serially between
  // steps and walks only the cells around the particles that changed.
  void limit(std::int64_t ti_now) {
    Particles& p = st.p;
    std::vector<char> src(p.n, 0), next(p.n, 0);
    std::vector<std::int64_t> end_before;  // taken before the first walk (smooth flows have none)
    for (std::size_t i = 0; i < p.n; ++i) src[i] = p.active(i);
    auto lower = [&](int b, int nb) {
      if (p.bin[b] <= nb) return false;
      p.bin[b] = nb;
      if (!p.active(b)) {
        const std::int64_t len = std::int64_t{1} << nb;
        const std::int64_t end = (ti_now / len + 1) * len;
        if (end < p.ti_end[b]) p.ti_end[b] = end;
      }
      return true;
    };
    auto visit = [&](int i, int j, const double*, double, bool from_i, bool from_j) {
      if (from_i && lower(j, p.bin[i] + 2)) next[j] = 1;
      if (from_j && lower(i, p.bin[j] + 2)) next[i] = 1;
    };
    // Positions of cells no task touched this step may lag: a 20% wider reach covers them.
    // Each sweep only lowers bins, so the bins it ends with do not depend on the order the
    // pairs are visited in (nor on which rank visits them).
    // A source lowers only particles more than 2 bins above its own, so a cell pair is walked
    // only where the smallest source bin of one cell lies more than 2 below the largest bin of
    // the other: the pairs skipped are those where lower() would change nothing. (Bins only fall
    // during a sweep, so the largest bin taken before it bounds them.) In the common step where
    // the bins of neighbouring cells lie within 2 of each other, nothing is walked at all.
    const PairDriver drv{p, cs, 1.2};
    std::vector<int> src_min(cs.n_top), bin_max(cs.n_top);
    auto reaches = [&](int from, int to) { return src_min[from] + 2 < bin_max[to]; };
    for (int sweep = 0; sweep < 2 * Timeline::max_depth; ++sweep) {
      for (int c = 0; c < cs.n_top; ++c) {
        const Cell& C = cs.cells[c];
        src_min[c] = Timeline::max_depth;
        bin_max[c] = -1;
        for (int i = C.first; i < C.first + C.count; ++i) {
          bin_max[c] = std::max(bin_max[c], p.bin[i]);
          if (src[i]) src_min[c] = std::min(src_min[c], p.bin[i]);
        }
      }
      std::vector<char> walk_self(cs.n_top, 0), walk_pair(cs.pairs.size(), 0);
      bool any = false;
      for (int c = 0; c < cs.n_top; ++c) {
        walk_self[c] = owned(c) && reaches(c, c);
        any = any || walk_self[c];
      }
      for (std::size_t k = 0; k < cs.pairs.size(); ++k) {
        const CellPair& pr = cs.pairs[k];
        walk_pair[k] = (owned(pr.ci) || owned(pr.cj)) && (reaches(pr.ci, pr.cj) || reaches(pr.cj, pr.ci));
        any = any || walk_pair[k];
      }
      if (!any_all(any)) break;
      if (end_before.empty()) end_before = p.ti_end;
      std::fill(next.begin(), next.end(), 0);
      const FlagMask from{src.data()};
      for (int c = 0; c < cs.n_top; ++c)
        if (walk_self[c]) drv.self_task<Dim>(c, from, visit);
      for (std::size_t k = 0; k < cs.pairs.size(); ++k)
        if (walk_pair[k]) drv.pair_task<Dim>(cs.pairs[k], from, visit);
      src.swap(next);
      sync(&src);
    }
    if (end_before.empty()) return;
    for_own([&](int i) {
      if (p.ti_end[i] < end_before[i]) ++st.woken;
    });
  }
};

}  // namespace vpmhd
