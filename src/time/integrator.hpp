#pragma once
// The KDK leapfrog of the paper's Eq. 23-26 on the integer timeline, per particle: the pending
// first half kick and the drift, the predicted state the fluxes are evaluated at, the primitives
// of that state, and the second half kick.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/compensated.hpp"
#include "core/particles.hpp"
#include "hydro/config.hpp"
#include "hydro/dual_energy.hpp"

namespace vpmhd {

template <int Dim, class S>
struct Integrator {
  Particles& p;
  const PhysicsConfig& cfg;

  // The first half kick and the drift to tick `to` (Eq. 23-24). The kick applies the exchange
  // banked at the last evaluation, so that what leaves one particle enters its neighbour bit for
  // bit; the drift velocity is that of the state half a step ahead with the evaluation's rate
  // over the step now starting, 1/2 R dt_new, as Eq. 23 asks even when the bin has changed.
  void drift(std::size_t i, std::int64_t to, double tick) {
    const int nc = p.n_cons;
    double* u = &p.cons[i * nc];
    if (p.flags[i] & 8) {
      const double* du = &p.dcons[i * nc];
      const double* R = &p.rate[i * nc];
      const double half = 0.5 * static_cast<double>(p.ti_end[i] - p.ti_begin[i]) * tick;
      const double m = u[C_MASS] + half * R[C_MASS];
      for (int d = 0; d < 3; ++d) p.v[d][i] = (u[C_MOMX + d] + half * R[C_MOMX + d]) / m;
      for (int k = 0; k < nc; ++k) u[k] += 0.5 * du[k];
      p.flags[i] &= static_cast<std::uint8_t>(~8u);
    }
    const double dt = static_cast<double>(to - p.ti_drift[i]) * tick;
    if (dt != 0) {
      for (int d = 0; d < Dim; ++d) p.x[d][i] += dt * p.v[d][i];
      S::template drift<Dim>(p, cfg, i, dt);
    }
    p.ti_drift[i] = to;
  }

  // The predicted state of Eq. 26, dt after the start of the particle's step: the state then
  // advanced with the rate of its last evaluation. Exchanges banked since (from faster
  // neighbours) are left to the kick: they cover faces the rate already extrapolates. At
  // start-up (dt = 0) the state is the initial one.
  void predicted(std::size_t i, double dt, double* up) const {
    const int nc = p.n_cons;
    const double* u = &p.cons[i * nc];
    const double* du = &p.dcons[i * nc];
    const double* R = &p.rate[i * nc];
    const double sync = (p.flags[i] & 8) ? 0.0 : 0.5;  // the first half kick is in u once drifted
    for (int k = 0; k < nc; ++k) up[k] = (u[k] - sync * du[k]) + dt * R[k];
  }

  // dt: the time since the particle's last evaluation (0 at start-up).
  void set_primitives(std::size_t i, const double* up, double V, double dt) {
    double* w = &p.prim[i * p.n_prim];
    const double m = up[C_MASS];
    w[W_RHO] = m / V;
    double v2 = 0;
    for (int d = 0; d < 3; ++d) {
      w[W_VX + d] = up[C_MOMX + d] / m;
      v2 += w[W_VX + d] * w[W_VX + d];
    }
    const double emag = S::template predict_field<Dim>(p, cfg, i, up, V, dt, w);
    const double eint =
        thermal_energy((up[C_ENERGY] - 0.5 * m * v2 - emag) / m, 0.5 * v2 + emag / m, p.entropy[i], w[W_RHO], cfg);
    w[W_P] = (cfg.gamma - 1.0) * w[W_RHO] * eint;
  }

  // Second half kick with this evaluation's exchanges plus everything banked while inactive;
  // the first half kick of the next step waits for the next drift. At start-up (`initial`) only
  // the exchanges are recorded.
  void kick(std::size_t i, bool initial) {
    const int nc = p.n_cons;
    double* u = &p.cons[i * nc];
    const double* du = &p.dcons[i * nc];
    double* pend = &p.pending[i * nc];
    fold_sums(p.pending, p.pending_c, i * nc, nc);
    if (!initial)
      for (int k = 0; k < nc; ++k) u[k] += 0.5 * du[k] + pend[k];
    std::fill(pend, pend + nc, 0.0);
    // The physical guard: a state no later step can repair ends the run here, naming the particle.
    bool finite = true;
    for (int k = 0; k < nc; ++k) finite = finite && std::isfinite(u[k]);
    if (!finite || !(u[C_MASS] > 0)) {
      std::string at;
      for (int d = 0; d < Dim; ++d) at += (d ? ", " : "") + std::to_string(p.x[d][i] - cfg.box_lo[d]);
      throw std::runtime_error("particle " + std::to_string(p.id[i]) + " at (" + at + ") " +
                               (finite ? "lost all its mass (MFV)" : "has a non-finite state") + " after its kick");
    }
    for (int d = 0; d < 3; ++d) p.v[d][i] = u[C_MOMX + d] / u[C_MASS];
    p.flags[i] |= 8;
    if (!initial) S::template after_kick<Dim>(p, cfg, i);
    if (!initial) dual_energy(i);
  }

  // After a kick: the entropy follows a trusted thermal energy. Where it is not trusted, the
  // pressure comes from the entropy and E keeps what the fluxes gave it, so energy stays
  // conserved (the deficit is repaid if the field gives its energy back); with
  // Hydro.dual_energy_resync E is reset to the entropy's u instead (Bryan et al.'s choice).
  void dual_energy(std::size_t i) {
    double* u = &p.cons[i * p.n_cons];
    const double m = u[C_MASS], rho = m / p.volume[i];
    double ek = 0;
    for (int d = 0; d < 3; ++d) ek += 0.5 * u[C_MOMX + d] * u[C_MOMX + d] / m;
    const double em = S::template magnetic_energy<Dim>(p, cfg, i);
    const double uE = (u[C_ENERGY] - ek - em) / m;
    if (!use_entropy(uE, (ek + em) / m, cfg)) {
      if (uE > 0) p.entropy[i] = entropy_of(uE, rho, cfg);
      p.flags[i] &= static_cast<std::uint8_t>(~16u);
      return;
    }
    if (cfg.dual_energy_resync)
      u[C_ENERGY] = m * std::max(thermal_of_entropy(p.entropy[i], rho, cfg), cfg.u_floor) + ek + em;
    p.flags[i] |= 16;
  }
};

}  // namespace vpmhd
