#pragma once
// The MHD scheme interface. A scheme is a folder under src/mhd/ holding one struct with these
// static hooks, all resolved at compile time (AthenaK-style dispatch: MHD.scheme picks the
// template instance once, in time/dispatch_impl.hpp). `none` implements every hook as nothing,
// so neither the engine nor the pair loops ask which scheme runs. docs/architecture.md says what
// each hook is for and when the step calls it.
#include <array>
#include <concepts>
#include <cstddef>
#include <vector>

#include "core/particles.hpp"
#include "hydro/config.hpp"
#include "io/snapshot.hpp"
#include "riemann/face_state.hpp"
#include "scenes/scenes.hpp"
#include "tasks/task_types.hpp"

namespace vpmhd::mhd {

// What the pair hooks may be handed: the pass context of src/hydro/passes.hpp (any type with the
// particles, kernel and configuration) is checked where it is used.
struct FaceStub {
  double F[N_CONS_MAX] = {};
  double vsig = 0, Bn = 0, psi = 0, psiL = 0, psiR = 0, ch = 0;
};

template <class S, int Dim = 2>
concept MhdScheme = requires(Particles& p, const Particles& cp, const PhysicsConfig& cfg, const InitialConditions& ic,
                             std::size_t i, double x, const double* q, double* w, riemann::FaceState& fs,
                             const riemann::RiemannFlux& rf, FaceStub& face, std::vector<io::Dataset>& out,
                             const std::array<double, 3>& B) {
  { S::name } -> std::convertible_to<const char*>;
  { S::has_B } -> std::convertible_to<bool>;
  { S::batched_faces } -> std::convertible_to<bool>;  // FieldFaces' face hooks, as face_batch.hpp solves them
  { S::n_cons } -> std::convertible_to<int>;
  { S::n_prim } -> std::convertible_to<int>;
  { S::dedner_cr } -> std::convertible_to<double>;        // MHD.dedner_cr = -1
  { S::field_reach_max } -> std::convertible_to<double>;  // MHD.field_slope_limiter_beta = -1
  { S::template n_extra<Dim>() } -> std::convertible_to<int>;
  { S::template n_aux<Dim>() } -> std::convertible_to<int>;
  { S::passes(cfg) } -> std::same_as<std::vector<const tasks::Pass*>>;
  { S::pass_reach(tasks::pass::density, cfg) } -> std::same_as<double>;
  { S::template planar_zero_extras<Dim>() } -> std::convertible_to<int>;
  // particle state: loading, the drift, the gradient ghost, the predicted field, the sources
  S::template load<Dim>(p, cfg, ic, i, x);
  S::template reset_field<Dim>(p, B, i);
  S::template drift<Dim>(p, cfg, i, x);
  S::template gradient_ghost<Dim>(p, cfg, i);
  { S::template predict_field<Dim>(p, cfg, i, q, x, x, w) } -> std::same_as<double>;
  S::template end_flux<Dim>(p, cfg, i, x, w);
  S::template after_kick<Dim>(p, cfg, i);
  // faces
  S::face_field(q, q, q, q, fs);
  S::template face_normal_field<Dim>(cp, cfg, 0, 1, fs, fs, face);
  { S::solve(fs, fs, x, riemann::FaceMotion::Lagrangian) } -> std::same_as<riemann::RiemannFlux>;
  S::template face_induction_flux<Dim>(rf, q, q, q, q, fs, riemann::FaceMotion::Lagrangian, face);
  { S::signal_speed(q, x) } -> std::same_as<double>;
  S::template face_sources<Dim>(p, 0, 1, q, x, face);
  // diagnostics and output
  S::template field_at<Dim>(cp, cfg, i, w);
  { S::template magnetic_energy<Dim>(cp, cfg, i) } -> std::same_as<double>;
  { S::template divb_measure<Dim>(cp, cfg, i) } -> std::same_as<double>;
  { S::template divb_own_measure<Dim>(cp, cfg, i) } -> std::same_as<double>;
  S::template export_extra<Dim>(cp, cfg, out);
};

}  // namespace vpmhd::mhd
