#pragma once
// From initial conditions to the first state: the particles' conserved variables and initial
// h, and — once the first evaluation has the kernel volumes — the total energy recomputed with
// the field the scheme actually carries.
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "hydro/config.hpp"
#include "hydro/dual_energy.hpp"
#include "geometry/cells.hpp"
#include "kernels/kernels.hpp"
#include "scenes/scenes.hpp"
#include "time/run_state.hpp"

namespace vpmhd {

// The initial specific energies and fields by particle id, kept until the first evaluation.
struct StartupFields {
  std::unordered_map<std::uint64_t, std::size_t> index;  // id -> row
  std::vector<double> u;
  std::vector<std::array<double, 3>> B;
};

// Positions about the box centre (Box::lo); the shearing box's radial origin and the exports follow.
inline void centre_box(Box& box, PhysicsConfig& cfg) {
  for (int d = 0; d < 3; ++d) cfg.box_lo[d] = box.lo[d] = d < box.dim ? -0.5 * box.L[d] : 0.0;
  box.shear.x_lo = cfg.shear.x_lo = box.lo[0];
}

template <int Dim, class S>
StartupFields load_initial_conditions(RunState& st, PhysicsConfig& cfg, const InitialConditions& ic) {
  st.box = ic.box;
  cfg.shear = ic.box.shear;
  centre_box(st.box, cfg);
  Particles& p = st.p;
  const std::size_t n = ic.size();
  p.n_cons = S::n_cons;
  p.n_prim = S::n_prim;
  p.n_extra = S::template n_extra<Dim>();
  p.n_aux = S::template n_aux<Dim>();
  p.n_grad = p.n_prim + p.n_extra;
  p.compensated = cfg.order_independent_sums;
  p.resize(n);
  StartupFields su;
  const double gamma = cfg.gamma;
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) {
      p.x[d][i] = d < Dim ? ic.x[i][d] + st.box.lo[d] : 0.0;
      p.v[d][i] = d < Dim || S::has_B || ic.box.shear.on ? ic.v[i][d] : 0.0;  // the shear is azimuthal
    }
    const double m = ic.m[i], rho = ic.rho[i];
    const double V = m / rho;
    p.id[i] = ic.id[i];
    // Initial h from the local volume (Eq. 13 with a uniform neighbourhood); the ghost refines it.
    p.h[i] = std::pow(cfg.n_ngb * V / unit_ball_volume<Dim>(), 1.0 / Dim);
    p.volume[i] = V;
    double* c = &p.cons[i * p.n_cons];
    c[C_MASS] = m;
    double v2 = 0;
    for (int d = 0; d < 3; ++d) {
      c[C_MOMX + d] = m * p.v[d][i];
      v2 += p.v[d][i] * p.v[d][i];
    }
    c[C_ENERGY] = m * (ic.P[i] / ((gamma - 1.0) * rho) + 0.5 * v2);
    su.index[ic.id[i]] = i;
    su.u.push_back(ic.P[i] / ((gamma - 1.0) * rho));
    su.B.push_back(ic.B[i]);
    S::template load<Dim>(p, cfg, ic, i, V);
  }
  for (int d = 0; d < 3; ++d) cfg.B0[d] = st.B0[d] = ic.B0[d];
  return su;
}

// With ranks: the initial fields of the particles the first distribution moved, to their new
// ranks (`sent_to`: the rank of each initial row).
StartupFields send_startup_fields(StartupFields su, const std::vector<int>& sent_to);

// The initial conditions give u and B; the total energy must use the B the scheme actually has
// (the kernel volumes' V B for direct, the smoothed curl A for vp) or the difference would
// appear as spurious pressure. The cells have reordered the particles since loading: their
// initial values are found by id. With ranks only the own cells' (`own`), the halo is copied after.
template <int Dim, class S>
void reset_initial_energy(Particles& p, const PhysicsConfig& cfg, StartupFields& su, const Cells& cs,
                          const std::vector<char>& own) {
  const int nc = p.n_cons;
  for_own_particles(cs, own, [&](int i) {
    const std::size_t k = su.index.at(p.id[i]);
    double* c = &p.cons[i * nc];
    double v2 = 0;
    for (int d = 0; d < 3; ++d) v2 += p.v[d][i] * p.v[d][i];
    S::template reset_field<Dim>(p, su.B[k], i);
    const double em = S::template magnetic_energy<Dim>(p, cfg, i);
    c[C_ENERGY] = c[C_MASS] * (su.u[k] + 0.5 * v2) + em;
    p.entropy[i] = entropy_of(su.u[k], c[C_MASS] / p.volume[i], cfg);
  });
  su = StartupFields{};
}

}  // namespace vpmhd
