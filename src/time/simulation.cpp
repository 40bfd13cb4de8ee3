#include "time/simulation.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "config/params.hpp"
#include "hydro/config.hpp"
#include "io/run_directory.hpp"
#include "mhd/schemes.hpp"
#include "scenes/mri.hpp"
#include "scenes/scenes.hpp"
#include "time/dispatch.hpp"
#include "time/memory.hpp"

namespace vpmhd {

PhysicsConfig physics_from_params(const config::Params& prm, int dim) {
  PhysicsConfig c;
  c.gamma = prm.get_double("Hydro.gamma");
  c.mfv = prm.get_string("Hydro.scheme") == "mfv";
  c.kernel = kernel_from_string(prm.get_string("Kernel.type"));
  c.n_ngb = prm.get_double("Kernel.neighbours");
  if (c.n_ngb <= 0)
    c.n_ngb = dim == 1 ? default_neighbours<1>() : dim == 2 ? default_neighbours<2>() : default_neighbours<3>();
  c.h_tol = prm.get_double("Kernel.h_tolerance");
  c.h_max_iter = static_cast<int>(prm.get_int("Kernel.h_max_iterations"));
  c.cond_max = prm.get_double("Kernel.condition_number_max");
  // A value in the schema's range `values`, or -1 for the automatic choice (`automatic` says what
  // that is); the schema lets through what lies between.
  auto value_or_automatic = [&](const std::string& key, const char* automatic, const char* values) {
    const double b = prm.get_double(key);
    if (b < 0 && b != -1) throw config::ParamError(key + ": allowed values: -1 (" + automatic + ") or " + values);
    return b;
  };
  auto reach = [&](const std::string& key, const char* automatic) {
    return value_or_automatic(key, automatic, "0 to 2");
  };
  // GIZMO's reach (2) lowers every 2D error measured but raises direct-MFM's Brio-Wu 1D L1(rho) by
  // a sixth (docs/accuracy.md, "The slope limiters against GIZMO's figures").
  const double beta = reach("Hydro.slope_limiter_beta", "by dimension");
  c.beta = beta >= 0 ? beta : dim == 1 ? 1.0 : 2.0;
  c.pairwise_limiter = prm.get_bool("Hydro.pairwise_limiter");
  c.pairwise_midpoint = prm.get_double("Hydro.pairwise_limiter_midpoint");
  // "The scheme's own" values live with each scheme (src/mhd/*/scheme.hpp, with their reasons).
  const mhd::SchemeDefaults own = mhd::defaults_of(mhd::AllSchemes{}, prm.get_string("MHD.scheme"));
  const double beta_B = reach("MHD.field_slope_limiter_beta", "the scheme's own");
  c.beta_B = beta_B >= 0 ? beta_B : std::min(own.field_reach_max, c.beta);
  c.first_order_retry = prm.get_bool("Hydro.riemann_first_order_retry");
  c.u_floor = prm.get_double("Hydro.u_floor");
  c.dual_energy = prm.get_double("Hydro.dual_energy");
  c.dual_energy_resync = prm.get_bool("Hydro.dual_energy_resync");
  c.cfl = prm.get_double("TimeIntegration.cfl");
  c.powell = prm.get_bool("MHD.powell");
  c.dedner = prm.get_bool("MHD.dedner");
  c.ch_factor = prm.get_double("MHD.dedner_ch_factor");
  const double cr = value_or_automatic("MHD.dedner_cr", "the scheme's own", "0 to 10");
  c.cr = cr >= 0 ? cr : own.dedner_cr;
  c.cg_iterations = static_cast<int>(prm.get_int("MHD.cg_iterations"));
  c.cg_tolerance = prm.get_double("MHD.cg_tolerance");
  c.vp_smoothing = prm.get_bool("MHD.vp_smoothing");
  c.vp_volume_weights = prm.get_string("MHD.vp_smoothing_weights") == "volume";
  c.vp_smoothing_length = prm.get_double("MHD.vp_smoothing_length");
  c.vp_same_step_slopes = prm.get_bool("MHD.vp_same_step_slopes");
  c.vp_induction_energy = prm.get_string("MHD.vp_energy") == "induction";
  c.vp_resistivity = prm.get_double("MHD.vp_resistivity");
  c.vp_resistivity_threshold = prm.get_double("MHD.vp_resistivity_threshold");
  c.resistivity = prm.get_double("MHD.resistivity");
  c.order_independent_sums = prm.get_bool("Runtime.order_independent_sums");
  return c;
}

void refuse_unsupported(const config::Params& prm, int dim) {
  const std::string scheme = prm.get_string("MHD.scheme");
  for (const char* key : {"MHD.vp_resistivity", "MHD.resistivity"})
    if (prm.get_double(key) > 0 && (scheme != "vp" || dim != 2))
      throw config::ParamError(std::string(key) + ": allowed only with MHD.scheme=vp in 2D (0 turns it off)");
}

namespace {

std::unique_ptr<Simulation> make_engine(const config::Params& prm, InitialConditions&& ic, const RunOptions& opts,
                                        const std::string& scheme) {
  refuse_unsupported(prm, ic.box.dim);
  switch (ic.box.dim) {
    case 1: return make_engine_1d(prm, std::move(ic), opts, scheme);
    case 2: return make_engine_2d(prm, std::move(ic), opts, scheme);
    case 3: return make_engine_3d(prm, std::move(ic), opts, scheme);
    default: break;
  }
  throw config::ParamError("Scene.dimension=" + std::to_string(ic.box.dim) + ": allowed values: 1, 2, 3");
}

// Params load from a file: the checkpoint's text goes through a private temporary one.
config::Params params_from_text(const std::string& yaml, const std::string& checkpoint,
                                const std::vector<std::string>& sets) {
  namespace fs = std::filesystem;
  const fs::path tmp = fs::temp_directory_path() / ("vpmhd_restart_" + std::to_string(::getpid()) + ".yml");
  {
    std::ofstream f(tmp);
    f << yaml;
    if (!f.flush()) throw std::runtime_error(tmp.string() + ": cannot write the checkpoint's parameters");
  }
  try {
    config::Params prm = config::Params::load(tmp.string(), sets);
    fs::remove(tmp);
    prm.validate();
    return prm;
  } catch (const config::ParamError& e) {
    fs::remove(tmp);
    throw config::ParamError(checkpoint + ": /Parameters/yaml: " + e.what());
  }
}

}  // namespace

std::unique_ptr<Simulation> make_simulation(const config::Params& prm, const RunOptions& opts) {
  refuse_too_large(estimate_memory(prm), prm);
  InitialConditions ic = make_scene(prm);  // a bad IC file is named before the directory is looked at
  if (opts.write_output) io::refuse_used_directory(prm, opts.overwrite);
  return make_engine(prm, std::move(ic), opts, prm.get_string("MHD.scheme"));
}

std::unique_ptr<Simulation> make_restarted_simulation(const std::string& checkpoint, const RunOptions& opts) {
  io::CheckpointInfo info;
  try {
    info = io::read_checkpoint_info(checkpoint);
  } catch (const std::runtime_error& e) { throw config::ParamError(e.what()); }
  // The run continues in the directory that holds the checkpoint (OUTPUT/restart/), wherever the
  // run directory has been moved since.
  std::string dir = std::filesystem::absolute(checkpoint).parent_path().parent_path().string(), quoted;
  for (char ch : dir) quoted += (ch == '"' || ch == '\\') ? std::string("\\") + ch : std::string(1, ch);
  std::vector<std::string> sets{"Snapshots.directory=\"" + quoted + "\""};
  // Checkpoints from before the pairwise limiter's midpoint was a parameter were run with 0.25.
  if (info.params_yaml.find("pairwise_limiter_midpoint:") == std::string::npos)
    sets.emplace_back("Hydro.pairwise_limiter_midpoint=0.25");
  // ... and those from before the smoothing's support was a parameter, with the kernel's own.
  if (info.params_yaml.find("vp_smoothing_length:") == std::string::npos)
    sets.emplace_back("MHD.vp_smoothing_length=1");
  const config::Params prm = params_from_text(info.params_yaml, checkpoint, sets);
  InitialConditions ic;  // no particles: they come from the checkpoint
  ic.box.dim = info.dimension;
  ic.box.shear = scene_shearing_box(prm);
  ic.time = info.t_begin;
  auto sim = make_engine(prm, std::move(ic), opts, info.mhd_scheme);
  // A checkpoint this build cannot continue (arrays of other widths, a part missing) is bad
  // input, as a damaged one is: exit 2, before anything is written.
  try {
    sim->restore(checkpoint, info);
  } catch (const std::runtime_error& e) { throw config::ParamError(e.what()); }
  return sim;
}

}  // namespace vpmhd
