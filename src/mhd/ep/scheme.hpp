#pragma once
// MHD.scheme: ep — Euler potentials (the paper's Sec. 4.3, Eq. 27): alpha and beta are
// constant along particle paths and B = grad alpha x grad beta, smoothed like vp. The scenes
// give alpha_0 = A_z0 (periodic) and beta_0 = z_0; beta is stored as its periodic part
// beta' = z_0 - z(t), so grad beta = e_z + grad beta' and beta' drifts with -v_z.
#include <stdexcept>
#include <vector>

#include "mhd/potential.hpp"

namespace vpmhd::mhd {

struct EP : SmoothedPotential<EP> {
  static constexpr const char* name = "ep";
  template <int Dim>
  static constexpr int n_extra() {
    return 2;
  }

  template <int Dim>
  static void load_potentials(Particles& p, const InitialConditions& ic, std::size_t i) {
    if (ic.A[i][0] != 0 || ic.A[i][1] != 0)
      throw std::runtime_error("MHD.scheme=ep needs a field given by A_z alone (alpha = A_z, beta = z)");
    p.extra[i * p.n_extra] = ic.A[i][2];
    p.extra[i * p.n_extra + 1] = 0.0;
  }

  template <int Dim>
  static void field_from_potentials(const Particles& p, std::size_t i, double* b) {
    double ga[3], gb[3];
    for (int d = 0; d < 3; ++d) {
      ga[d] = p.grad[(i * p.n_grad + p.n_prim) * 3 + d];
      gb[d] = p.grad[(i * p.n_grad + p.n_prim + 1) * 3 + d];
    }
    gb[2] += 1.0;
    b[0] = ga[1] * gb[2] - ga[2] * gb[1];
    b[1] = ga[2] * gb[0] - ga[0] * gb[2];
    b[2] = ga[0] * gb[1] - ga[1] * gb[0];
  }

  // alpha = A_z,total is constant; its periodic part moves against the mean field's linear
  // potential B0x y - B0y x (an in-plane B0 only).
  template <int Dim>
  static void drift(Particles& p, const PhysicsConfig& cfg, std::size_t i, double dt) {
    p.extra[i * p.n_extra] += dt * (p.v[0][i] * cfg.B0[1] - p.v[1][i] * cfg.B0[0]);
    if constexpr (Dim == 3) p.extra[i * p.n_extra + 1] -= dt * p.v[2][i];
  }

  template <int Dim>
  static void export_extra(const Particles& p, const PhysicsConfig& cfg, std::vector<io::Dataset>& out) {
    io::Dataset E{"EulerPotentials", p.n, 2, std::vector<double>(2 * p.n, 0.0), {}};
    for (std::size_t i = 0; i < p.n; ++i) {
      E.f[2 * i] = p.extra[i * p.n_extra];
      E.f[2 * i + 1] = p.extra[i * p.n_extra + 1] + (Dim > 2 ? p.x[2][i] - cfg.box_lo[2] : 0.0);
    }
    out.push_back(std::move(E));
  }
};

}  // namespace vpmhd::mhd
