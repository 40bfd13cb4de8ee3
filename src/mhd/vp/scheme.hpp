#pragma once
// MHD.scheme: vp — the paper's method (Sec. 2.1, 3.2): the periodic part A' of the vector
// potential per particle, B_d = B0 + curl A' from the Eq. 9 gradients, B the kernel-smoothed B_d
// (Eq. 19-20). In 3D A' drifts with Eq. 24 (Eq. 21's smoothed B in v x B, plus (v.grad)A'); in
// 2D all three components are kept (2.5D): the in-plane A_x, A_y drift with Eq. 24 and carry
// B_z, while the total A_z is carried unchanged (Eq. 22: with no gradient along z, Eq. 24's z
// component is exactly DA_z/Dt = 0); in 1D A_y and A_z are carried unchanged for the same reason
// (no gradients across the line). In a shearing box with the periodic gauge (docs/shearing_box.md)
// the in-plane drift sees v_z relative to the shear and gains q Omega A'_z along x. Powell and
// Dedner act on the face flux as in the paper (Sec. 3.1); B itself is always rebuilt from A.
#include <cmath>
#include <stdexcept>
#include <vector>

#include "mhd/potential.hpp"

namespace vpmhd::mhd {

struct VP : SmoothedPotential<VP> {
  static constexpr const char* name = "vp";
  static constexpr bool resistive = true;  // MHD.vp_resistivity, MHD.resistivity (2D, off by default)
  template <int Dim>
  static constexpr int n_extra() {
    return Dim == 1 ? 2 : 3;
  }
  // In a planar 2D flow v x B and A' have no in-plane part, so A_x and A_y stay zero (Eq. 24) and
  // only A_z, the paper's 2D potential (Eq. 22), needs its gradient.
  template <int Dim>
  static constexpr int planar_zero_extras() {
    return Dim == 2 ? 2 : 0;
  }

  template <int Dim>
  static void load_potentials(Particles& p, const InitialConditions& ic, std::size_t i) {
    double* e = &p.extra[i * p.n_extra];
    if constexpr (Dim == 1) {
      e[0] = ic.A[i][1];
      e[1] = ic.A[i][2];
    } else {
      for (int d = 0; d < 3; ++d) e[d] = ic.A[i][d];
    }
  }

  // d(potential k)/d(x_d) from the gradient array.
  static double dA(const Particles& p, std::size_t i, int k, int d) {
    return p.grad[(i * p.n_grad + p.n_prim + k) * 3 + d];
  }

  template <int Dim>
  static void field_from_potentials(const Particles& p, std::size_t i, double* b) {
    if constexpr (Dim == 1) {
      b[0] = 0;
      b[1] = -dA(p, i, 1, 0);
      b[2] = dA(p, i, 0, 0);
    } else if constexpr (Dim == 2) {
      b[0] = dA(p, i, 2, 1);
      b[1] = -dA(p, i, 2, 0);
      b[2] = dA(p, i, 1, 0) - dA(p, i, 0, 1);
    } else {
      b[0] = dA(p, i, 2, 1) - dA(p, i, 1, 2);
      b[1] = dA(p, i, 0, 2) - dA(p, i, 2, 0);
      b[2] = dA(p, i, 1, 0) - dA(p, i, 0, 1);
    }
  }

  // Eq. 24 in 3D and for the in-plane components in 2D: A' += dt (v x B + (v.grad) A'), with
  // last step's smoothed B and gradients. The components without a gradient along them (all in
  // 1D, A_z in 2D) carry the total potential unchanged (Eq. 22), so their periodic part only
  // moves against the mean field's linear potential: dA'/dt = v x B0 (exactly the displacement).
  template <int Dim>
  static void drift(Particles& p, const PhysicsConfig& cfg, std::size_t i, double dt) {
    const double* B0 = cfg.B0;
    if constexpr (Dim == 1) {
      p.extra[i * p.n_extra] += dt * (p.v[2][i] * B0[0] - p.v[0][i] * B0[2]);
      p.extra[i * p.n_extra + 1] += dt * (p.v[0][i] * B0[1] - p.v[1][i] * B0[0]);
    } else if constexpr (Dim == 2) {
      if (!cfg.planar) drift_in_plane(p, cfg, i, dt);
      p.extra[i * p.n_extra + 2] += dt * (p.v[0][i] * B0[1] - p.v[1][i] * B0[0]);
      if (cfg.resistive()) p.extra[i * p.n_extra + 2] += dt * p.aux[i * p.n_aux + AUX_LAP];
    }
    if constexpr (Dim == 3) {
      if (dt == 0) return;
      const double v[3] = {p.v[0][i], p.v[1][i], p.v[2][i]};
      const double* B = &p.prim[i * p.n_prim + W_BX];
      const double vxb[3] = {v[1] * B[2] - v[2] * B[1], v[2] * B[0] - v[0] * B[2], v[0] * B[1] - v[1] * B[0]};
      double* A = &p.extra[i * p.n_extra];
      for (int k = 0; k < 3; ++k) {
        double adv = 0;
        for (int d = 0; d < 3; ++d) adv += v[d] * dA(p, i, k, d);
        A[k] += dt * (vxb[k] + adv);
      }
    }
  }

