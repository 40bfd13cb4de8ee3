#pragma once
// When a run writes checkpoints (docs/user_guide.md, "Restarts"): every Restarts.delta_steps
// steps and Restarts.delta_minutes of wall time, at the end (all three with
// Restarts.enabled), and whenever SIGTERM, SIGINT or SIGUSR1 arrived during a step (always: it is
// the only way to continue a killed run). The engine writes the state; this decides when, names
// the file, records what is not in the state and publishes the file once it is complete.
#include <chrono>
#include <iosfwd>
#include <string>

#include "io/checkpoint.hpp"

namespace vpmhd {
namespace config {
class Params;
}

class Checkpointer {
 public:
  Checkpointer(const config::Params& prm, int dim, const char* scheme);

  // After a step: whether a checkpoint is due now. A signal received during the step makes it
  // due; SIGTERM and SIGINT also set stop_signal(). With ranks, `agreed` holds the signal any
  // rank had received and whether any rank's wall-clock interval was up, from the end-of-step
  // record, so that every rank decides alike.
  struct Agreed {
    int signal = 0;
    bool time_up = false;
  };
  bool due(long steps, const Agreed* agreed = nullptr);
  bool time_up() const;
  int stop_signal() const { return stop_signal_; }
  bool at_end(long steps) const { return enabled_ && steps != last_step_; }  // unless just written

  // The next checkpoint's path and its header (parameters, provenance, number).
  io::CheckpointInfo next(std::string& path) const;
  // Called once the file is complete: points restart/latest at it, drops older ones (`publish`
  // false on the ranks other than 0, which only keep count).
  void written(const std::string& path, const io::CheckpointInfo& info, bool publish = true);
  void resumed_from(int number) { number_ = number; }

  // The line printed when a signal stops the run; returns the exit status, 128 + the signal.
  int stop_message(std::ostream& err, long step, double time) const;
  // The line printed when a restart finds its run already complete; returns 0.
  int finished_message(std::ostream& err, long step, double time) const;

 private:
  using clock = std::chrono::steady_clock;
  const config::Params& prm_;
  int dim_;
  std::string scheme_, dir_, last_path_;
  bool enabled_ = false;
  long delta_steps_ = 0;
  double delta_minutes_ = 0;
  int number_ = 0, stop_signal_ = 0;
  long last_step_ = -1;
  clock::time_point last_ = clock::now();
};

}  // namespace vpmhd
