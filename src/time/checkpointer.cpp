#include "time/checkpointer.hpp"

#include <csignal>
#include <filesystem>
#include <stdexcept>
#include <ostream>

#include "build_info.hpp"
#include "config/params.hpp"
#include "io/run_directory.hpp"
#include "time/signals.hpp"

namespace vpmhd {

Checkpointer::Checkpointer(const config::Params& prm, int dim, const char* scheme)
    : prm_(prm), dim_(dim), scheme_(scheme) {
  dir_ = prm.get_string("Snapshots.directory");
  enabled_ = prm.get_bool("Restarts.enabled");
  delta_steps_ = prm.get_int("Restarts.delta_steps");
  delta_minutes_ = prm.get_double("Restarts.delta_minutes");
}

bool Checkpointer::time_up() const {
  const double minutes = std::chrono::duration<double>(clock::now() - last_).count() / 60.0;
  return enabled_ && delta_minutes_ > 0 && minutes >= delta_minutes_;
}

bool Checkpointer::due(long steps, const Agreed* agreed) {
  int sig = 0;
  if (agreed) {
    sig = agreed->signal;
    if (sig) signals::take();
  } else {
    sig = signals::take();
  }
  if (sig == SIGTERM || sig == SIGINT) stop_signal_ = sig;
  if (sig != 0) return true;
  if (!enabled_) return false;
  if (delta_steps_ > 0 && steps % delta_steps_ == 0) return true;
  return agreed ? agreed->time_up : time_up();
}

io::CheckpointInfo Checkpointer::next(std::string& path) const {
  io::CheckpointInfo c;
  c.params_yaml = prm_.to_yaml();
  c.code_version = build::version;
  c.git_revision = build::git_revision;
  c.compiler = build::compiler;
  c.dimension = dim_;
  c.mhd_scheme = scheme_;
  c.number = number_ + 1;
  path = io::checkpoint_path(dir_, c.number);
  std::error_code ec;
  std::filesystem::create_directories(io::checkpoint_directory(dir_), ec);
  if (ec) throw std::runtime_error(io::checkpoint_directory(dir_) + ": cannot create: " + ec.message());
  return c;
}

void Checkpointer::written(const std::string& path, const io::CheckpointInfo& info, bool publish) {
  if (publish) io::publish_checkpoint(dir_, path);
  number_ = info.number;
  last_step_ = info.steps;
  last_path_ = path;
  last_ = clock::now();
}

int Checkpointer::stop_message(std::ostream& err, long step, double time) const {
  err << "vpmhd: " << signals::name(stop_signal_) << ": stopped after step " << step << " at t=" << time
      << "; checkpoint " << last_path_ << " written; continue with: vpmhd restart " << dir_ << "\n";
  return 128 + stop_signal_;
}

int Checkpointer::finished_message(std::ostream& err, long step, double time) const {
  err << "vpmhd: the checkpointed run already reached its end (step " << step << ", t=" << time
      << "); nothing to continue\n";
  return 0;
}

}  // namespace vpmhd
