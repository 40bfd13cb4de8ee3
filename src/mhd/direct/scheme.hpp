#pragma once
// MHD.scheme: direct — GIZMO's meshless MHD (Hopkins & Raives 2016, MNRAS 455, 51): V B evolved
// by the HLLD face fluxes, with the Powell 8-wave source and Dedner cleaning of the paper's
// Eq. 3 as face-integrated in Eq. 14-16, the cleaning speed of Eq. 17 and tau_i = L_i/(c_r c_h,i).
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/compensated.hpp"
#include "core/particles.hpp"
#include "hydro/config.hpp"
#include "io/snapshot.hpp"
#include "mhd/no_passes.hpp"
#include "riemann/hlld.hpp"
#include "scenes/scenes.hpp"
#include "tasks/task_types.hpp"

namespace vpmhd::mhd {

// The face physics shared by every scheme that carries a magnetic field.
struct FieldFaces : NoPasses {
  static constexpr bool has_B = true;
  static constexpr bool batched_faces = true;  // a scheme overriding a face hook below sets false
  static constexpr int n_cons = N_CONS_MAX;

  static constexpr int n_prim = N_PRIM_MAX;
  // The scheme's own MHD.dedner_cr (the paper's 0.03); with MHD.field_slope_limiter_beta automatic
  // its B takes Hydro.slope_limiter_beta's reach, uncapped.
  static constexpr double dedner_cr = 0.03;
  static constexpr double field_reach_max = std::numeric_limits<double>::infinity();

  // The field in the face frame, and HLLD (Miyoshi & Kusano 2005) to solve for the flux.
  static void face_field(const double* w, const double* n, const double* t1, const double* t2, riemann::FaceState& s) {
    const double* B = &w[W_BX];
    s.B[0] = B[0] * n[0] + B[1] * n[1] + B[2] * n[2];
    s.B[1] = B[0] * t1[0] + B[1] * t1[1] + B[2] * t1[2];
    s.B[2] = B[0] * t2[0] + B[1] * t2[1] + B[2] * t2[2];
  }
  static riemann::RiemannFlux solve(const riemann::FaceState& a, const riemann::FaceState& b, double gamma,
                                    riemann::FaceMotion motion) {
    return riemann::hlld(a, b, gamma, motion);
  }

  // Upper bound of the fast magnetosonic speed over directions, for the signal speed.
  static double signal_speed(const double* q, double gamma) {
    const double b2 = q[W_BX] * q[W_BX] + q[W_BY] * q[W_BY] + q[W_BZ] * q[W_BZ];
    return std::sqrt((gamma * q[W_P] + b2) / q[W_RHO]);
  }

  // Eq. 15-16: the single normal field and psi at the face, from the reconstructed states.
  template <int Dim, class Face>
  static void face_normal_field(const Particles& p, const PhysicsConfig& cfg, int i, int j, riemann::FaceState& L,
                                riemann::FaceState& R, Face& out) {
    const double ch = std::max(p.ch[i], p.ch[j]);
    double psiL = 0, psiR = 0;
    if (cfg.dedner) {
      psiL = L_psi(p, i);
      psiR = L_psi(p, j);
    }
    double Bn = 0.5 * (L.B[0] + R.B[0]);
    out.Bn_own = Bn;
    double psi = 0.5 * (psiL + psiR);
    if (ch > 0 && cfg.dedner) {
      Bn += (psiL - psiR) / (2.0 * ch);
      psi += 0.5 * ch * (L.B[0] - R.B[0]);
    }
    L.B[0] = R.B[0] = Bn;
    out.Bn = Bn;
    out.psi = psi;
    out.psiL = psiL;
    out.psiR = psiR;
    out.ch = ch;
  }
  static double L_psi(const Particles& p, int k) { return p.prim[k * p.n_prim + W_PSI]; }

