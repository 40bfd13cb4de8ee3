#pragma once
#include "boundary/shearing_box.hpp"
#include "kernels/kernels.hpp"

namespace vpmhd {
namespace config {
class Params;
}

// Physics settings resolved once from the parameter file; read-only inside the pair loops.
struct PhysicsConfig {
  double gamma = 5.0 / 3.0;
  bool mfv = false;  // Hydro.scheme: mfv (face moves with the pair) or mfm (Lagrangian face)
  KernelType kernel = KernelType::CubicSpline;
  double n_ngb = 0;  // Eq. 13 target
  double h_tol = 1e-4;
  int h_max_iter = 50;
  double cond_max = 1000;  // E's condition number above which the face falls back to SPH-like
  double beta = 2.0;       // per-particle slope limiter (Hydro.slope_limiter_beta, resolved per dimension)
  double beta_B = 2.0;     // the same for B (MHD.field_slope_limiter_beta, resolved per scheme)
  bool pairwise_limiter = true;
  double pairwise_midpoint = 0.375;  // Hydro.pairwise_limiter_midpoint: psi2, the reach past the pair's mean
  bool first_order_retry = true;
  double u_floor = 1e-12;
  double dual_energy = 0;  // Hydro.dual_energy: the thermal fraction below which u comes from the entropy
  bool dual_energy_resync = false;  // Hydro.dual_energy_resync: reset E to the entropy's u after a kick
  double cfl = 0.3;
  // MHD (Eq. 3, 14-17)
  bool powell = true;
  bool dedner = true;
  double ch_factor = 0.5;  // c_h = ch_factor * max signal speed
  double cr = 0.03;        // tau = L / (c_r c_h): direct's and cg's (a vp or ep run takes 0.2)
  int cg_iterations = 3;
  double cg_tolerance = 1e-3;
  bool vp_smoothing = true;
  bool vp_volume_weights = true;     // MHD.vp_smoothing_weights: volume (V_j W_ij) or kernel (W_ij)
  double vp_smoothing_length = 0.95;  // MHD.vp_smoothing_length: the smoothing kernel's support over h
  bool vp_same_step_slopes = false;  // MHD.vp_same_step_slopes
  bool vp_induction_energy = true;   // MHD.vp_energy: induction (true) or total
  double vp_resistivity = 0;            // MHD.vp_resistivity: alpha of the sheet-restricted resistivity
  double vp_resistivity_threshold = 2;  // MHD.vp_resistivity_threshold
  double resistivity = 0;               // MHD.resistivity: a uniform eta on A_z (vp in 2D)
  bool resistive() const { return vp_resistivity > 0 || resistivity > 0; }
  // Runtime.order_independent_sums: the pair passes' sums compensated (src/core/compensated.hpp)
  bool order_independent_sums = false;
  double B0[3] = {0, 0, 0};  // mean field kept apart from the periodic potential (vp/ep)
  ShearingBox shear;         // the scene's shearing box, off elsewhere
  // A 2D flow with no out-of-plane velocity or field, found at start-up (Engine::decide_planar):
  // it stays so, and the scheme's potentials that only carry B_z need no gradients.
  bool planar = false;
  double box_lo[3] = {0, 0, 0};  // Box::lo, for what is written in the box's own coordinates
};

// Resolved once at start-up (src/time/simulation.cpp); dim picks the default neighbour number.
PhysicsConfig physics_from_params(const config::Params& prm, int dim);

}  // namespace vpmhd
