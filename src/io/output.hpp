#pragma once
// Everything a run writes beside its snapshots: the parameters used, statistics.csv (one row
// per step), SWIFT's timesteps log with provenance in its header, progress lines, task dumps.
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/progress.hpp"
#include "io/snapshot.hpp"

#include "tasks/graph.hpp"

namespace vpmhd {
class Simulation;
struct Totals;
namespace config {
class Params;
}

namespace io {

class RunOutput {
 public:
  // A new run (refusing a directory with another run's outputs unless overwrite), or, with
  // resume, the continuation of the run whose checkpoint gave these counters.
  RunOutput(const config::Params& prm, bool quiet, int dim, const char* scheme, const OutputCounters* resume = nullptr,
            bool overwrite = false);
  void step_row(long step, double time, double dt, const std::vector<long>& active_per_bin, long active,
                const Totals& t, double wall_ms);
  void snapshot(const Simulation& sim, double time);
  // The two halves of snapshot() for a snapshot that all ranks write: the next file's path (its
  // number taken), and the XDMF sidecars once it is complete (`data` names the datasets and
  // their columns; `npart` is every rank's particles).
  std::string next_snapshot_path();
  void snapshot_written(const std::string& path, double time, long long npart, std::vector<Dataset> data);
  // `rank_of` gives each task's rank when the tasks of several ranks are dumped together.
  void task_dump(long step, const std::vector<tasks::Task>& tasks, const std::vector<std::pair<int, int>>& edges,
                 const std::vector<tasks::TaskRecord>& records, const std::vector<int>* rank_of = nullptr);
  void finish(long steps, long updates, double wall_s, std::size_t n, std::size_t bytes_pp, long fallbacks,
              long retries);
  const std::string& directory() const { return dir_; }
  // What a checkpoint records to continue these files (the logs are flushed first).
  OutputCounters counters();
  void message(const std::string& line);  // a progress line, when progress lines are on
  void log_line(const std::string& line);  // a comment line in timesteps.txt (and a progress line)

 private:
  void open_fresh(bool overwrite, const char* scheme);
  void reopen(const OutputCounters& c);
  void open_log(std::ofstream& f, const char* name, std::ios::openmode mode);
  void flush_logs();

  const config::Params& prm_;
  std::string dir_, dump_dir_, basename_;
  bool progress_;
  std::unique_ptr<Progress> meter_;
  std::vector<std::string> xdmf_grids_;  // one per snapshot written, for snapshots.xmf
  bool stats_enabled_;
  long stats_every_;
  int snap_count_ = 0;
  int dim_;
  std::ofstream stats_, timesteps_;
};

// Write the current state as a snapshot at `path` (temporary name, then rename); returns the
// /PartType0 datasets written.
std::vector<Dataset> write_state(const std::string& path, const Simulation& sim, const config::Params& prm, int dim);
// The header and /Parameters of a snapshot of `sim` holding npart particles.
SnapshotHeader state_header(const Simulation& sim, int dim, long long npart);
std::vector<std::pair<std::string, std::string>> snapshot_params(const config::Params& prm);

}  // namespace io
}  // namespace vpmhd
