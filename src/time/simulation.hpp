#pragma once
// The public face of a run: built once from the parameters (dimension and MHD scheme become
// template arguments here, AthenaK-style), then stepped. Virtual calls happen per step, never
// inside the pair loops.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "geometry/cells.hpp"
#include "io/checkpoint.hpp"
#include "io/snapshot.hpp"

namespace vpmhd {
namespace config {
class Params;
}
namespace tasks {
struct TaskRecord;
struct Task;
}  // namespace tasks

struct Totals {
  double mass = 0;
  std::array<double, 3> momentum{0, 0, 0};
  double e_kin = 0, e_therm = 0, e_mag = 0;
  double divb_max = 0, divb_mean = 0;  // of h |div B| / |B|, the face field the step used
  double divb_own_max = 0, divb_own_mean = 0;  // the same of B's own face field (without psi's jump)
  long floored = 0;                    // particles whose thermal energy sits on Hydro.u_floor
  long fallbacks = 0;                  // HLLC/HLLD -> HLL fallbacks of the run so far
  long dual_energy = 0;                // particles whose thermal energy came from the entropy at their last kick
  double e_total() const { return e_kin + e_therm + e_mag; }
};

struct RunOptions {
  bool quiet = false;            // no per-step progress lines
  int threads = 0;               // 0 = Runtime.threads
  std::vector<long> dump_steps;  // --dump-tasks (merged with TaskDump.steps)
  bool write_output = true;      // snapshots, statistics, logs
  bool overwrite = false;        // --overwrite: remove another run's outputs from the directory first
};

class Simulation {
 public:
  virtual ~Simulation() = default;
  virtual void initialise() = 0;  // h, volumes, gradients and fluxes at t = 0
  virtual bool step() = 0;        // one step; false once time_end or max_steps is reached
  virtual int run() = 0;          // initialise, step to the end, write the output
  virtual Totals totals() const = 0;
  virtual const Particles& particles() const = 0;
  virtual const Box& box() const = 0;
  virtual double time() const = 0;
  virtual long steps_done() const = 0;
  virtual double dt_last() const = 0;
  virtual long particle_updates() const = 0;
  virtual double wall_seconds() const = 0;
  virtual long riemann_fallbacks() const = 0;  // HLLD -> HLL events
  virtual long riemann_retries() const = 0;    // first-order retries
  virtual int max_bin_gap() const = 0;         // largest neighbour bin difference in the last step
  virtual long woken() const = 0;              // particles woken early by the limiter so far
  // Whether the start-up found the flow planar (2D, no v_z, B_z or shear): vp then sums the
  // gradient of A_z alone.
  virtual bool planar() const = 0;
  // The /PartType0 datasets of a snapshot of the current state.
  virtual std::vector<io::Dataset> export_datasets() const = 0;
  // Every executed task of the last step run with recording on, and the graph behind them.
  virtual const std::vector<tasks::TaskRecord>& task_records() const = 0;
  virtual const std::vector<tasks::Task>& graph_tasks() const = 0;
  virtual const std::vector<std::pair<int, int>>& graph_edges() const = 0;
  // Writes a checkpoint of the current state into Snapshots.directory/restart; returns its path.
  virtual std::string checkpoint() = 0;
  // Continues from a checkpoint of a run with the same parameters (make_restarted_simulation).
  virtual void restore(const std::string& path, const io::CheckpointInfo& info) = 0;
};

// Refuses options that the scheme or the dimension does not define (config::ParamError naming
// the key): `check` calls it with the scene's dimension, the engine with the initial conditions'.
void refuse_unsupported(const config::Params& prm, int dim);

// Refuses parameters and an output directory that cannot work (config::ParamError), builds the
// scene and the engine.
std::unique_ptr<Simulation> make_simulation(const config::Params& params, const RunOptions& opts);

// The run a checkpoint file continues, with the parameters stored in it; it steps on bitwise
// as the interrupted run would have (docs/user_guide.md, "Restarts").
std::unique_ptr<Simulation> make_restarted_simulation(const std::string& checkpoint, const RunOptions& opts);

}  // namespace vpmhd
