#pragma once
// SWIFT's engine_collect_end_of_step: every global reduction a step needs, gathered in one
// record by one sweep after the step's bins are assigned. With ranks this record is the one
// collective of a step; nothing else in the step loop reduces over all particles.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/particles.hpp"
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
};

template <int Dim, class S>
EndOfStep collect_end_of_step(const Particles& p, const PhysicsConfig& cfg, long fallbacks = 0) {
  EndOfStep e;
  e.totals.fallbacks = fallbacks;
  for (std::size_t i = 0; i < p.n; ++i) e.ti_next = std::min(e.ti_next, p.ti_end[i]);
  const int nc = p.n_cons;
  double v2max = 0, divsum = 0, ownsum = 0, e_all = 0;
  Totals& t = e.totals;
  for (std::size_t i = 0; i < p.n; ++i) {
    if (p.ti_end[i] == e.ti_next) {
      ++e.active;
      ++e.per_bin[p.bin[i]];
    }
    e.h_max = std::max(e.h_max, p.h[i]);
    const double* c = &p.cons[i * nc];
    const double* du = &p.dcons[i * nc];
    double vb2 = 0;
    for (int d = 0; d < Dim; ++d) {
      const double v = (std::fabs(c[C_MOMX + d]) + std::fabs(du[C_MOMX + d])) / c[C_MASS];
      vb2 += v * v;
    }
    v2max = std::max(v2max, vb2);
    // What is conserved includes the exchanges banked by inactive particles and the half kicks
    // not yet applied.
    const double* pend = &p.pending[i * nc];
    const double half = (p.flags[i] & 8) ? 0.5 : 0.0;
    t.mass += c[C_MASS] + pend[C_MASS] + half * du[C_MASS];
    e_all += c[C_ENERGY] + pend[C_ENERGY] + half * du[C_ENERGY];
    double p2 = 0;
    for (int d = 0; d < 3; ++d) {
      t.momentum[d] += c[C_MOMX + d] + pend[C_MOMX + d] + half * du[C_MOMX + d];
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
    if (p.flags[i] & 16) ++t.dual_energy;
    const double dm = S::template divb_measure<Dim>(p, cfg, i);
    t.divb_max = std::max(t.divb_max, dm);
    divsum += dm;
    const double dn = S::template divb_own_measure<Dim>(p, cfg, i);
    t.divb_own_max = std::max(t.divb_own_max, dn);
    ownsum += dn;
  }
  e.v_max = std::sqrt(v2max);
  t.e_therm = e_all - t.e_kin - t.e_mag;
  if (p.n) t.divb_mean = divsum / static_cast<double>(p.n);
  if (p.n) t.divb_own_mean = ownsum / static_cast<double>(p.n);
  return e;
}

}  // namespace vpmhd
