#pragma once
// SWIFT's engine_collect_end_of_step: every global reduction a step needs, gathered in one
// record after the step's bins are assigned. With ranks the tallies of all cells meet in one
// collective (src/parallel/ranks.hpp); nothing else in the step loop reduces over all particles
// except the time-step limiter's sweeps.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/particles.hpp"
#include "geometry/cells.hpp"
#include "hydro/config.hpp"
#include "hydro/dual_energy.hpp"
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

// One top cell's share of the record. Sums are taken per cell and then over the cells in index
// order, so the record is the same bits whichever rank owns which cell.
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
    const double* pend = &p.pending[i * nc];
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

// The record from every top cell's tally, `cells` in increasing index order.
inline EndOfStep combine_tallies(const std::vector<const CellTally*>& cells, const std::vector<RankTally>& ranks) {
  EndOfStep e;
  for (const CellTally* t : cells) e.ti_next = std::min(e.ti_next, t->ti_min);
  double v2max = 0, divsum = 0, ownsum = 0, e_all = 0;
  Totals& T = e.totals;
  for (const CellTally* t : cells) {
    if (t->n == 0) continue;
    if (t->ti_min == e.ti_next)
      for (int b = 0; b <= Timeline::max_depth; ++b) {
        e.per_bin[b] += t->at_min[b];
        e.active += t->at_min[b];
      }
    e.n += t->n;
    e.h_max = std::max(e.h_max, t->h_max);
    v2max = std::max(v2max, t->v2max);
    T.mass += t->mass;
    e_all += t->e_all;
    for (int d = 0; d < 3; ++d) T.momentum[d] += t->mom[d];
    T.e_kin += t->e_kin;
    T.e_mag += t->e_mag;
    T.floored += t->floored;
    T.dual_energy += t->dual;
    T.divb_max = std::max(T.divb_max, t->divb_max);
    divsum += t->divsum;
    T.divb_own_max = std::max(T.divb_own_max, t->own_max);
    ownsum += t->ownsum;
  }
  for (const RankTally& r : ranks) {
    e.fallbacks += r.fallbacks;
    e.retries += r.retries;
    e.woken += r.woken;
    e.bin_gap = std::max(e.bin_gap, static_cast<int>(r.bin_gap));
    e.h_capped = e.h_capped || r.h_capped;
    e.work_max = std::max(e.work_max, 1e-9 * static_cast<double>(r.work_ns));
    e.work_mean += 1e-9 * static_cast<double>(r.work_ns) / static_cast<double>(ranks.size());
    e.signal = std::max(e.signal, static_cast<int>(r.signal));
    e.checkpoint_time_up = e.checkpoint_time_up || r.checkpoint_time_up;
  }
  T.fallbacks = e.fallbacks;
  e.v_max = std::sqrt(v2max);
  T.e_therm = e_all - T.e_kin - T.e_mag;
  if (e.n) T.divb_mean = divsum / static_cast<double>(e.n);
  if (e.n) T.divb_own_mean = ownsum / static_cast<double>(e.n);
  return e;
}

// One rank's record: its own cells' tallies (all cells with one rank).
template <int Dim, class S>
EndOfStep collect_end_of_step(const Particles& p, const PhysicsConfig& cfg, const Cells& cs, const RankTally& rank,
                              const std::vector<char>& own = {}) {
  std::vector<CellTally> t;
  std::vector<const CellTally*> ptr;
  t.reserve(cs.n_top);
  for (int c = 0; c < cs.n_top; ++c)
    if (own.empty() || own[c]) t.push_back(tally_cell<Dim, S>(p, cfg, cs.cells[c].first, cs.cells[c].count));
  for (const CellTally& x : t) ptr.push_back(&x);
  return combine_tallies(ptr, {rank});
}

}  // namespace vpmhd
