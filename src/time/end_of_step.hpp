#pragma once
// SWIFT's engine_collect_end_of_step: every global reduction a step needs, gathered in one
// record after the step's bins are assigned. With ranks the records of all ranks meet in one
// MPI_Allreduce; nothing else in the step loop reduces over all particles except the time-step
// limiter's sweeps.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iterator>
#include <type_traits>
#include <vector>

#include "core/exact_sum.hpp"
#include "core/particles.hpp"
#include "geometry/cells.hpp"
#include "hydro/config.hpp"
#include "hydro/dual_energy.hpp"
#include "parallel/comm.hpp"
#include "tasks/owner_queues.hpp"
#include "time/simulation.hpp"
#include "time/timeline.hpp"

namespace vpmhd {

struct EndOfStep {
  std::int64_t ti_next = Timeline::ticks_per_segment;  // when the next step ends (min ti_end)
  long active = 0;                                     // particles active in the next step
  std::vector<long> per_bin = std::vector<long>(Timeline::max_depth + 1, 0);
  double v_max = 0;  // bound on any particle's speed over the next step (cell rebuilds)
  double h_max = 0;  // largest support radius
  Totals totals;     // conserved totals and energies (statistics.csv)
  long n = 0;        // particles, all ranks
  // Counters kept per rank, summed (with ranks, the record is where they meet).
  long fallbacks = 0, retries = 0, woken = 0;
  int bin_gap = 0;
  bool h_capped = false;
  double work_max = 0, work_mean = 0;  // per rank, seconds of task time since the last repartition
  int signal = 0;                      // a signal any rank received
  bool checkpoint_time_up = false;     // any rank's Restarts.delta_minutes has passed
  double imbalance() const { return work_mean > 0 ? work_max / work_mean - 1.0 : 0.0; }
};

// One top cell's share of the record, summed over its particles in their order — which is the
// same on any rank count, since a cell's particles and their order are.
struct CellTally {
  std::int64_t ti_min = Timeline::ticks_per_segment, n = 0, floored = 0, dual = 0;
  std::int64_t at_min[Timeline::max_depth + 1] = {};  // particles ending at ti_min, per bin
  double v2max = 0, h_max = 0, mass = 0, mom[3] = {0, 0, 0}, e_all = 0, e_kin = 0, e_mag = 0;
  double divb_max = 0, divsum = 0, own_max = 0, ownsum = 0;
};
struct RankTally {
  std::int64_t fallbacks = 0, retries = 0, woken = 0, bin_gap = 0, h_capped = 0;
  std::int64_t work_ns = 0;  // task time since the last repartition (load balance)
  std::int64_t signal = 0, checkpoint_time_up = 0;  // what each rank's checkpoint decision rests on
};

// The reduction itself: cells and ranks combined element by element — minima, maxima, integer
// sums and exact sums of the cells' floating-point sums (src/core/exact_sum.hpp) — so the result
// is independent of the order of combination, and one MPI_Allreduce gives every rank the bits a
// one-rank run has, with a message whose size does not grow with the cells or the ranks.
struct StepRecord {
  std::int64_t ti_min = Timeline::ticks_per_segment;
  std::int64_t at_min[Timeline::max_depth + 1] = {};
  std::int64_t n = 0, floored = 0, dual = 0;
  double v2max = 0, h_max = 0, divb_max = 0, own_max = 0;
  ExactSum mass, mom[3], e_all, e_kin, e_mag, divsum, ownsum;
  std::int64_t fallbacks = 0, retries = 0, woken = 0, work_sum = 0;              // summed
  std::int64_t bin_gap = 0, h_capped = 0, work_max = 0, signal = 0, time_up = 0;  // maxima

