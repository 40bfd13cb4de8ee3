#pragma once
// MHD.scheme: none — pure hydrodynamics. Implements every hook of the scheme interface
// (src/mhd/scheme.hpp) as nothing, so the engine and the pair loops call the hooks without asking
// which scheme runs, and a hydro run compiles to code without any magnetic term.
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/particles.hpp"
#include "hydro/config.hpp"
#include "io/snapshot.hpp"
#include "mhd/no_passes.hpp"
#include "riemann/face_state.hpp"
#include "riemann/hllc.hpp"
#include "scenes/scenes.hpp"
#include "tasks/task_types.hpp"

namespace vpmhd::mhd {

struct None : NoPasses {
  static constexpr const char* name = "none";
  static constexpr bool has_B = false;
  static constexpr int n_cons = N_CONS_HYDRO;  // mass, momentum, energy
  static constexpr int n_prim = N_PRIM_HYDRO;
  // The scheme's own MHD.dedner_cr and cap on B's limiter reach (no field: neither is read).
  static constexpr double dedner_cr = 0.03;
  static constexpr double field_reach_max = std::numeric_limits<double>::infinity();
  template <int Dim>
  static constexpr int n_extra() {
    return 0;
  }
  template <int Dim>
  static constexpr int n_aux() {
    return 0;
  }

  // Particle state.
  template <int Dim>
  static void load(Particles&, const PhysicsConfig&, const InitialConditions&, std::size_t, double) {}
  template <int Dim>
  static void reset_field(Particles&, const std::array<double, 3>&, std::size_t) {}
  template <int Dim>
  static void after_kick(Particles&, const PhysicsConfig&, std::size_t) {}
  template <int Dim>
  static void drift(Particles&, const PhysicsConfig&, std::size_t, double) {}
  template <int Dim>
  static void gradient_ghost(Particles&, const PhysicsConfig&, std::size_t) {}
  template <int Dim>
  static double predict_field(Particles&, const PhysicsConfig&, std::size_t, const double*, double, double, double*) {
    return 0.0;
  }
  template <int Dim>
  static void end_flux(Particles&, const PhysicsConfig&, std::size_t, double, double*) {}

  // Faces.
  static void face_field(const double*, const double*, const double*, const double*, riemann::FaceState& s) {
    s.B[0] = s.B[1] = s.B[2] = 0;
  }
  template <int Dim, class Face>
  static void face_normal_field(const Particles&, const PhysicsConfig&, int, int, riemann::FaceState&,
                                riemann::FaceState&, Face&) {}
  static riemann::RiemannFlux solve(const riemann::FaceState& a, const riemann::FaceState& b, double gamma,
                                    riemann::FaceMotion motion) {
    return riemann::hllc(a, b, gamma, motion);
  }
  template <int Dim, class Face>
  static void face_induction_flux(const riemann::RiemannFlux&, const double*, const double*, const double*,
                                  const double*, const riemann::FaceState&, riemann::FaceMotion, Face&) {}
  static double signal_speed(const double* q, double gamma) { return std::sqrt(gamma * q[W_P] / q[W_RHO]); }
  template <int Dim, class Face>
  static void face_sources(Particles&, int, int, const double*, double, const Face&) {}

  // Diagnostics and output.
  template <int Dim>
  static void field_at(const Particles&, const PhysicsConfig&, std::size_t, double* b) {
    b[0] = b[1] = b[2] = 0;
  }
  template <int Dim>
  static double magnetic_energy(const Particles&, const PhysicsConfig&, std::size_t) {
    return 0.0;
  }
  template <int Dim>
  static double divb_measure(const Particles&, const PhysicsConfig&, std::size_t) {
    return 0.0;
  }
  template <int Dim>
  static double divb_own_measure(const Particles&, const PhysicsConfig&, std::size_t) {
    return 0.0;
  }
  template <int Dim>
  static void export_extra(const Particles&, const PhysicsConfig&, std::vector<io::Dataset>&) {}
};

}  // namespace vpmhd::mhd