  // Induction flux back in the lab frame. The face moves with w = v_frame (+ S_M n for the
  // Lagrangian face); the normal component carries -w_n B_n and the tangential -B_n v_t.
  template <int Dim, class Face>
  static void face_induction_flux(const riemann::RiemannFlux& rf, const double* n, const double* t1, const double* t2,
                                  const double* vf, const riemann::FaceState& L, riemann::FaceMotion motion,
                                  Face& out) {
    const double Bn = L.B[0];
    const double sm = motion == riemann::FaceMotion::Lagrangian ? rf.S_M : 0.0;
    for (int d = 0; d < 3; ++d) out.F[C_VBX + d] = rf.B[1] * t1[d] + rf.B[2] * t2[d] - Bn * (vf[d] + sm * n[d]);
    // psi is a specific quantity carried with the mass (GIZMO): an MFV mass flux takes the
    // upwind particle's psi; MFM's faces carry none.
    out.F[C_MPSI] = rf.mass * (rf.mass > 0 ? out.psiL : out.psiR);
  }

  // Eq. 14: (V div B)* and (V grad psi)*, outward from each particle.
  template <int Dim, class Face>
  static void face_sources(Particles& p, int i, int j, const double* A, double amag, const Face& f) {
    with_sums(p.compensated, [&](auto add) {
      if (p.active(i)) {
        add(p.divB[i], p.divB_c, i, f.Bn * amag);
        add(p.divB_own[i], p.divB_own_c, i, f.Bn_own * amag);
        for (int d = 0; d < Dim; ++d) add(p.gradpsi[i * 3 + d], p.gradpsi_c, i * 3 + d, f.psi * A[d]);
      }
      if (p.active(j)) {
        add(p.divB[j], p.divB_c, j, -(f.Bn * amag));
        add(p.divB_own[j], p.divB_own_c, j, -(f.Bn_own * amag));
        for (int d = 0; d < Dim; ++d) add(p.gradpsi[j * 3 + d], p.gradpsi_c, j * 3 + d, -(f.psi * A[d]));
      }
    });
  }

  // Powell and Dedner source terms of Eq. 14, applied once the face sums are complete, into
  // `du`: the step's exchange (dt = the completed step) and the rate (dt = 1).
  template <int Dim>
  static void end_flux(Particles& p, const PhysicsConfig& cfg, int i, double dt, double* du) {
    const double* q = &p.prim[i * p.n_prim];
    const double D = p.divB[i] * dt;
    const double G[3] = {p.gradpsi[i * 3] * dt, p.gradpsi[i * 3 + 1] * dt, p.gradpsi[i * 3 + 2] * dt};
    const double* B = &q[W_BX];
    const double* v = &q[W_VX];
    if (cfg.powell) {
      const double vb = v[0] * B[0] + v[1] * B[1] + v[2] * B[2];
      for (int d = 0; d < 3; ++d) {
        du[C_MOMX + d] -= D * B[d];
        du[C_VBX + d] -= D * v[d];
      }
      du[C_ENERGY] -= D * vb;
    }
    if (cfg.dedner) {
      const double ch = p.ch[i];
      for (int d = 0; d < 3; ++d) du[C_VBX + d] -= G[d];
      du[C_ENERGY] -= B[0] * G[0] + B[1] * G[1] + B[2] * G[2];
      double damp = 0;
      if (ch > 0) {
        const double V = p.volume[i];
        const double L = effective_size<Dim>(V);
        const double tau = L / (cfg.cr * ch);
        damp = p.cons[i * p.n_cons + C_MPSI] / tau * dt;
      }
      du[C_MPSI] -= D * q[W_RHO] * ch * ch + damp;
    }
  }

  // The magnetic energy |V B|^2 / 2V of a conserved field V B on volume V.
  static double field_energy(const double* vb, double V) {
    return 0.5 * (vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2]) / V;
  }

  // The field is what the fluxes made it: nothing to do once a kick completes the state.
  template <int Dim>
  static void after_kick(Particles&, const PhysicsConfig&, std::size_t) {}