  // Eq. 24's x and y components in 2D (no z derivatives). The periodic shearing-box gauge
  // removes the gradient part of the shear's v x B: v_z is taken relative to -q Omega x and
  // A'_x gains q Omega A'_z (docs/shearing_box.md); the paper's gauge uses the full v_z.
  static void drift_in_plane(Particles& p, const PhysicsConfig& cfg, std::size_t i, double dt) {
    if (dt == 0) return;
    double* A = &p.extra[i * p.n_extra];
    const double* B = &p.prim[i * p.n_prim + W_BX];
    const bool periodic = cfg.shear.on && cfg.shear.gauge == ShearGauge::periodic;
    const double S = cfg.shear.shear_rate();
    const double vx = p.v[0][i], vy = p.v[1][i];
    // The drift has moved x already: the shear is taken at the middle of the path.
    const double xm = cfg.shear.x_of(p.x[0][i] - 0.5 * dt * vx);
    const double vz = periodic ? p.v[2][i] + S * xm : p.v[2][i];
    const double vxb[2] = {vy * B[2] - vz * B[1], vz * B[0] - vx * B[2]};
    const double Az_mid = A[2] + 0.5 * dt * (vx * cfg.B0[1] - vy * cfg.B0[0]);  // A'_z halfway along
    const double gauge_x = periodic ? S * Az_mid : 0.0;
    for (int k = 0; k < 2; ++k) A[k] += dt * (vxb[k] + vx * dA(p, i, k, 0) + vy * dA(p, i, k, 1));
    A[0] += dt * gauge_x;
  }

  template <int Dim>
  static void export_extra(const Particles& p, const PhysicsConfig& cfg, std::vector<io::Dataset>& out) {
    io::Dataset A{"VectorPotential", p.n, 3, std::vector<double>(3 * p.n, 0.0), {}};
    for (std::size_t i = 0; i < p.n; ++i) {
      const double* e = &p.extra[i * p.n_extra];
      double* a = &A.f[3 * i];
      // The mean field's potential in the gauge the dimension allows: A0_z = B0x y - B0y x
      // (in-plane field), A0 = (0, B0z x, -B0y x) in 1D and, in 3D, A0 = B0 x x / 2.
      const double* lo = cfg.box_lo;  // in the box coordinates of the snapshot
      const double x = p.x[0][i] - lo[0], y = Dim > 1 ? p.x[1][i] - lo[1] : 0.0, z = Dim > 2 ? p.x[2][i] - lo[2] : 0.0;
      if constexpr (Dim == 1) {
        a[1] = e[0] + cfg.B0[2] * x;
        a[2] = e[1] - cfg.B0[1] * x;
      } else if constexpr (Dim == 2) {
        a[0] = e[0];
        a[1] = e[1];
        a[2] = e[2] + cfg.B0[0] * y - cfg.B0[1] * x;
      } else {
        a[0] = e[0] + 0.5 * (cfg.B0[1] * z - cfg.B0[2] * y);
        a[1] = e[1] + 0.5 * (cfg.B0[2] * x - cfg.B0[0] * z);
        a[2] = e[2] + 0.5 * (cfg.B0[0] * y - cfg.B0[1] * x);
      }
    }
    out.push_back(std::move(A));
  }
};

}  // namespace vpmhd::mhd
