// The table of every run-time parameter. To add a key, append a row: rows of one section need
// not be adjacent (to_yaml() groups them), and the default is YAML text, as a user would write it.
#include "config/params.hpp"

namespace vpmhd::config {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

ParamSpec real(std::string key, std::string def, double min, double max, std::string doc) {
  return {std::move(key), Type::Double, std::move(def), std::move(doc), {}, min, max};
}
ParamSpec integer(std::string key, std::string def, double min, double max, std::string doc) {
  return {std::move(key), Type::Int, std::move(def), std::move(doc), {}, min, max};
}
ParamSpec flag(std::string key, std::string def, std::string doc) {
  return {std::move(key), Type::Bool, std::move(def), std::move(doc), {}, -inf, inf};
}
ParamSpec text(std::string key, std::string def, std::string doc, std::vector<std::string> allowed = {}) {
  return {std::move(key), Type::String, std::move(def), std::move(doc), std::move(allowed), -inf, inf};
}
ParamSpec reals(std::string key, std::string def, double min, double max, std::string doc) {
  return {std::move(key), Type::DoubleList, std::move(def), std::move(doc), {}, min, max};
}
ParamSpec integers(std::string key, std::string def, double min, double max, std::string doc) {
  return {std::move(key), Type::IntList, std::move(def), std::move(doc), {}, min, max};
}

std::vector<ParamSpec> build() {
  return {
      // Scene
      text("Scene.name", "\"\"", "built-in scene to run, or ic_file to read initial conditions",
           {"sod_1d", "gresho_2d", "brio_wu", "brio_wu_1d", "orszag_tang_2d", "orszag_tang_3d", "field_loop_2d",
            "sedov_2d", "mhd_blast_2d", "mri_2d", "mri_2d_netflux", "uniform", "ic_file"}),
      integer("Scene.resolution", "64", 2, 1e5,
              "particles per unit length along x in the densest initial state (or of the uniform lattice)"),
      text("Scene.ic_file", "\"\"", "path of an HDF5 IC file, used when Scene.name is ic_file"),
      real("Scene.B0", "1.0", 0, 1e6, "magnetic field strength of the scene (its meaning is scene-specific)"),
      reals("Scene.velocity", "[]", -1e30, 1e30,
            "uniform: a bulk velocity; when given, the box moves rigidly (only positions are perturbed); "
            "mri_2d*: added to the shear flow (a uniform epicycle)"),
      integer("Scene.slab_layers", "0", 0, 1e5,
              "orszag_tang_3d: 0 for the unit cube, else a periodic slab this many lattice layers thick; "
              "mri_2d*: else a radially narrow box this many layers wide (the channel mode needs no width)"),
      real("Scene.eps_p", "0.2", 0, 1, "perturbation amplitude of the scene (its meaning is scene-specific)"),
      real("Scene.perturbation", "0.0", 0, 1, "relative lattice/velocity perturbation used by test scenes"),
      integer("Scene.seed", "42", 0, 2147483647, "random seed of the perturbations"),
      integer("Scene.dimension", "0", 0, 3, "0 = the scene's native dimension"),

      // Hydro
      text("Hydro.scheme", "mfm", "meshless finite mass or finite volume", {"mfm", "mfv"}),
      real("Hydro.gamma", "1.6666666666666667", 1.0001, 10, "adiabatic index"),
      real("Hydro.slope_limiter_beta", "-1", -1, 2,
           "per-particle slope limiter: how far (x 1/2 the neighbour reach) a slope may run before it is cut to the "
           "neighbours' extrema (0: off; -1: 1 in 1D, 2 in 2D and 3D, where 2 is GIZMO's a_limiter = 0.25)"),
      flag("Hydro.pairwise_limiter", "true", "apply the pairwise limiter to reconstructed face states"),
      real("Hydro.pairwise_limiter_midpoint", "0.375", 0, 0.5,
           "pairwise limiter: how far past the pair's mean a face value may lie, in units of the pair's jump (GIZMO's "
           "0.375)"),
      flag("Hydro.riemann_first_order_retry", "true",
           "retry a failed Riemann solve with first-order (unreconstructed) states"),
      real("Hydro.u_floor", "1e-12", 0, 1e10, "floor on the specific internal energy"),
      real("Hydro.dual_energy", "1e-3", 0, 1,
           "dual energy: where u from the total energy is below this fraction of the kinetic plus magnetic "
           "energy, u comes from the entropy P/rho^gamma (0: never)"),
      flag("Hydro.dual_energy_resync", "false",
           "after a kick that took u from the entropy, reset the total energy to it (not conservative)"),
      text("Hydro.floor_policy", "warn", "particles on Hydro.u_floor: warn at the end of the run, or stop at once",
           {"warn", "stop"}),

      // MHD
      text("MHD.scheme", "none", "magnetic field treatment", {"none", "direct", "cg", "vp", "ep"}),
      real("MHD.field_slope_limiter_beta", "-1", -1, 2,
           "Hydro.slope_limiter_beta for the reconstructed B; -1: the scheme's own (vp, ep: at most 1; direct, cg: "
           "Hydro.slope_limiter_beta)"),
      flag("MHD.powell", "true", "Powell 8-wave source terms"),
      flag("MHD.dedner", "true", "Dedner divergence cleaning"),
      real("MHD.dedner_ch_factor", "0.5", 0, 10, "c_h = factor * max signal speed"),
      real("MHD.dedner_cr", "-1", -1, 10,
           "damping: tau = L/(c_r c_h); -1: the scheme's own (vp, ep: 0.2; direct, cg: 0.03, the paper's Eq. 17)"),
      integer("MHD.cg_iterations", "3", 0, 100, "constrained-gradient iterations per step"),
      real("MHD.cg_tolerance", "1e-3", 0, 1, "constrained-gradient convergence tolerance"),
      flag("MHD.vp_smoothing", "true", "smooth B_d = curl A by the kernel convolution of Eq. 19-20 (vp, ep)"),
      text("MHD.vp_smoothing_weights", "volume",
           "weights of the smoothing sum: volume (V_j W_ij) or kernel (W_ij alone, Eq. 20 as printed)",
           {"volume", "kernel"}),
      real("MHD.vp_smoothing_length", "0.95", 0.3, 1,
           "support of the smoothing kernel of Eq. 19-20 over the particle's h (vp, ep; 1: the paper's)"),
      text("MHD.vp_energy", "induction",
           "thermal energy of vp, ep: induction (changes as the face fluxes and the field they induce say) or "
           "total (E - E_kin - E_mag with the field from A: conservative, the mismatch becomes heat)",
           {"induction", "total"}),
      flag("MHD.vp_same_step_slopes", "false",
           "reconstruct the smoothed B and its pressure with their own gradients, taken after the smoothing (vp, ep)"),
      real("MHD.vp_resistivity", "0", 0, 10,
           "alpha of a resistivity on A_z restricted to current sheets, eta = alpha s c_f L / 2 (vp in 2D; 0: off)"),
      real("MHD.vp_resistivity_threshold", "2", 0, 1000,
           "the sheet switch s ramps from 0 where L |lap A_z| / |B| is this to 1 two above it"),
      real("MHD.resistivity", "0", 0, 1,
           "a uniform resistivity eta on A_z, DA_z/Dt = eta lap A_z, with its Ohmic heat (vp in 2D; 0: off)"),
      reals("MHD.B0", "[]", -inf, inf, "mean field kept apart from A' for vp in periodic boxes; [] = scene default"),

      // ShearingBox
      text("ShearingBox.gauge", "periodic",
           "vector potential in the shearing box: periodic (the shear's gradient part gauged away, "
           "docs/shearing_box.md) or paper (the paper's Sec. 4.4: A1, A3 change sign across x)",
           {"periodic", "paper"}),

      // Kernel
      text("Kernel.type", "cubic_spline", "smoothing kernel", {"cubic_spline", "wendland_c2", "wendland_c4"}),
      real("Kernel.neighbours", "0", 0, 1000, "effective neighbour number; 0 = dimension default 4.5/20/32"),
      real("Kernel.h_tolerance", "1e-4", 1e-12, 0.1, "relative tolerance of the smoothing-length iteration"),
      integer("Kernel.h_max_iterations", "50", 1, 1000, "maximum smoothing-length iterations"),
      real("Kernel.condition_number_max", "1000", 1, 1e12, "largest accepted condition number of the gradient matrix"),

      // TimeIntegration
      real("TimeIntegration.time_end", "0.2", 0, 1e30, "end time of the run"),
      real("TimeIntegration.cfl", "0.3", 1e-6, 1, "Courant factor"),
      integer("TimeIntegration.max_steps", "0", 0, 1e12, "0 = unlimited"),
      flag("TimeIntegration.global_step", "false",
           "false: hierarchical individual steps; true: every particle on the smallest step (for comparison)"),
      real("TimeIntegration.dt_min", "1e-12", 0, 1e30, "smallest allowed time step"),
      real("TimeIntegration.dt_max", "1e30", 0, 1e30, "largest allowed time step"),

      // Snapshots
      text("Snapshots.directory", "output", "output directory"),
      text("Snapshots.basename", "snapshot", "snapshot file name prefix"),
      reals("Snapshots.times", "[]", 0, inf, "output times, e.g. [0.1, 0.2]"),
      flag("Snapshots.write_initial", "true", "write a snapshot of the initial state"),
      flag("Snapshots.write_final", "true", "write a snapshot at the end of the run"),

      // Statistics
      flag("Statistics.enabled", "true", "write statistics.csv"),
      integer("Statistics.every", "1", 1, 1e9, "steps between statistics rows"),
      flag("Statistics.progress", "true",
           "progress lines on stdout (a bar on a terminal), see Runtime.progress_seconds"),

      // Restarts
      flag("Restarts.enabled", "false",
           "write checkpoints every delta_steps / delta_minutes and at the end (signals always write one)"),
      integer("Restarts.delta_steps", "0", 0, 1e12, "steps between checkpoints; 0 = not by steps"),
      real("Restarts.delta_minutes", "60", 0, 1e9, "wall-clock minutes between checkpoints; 0 = not by time"),

      // Runtime
      integer("Runtime.threads", "0", 0, 4096, "0 = all cores"),
      integer("Runtime.cell_split_size", "32", 1, 1e6, "max particles in a tree leaf"),
      integer("Runtime.task_size", "256", 1, 1e7, "target particles per top-level cell"),
      flag("Runtime.serial", "false", "run tasks one after another in a fixed order, for debugging"),
      text("Runtime.scheduler", "owner_queues",
           "owner_queues: each thread runs the tasks of its own cells first; flow_graph: oneTBB's flow graph "
           "runs a ready task on any free thread",
           {"owner_queues", "flow_graph"}),
      flag("Runtime.order_independent_sums", "false",
           "compensated neighbour sums: the same bits in any summation order (mirror-symmetric scenes stay "
           "symmetric), at about a fifth more run time"),
      real("Runtime.rebalance_threshold", "0.1", 0, 1e9,
           "with ranks: repartition (METIS on measured task costs) when the slowest rank's work exceeds the mean by "
           "this"),
      integer("Runtime.rebalance_every", "100", 1, 1e12, "with ranks: steps between imbalance checks"),
      real("Runtime.progress_seconds", "10", 0, 1e9, "wall seconds between progress lines; 0 = every step"),
      real("Runtime.max_memory", "0", 0, 1e9,
           "GiB a run may use (check and run refuse larger ones); 0 = the memory available now"),

      // TaskDump
      flag("TaskDump.enabled", "false", "dump task timings at TaskDump.steps"),
      integers("TaskDump.steps", "[]", 0, inf, "steps to dump"),
      text("TaskDump.directory", "\"\"", "\"\" = Snapshots.directory"),
  };
}

}  // namespace

const std::vector<ParamSpec>& schema() {
  static const std::vector<ParamSpec> table = build();
  return table;
}

}  // namespace vpmhd::config