  // L_i of the paper (Sec. 3.1): V, sqrt(2V/pi), (3V/4pi)^(1/3).
  template <int Dim>
  static double effective_size(double V) {
    if constexpr (Dim == 1)
      return V;
    else if constexpr (Dim == 2)
      return std::sqrt(2.0 * V / std::numbers::pi);
    else
      return std::cbrt(3.0 * V / (4.0 * std::numbers::pi));
  }


  // h |div B| / |B| of the face field the step used (psi's jump included: what Powell's terms
  // see), and of B's own face field (divb_own_measure), from the face sums of Eq. 14.
  template <int Dim>
  static double divb_measure(const Particles& p, const PhysicsConfig&, std::size_t i) {
    return divb_of(p, i, p.divB[i]);
  }
  template <int Dim>
  static double divb_own_measure(const Particles& p, const PhysicsConfig&, std::size_t i) {
    return divb_of(p, i, p.divB_own[i]);
  }
  static double divb_of(const Particles& p, std::size_t i, double vdivb) {
    const double* q = &p.prim[i * p.n_prim];
    const double b = std::sqrt(q[W_BX] * q[W_BX] + q[W_BY] * q[W_BY] + q[W_BZ] * q[W_BZ]);
    if (!(b > 0)) return 0.0;
    return p.h[i] * std::fabs(vdivb / p.volume[i]) / b;
  }
};

struct Direct : FieldFaces {
  static constexpr const char* name = "direct";
  template <int Dim>
  static constexpr int n_extra() {
    return 0;
  }
  template <int Dim>
  static constexpr int n_aux() {
    return 0;
  }

  template <int Dim>
  static void load(Particles& p, const PhysicsConfig&, const InitialConditions& ic, std::size_t i, double V) {
    double* c = &p.cons[i * p.n_cons];
    double b2 = 0;
    for (int d = 0; d < 3; ++d) {
      const double b = ic.B[i][d];
      c[C_VBX + d] = V * b;
      p.prim[i * p.n_prim + W_BX + d] = b;
      b2 += b * b;
    }
    c[C_ENERGY] += 0.5 * V * b2;
    c[C_MPSI] = 0;
  }
  template <int Dim>
  static void drift(Particles&, const PhysicsConfig&, std::size_t, double) {}
  template <int Dim>
  static void gradient_ghost(Particles&, const PhysicsConfig&, std::size_t) {}

  // Predicted B = (V B)/V and psi = (m psi)/m; returns the magnetic energy V B^2/2.
  template <int Dim>
  static double predict_field(Particles&, const PhysicsConfig&, std::size_t, const double* up, double V, double,
                              double* w) {
    double b2 = 0;
    for (int d = 0; d < 3; ++d) {
      w[W_BX + d] = up[C_VBX + d] / V;
      b2 += w[W_BX + d] * w[W_BX + d];
    }
    w[W_PSI] = up[C_MPSI] / up[C_MASS];
    return 0.5 * V * b2;
  }
  template <int Dim>
  static void field_at(const Particles& p, const PhysicsConfig&, std::size_t i, double* b) {
    for (int d = 0; d < 3; ++d) b[d] = p.cons[i * p.n_cons + C_VBX + d] / p.volume[i];
  }
  // The initial field on the kernel volumes (the ICs' m/rho differs from them slightly).
  template <int Dim>
  static void reset_field(Particles& p, const std::array<double, 3>& B, std::size_t i) {
    for (int d = 0; d < 3; ++d) p.cons[i * p.n_cons + C_VBX + d] = p.volume[i] * B[d];
  }
  template <int Dim>
  static double magnetic_energy(const Particles& p, const PhysicsConfig&, std::size_t i) {
    return field_energy(&p.cons[i * p.n_cons + C_VBX], p.volume[i]);
  }
  template <int Dim>
  static void export_extra(const Particles&, const PhysicsConfig&, std::vector<io::Dataset>&) {}
};

}  // namespace vpmhd::mhd