  void add(const CellTally& t) { fold(t); }
  void add(const RankTally& r) {
    fallbacks += r.fallbacks;
    retries += r.retries;
    woken += r.woken;
    work_sum += r.work_ns;
    bin_gap = std::max(bin_gap, r.bin_gap);
    h_capped = std::max(h_capped, r.h_capped);
    work_max = std::max(work_max, r.work_ns);
    signal = std::max(signal, r.signal);
    time_up = std::max(time_up, r.checkpoint_time_up);
  }
  // The combine of the reduction (parallel::Combine).
  static void merge(const void* from, void* into);
  EndOfStep finish(int ranks) const;

 private:
  // A cell's tally or another rank's record (the same names; a sum is a double in one, an exact
  // sum in the other): an empty one changes nothing.
  template <class T>
  void fold(const T& t) {
    if (t.n == 0) return;
    add_min(t.ti_min, t.at_min);
    n += t.n;
    floored += t.floored;
    dual += t.dual;
    v2max = std::max(v2max, t.v2max);
    h_max = std::max(h_max, t.h_max);
    divb_max = std::max(divb_max, t.divb_max);
    own_max = std::max(own_max, t.own_max);
    mass.add(t.mass);
    for (int d = 0; d < 3; ++d) mom[d].add(t.mom[d]);
    e_all.add(t.e_all);
    e_kin.add(t.e_kin);
    e_mag.add(t.e_mag);
    divsum.add(t.divsum);
    ownsum.add(t.ownsum);
  }
  // Particles ending at the earliest time: a later minimum's counts are dropped, an equal one's added.
  void add_min(std::int64_t t, const std::int64_t* counts) {
    if (t > ti_min) return;
    if (t < ti_min) {
      ti_min = t;
      std::fill(std::begin(at_min), std::end(at_min), 0);
    }
    for (int b = 0; b <= Timeline::max_depth; ++b) at_min[b] += counts[b];
  }
};

template <int Dim, class S>
CellTally tally_cell(const Particles& p, const PhysicsConfig& cfg, int first, int count) {
  CellTally t;
  for (int i = first; i < first + count; ++i) t.ti_min = std::min(t.ti_min, p.ti_end[i]);
  const int nc = p.n_cons;
  for (int i = first; i < first + count; ++i) {
    ++t.n;
    if (p.ti_end[i] == t.ti_min) ++t.at_min[p.bin[i]];
    t.h_max = std::max(t.h_max, p.h[i]);
    const double* c = &p.cons[i * nc];
    const double* du = &p.dcons[i * nc];
    double vb2 = 0;
    for (int d = 0; d < Dim; ++d) {
      const double v = (std::fabs(c[C_MOMX + d]) + std::fabs(du[C_MOMX + d])) / c[C_MASS];
      vb2 += v * v;
    }
    t.v2max = std::max(t.v2max, vb2);
    // What is conserved includes the exchanges banked by inactive particles and the half kicks
    // not yet applied.
    double pend[N_CONS_MAX];
    for (int k = 0; k < nc; ++k) pend[k] = p.pending[i * nc + k] + (p.compensated ? p.pending_c[i * nc + k] : 0.0);
    const double half = (p.flags[i] & 8) ? 0.5 : 0.0;
    t.mass += c[C_MASS] + pend[C_MASS] + half * du[C_MASS];
    t.e_all += c[C_ENERGY] + pend[C_ENERGY] + half * du[C_ENERGY];
    double p2 = 0;
    for (int d = 0; d < 3; ++d) {
      t.mom[d] += c[C_MOMX + d] + pend[C_MOMX + d] + half * du[C_MOMX + d];
      p2 += c[C_MOMX + d] * c[C_MOMX + d];
    }
    const double ek = 0.5 * p2 / c[C_MASS], em = S::template magnetic_energy<Dim>(p, cfg, i);
    t.e_kin += ek;
    t.e_mag += em;
    // On the floor as a snapshot would show it: the thermal energy the conserved state and the
    // entropy give (src/hydro/dual_energy.hpp).
    const double m = c[C_MASS];
    if (thermal_energy((c[C_ENERGY] - ek - em) / m, (ek + em) / m, p.entropy[i], m / p.volume[i], cfg) <= cfg.u_floor)
      ++t.floored;
    if (p.flags[i] & 16) ++t.dual;
    const double dm = S::template divb_measure<Dim>(p, cfg, i);
    t.divb_max = std::max(t.divb_max, dm);
    t.divsum += dm;
    const double dn = S::template divb_own_measure<Dim>(p, cfg, i);
    t.own_max = std::max(t.own_max, dn);
    t.ownsum += dn;
  }
  return t;
}

static_assert(std::is_trivially_copyable_v<StepRecord>, "the record travels as bytes");

inline void StepRecord::merge(const void* from, void* into) {
  const auto& a = *static_cast<const StepRecord*>(from);
  auto& r = *static_cast<StepRecord*>(into);
  r.fold(a);
  r.add(RankTally{.fallbacks = a.fallbacks, .retries = a.retries, .woken = a.woken, .bin_gap = a.bin_gap,
                  .h_capped = a.h_capped, .work_ns = 0, .signal = a.signal, .checkpoint_time_up = a.time_up});
  r.work_sum += a.work_sum;  // the work is summed and maximised apart: work_ns above is one rank's
  r.work_max = std::max(r.work_max, a.work_max);
}

inline EndOfStep StepRecord::finish(int ranks) const {
  EndOfStep e;
  e.ti_next = ti_min;
  for (int b = 0; b <= Timeline::max_depth; ++b) {
    e.per_bin[b] = at_min[b];
    e.active += at_min[b];
  }
  e.n = n;
  e.h_max = h_max;
  e.v_max = std::sqrt(v2max);
  Totals& T = e.totals;
  T.mass = mass.value();
  for (int d = 0; d < 3; ++d) T.momentum[d] = mom[d].value();
  T.e_kin = e_kin.value();
  T.e_mag = e_mag.value();
  T.e_therm = e_all.value() - T.e_kin - T.e_mag;
  T.floored = floored;
  T.dual_energy = dual;
  T.divb_max = divb_max;
  T.divb_own_max = own_max;
  if (n) T.divb_mean = divsum.value() / static_cast<double>(n);
  if (n) T.divb_own_mean = ownsum.value() / static_cast<double>(n);
  e.fallbacks = T.fallbacks = fallbacks;
  e.retries = retries;
  e.woken = woken;
  e.bin_gap = static_cast<int>(bin_gap);
  e.h_capped = h_capped != 0;
  e.work_max = 1e-9 * static_cast<double>(work_max);
  e.work_mean = 1e-9 * static_cast<double>(work_sum) / ranks;
  e.signal = static_cast<int>(signal);
  e.checkpoint_time_up = time_up != 0;
  return e;
}

// The step's record: this rank's own cells (`own` empty: every cell) and counters, reduced over
// the ranks in one collective. The cells are tallied on the owner-queue threads, each by the
// thread that owns it in the step's graph (`owner`; empty, as with Runtime.serial: one after
// another on this thread), each over its particles in their order, and folded in cell order, so
// the record has the bits of a serial sweep on any thread count; between the step's graphs it
// was the largest part of the work that ran on one thread. The owner queues, not a oneTBB loop:
// their hand-offs are the ones ThreadSanitizer sees.
template <int Dim, class S>
EndOfStep collect_end_of_step(const Particles& p, const PhysicsConfig& cfg, const Cells& cs, const RankTally& rank,
                              const std::vector<char>& own = {}, const std::vector<int>& owner = {}) {
  std::vector<CellTally> tallies(cs.n_top);  // a cell not tallied stays empty and adds nothing
  tasks::for_each_owned(cs.n_top, owner, [&](int c) {
    if (own.empty() || own[c]) tallies[c] = tally_cell<Dim, S>(p, cfg, cs.cells[c].first, cs.cells[c].count);
  });
  StepRecord r;
  for (const CellTally& t : tallies) r.add(t);
  r.add(rank);
  parallel::allreduce_combine(&r, sizeof r, &StepRecord::merge);
  return r.finish(parallel::world().size);
}

}  // namespace vpmhd
