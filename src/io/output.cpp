#include "io/output.hpp"

#include <tbb/global_control.h>

#include "parallel/comm.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "build_info.hpp"
#include "config/params.hpp"
#include "io/run_directory.hpp"
#include "io/snapshot.hpp"
#include "io/xdmf.hpp"
#include "tasks/task_types.hpp"
#include "time/simulation.hpp"

namespace vpmhd::io {

namespace fs = std::filesystem;

namespace {
std::string hostname() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}

// Through a temporary name, so a crash never leaves a half-written file.
void write_text_atomically(const std::string& path, const std::string& text) { write_file_atomically(path, text); }
}  // namespace

RunOutput::RunOutput(const config::Params& prm, bool quiet, int dim, const char* scheme, const OutputCounters* resume,
                     bool overwrite)
    : prm_(prm), dim_(dim) {
  dir_ = prm.get_string("Snapshots.directory");
  basename_ = prm.get_string("Snapshots.basename");
  dump_dir_ = prm.get_string("TaskDump.directory");
  if (dump_dir_.empty()) dump_dir_ = dir_;
  progress_ = prm.get_bool("Statistics.progress") && !quiet;
  if (progress_)
    meter_ = std::make_unique<Progress>(
        std::cout, ::isatty(STDOUT_FILENO) == 1, prm.get_double("Runtime.progress_seconds"),
        prm.get_double("TimeIntegration.time_end"), prm.get_int("TimeIntegration.max_steps"));
  stats_enabled_ = prm.get_bool("Statistics.enabled");
  stats_every_ = prm.get_int("Statistics.every");
  if (resume)
    reopen(*resume);
  else
    open_fresh(overwrite, scheme);
  if (progress_)
    std::cout << "# vpmhd " << build::version << " (" << build::git_revision << ") scene "
              << prm.get_string("Scene.name") << ", " << dim << "D, " << prm.get_string("Hydro.scheme") << ", MHD "
              << scheme << ", output " << dir_ << ", to t = " << prm.get_double("TimeIntegration.time_end")
              << (resume ? ", restarted" : "") << std::endl;
}

// A new run: the directory must not hold another run's files (or --overwrite removes them now,
// once the new run has started without error).
void RunOutput::open_fresh(bool overwrite, const char* scheme) {
  refuse_used_directory(prm_, overwrite);
  if (overwrite) clear_previous_outputs(prm_);
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("Snapshots.directory=" + dir_ + ": cannot create: " + ec.message());
  fs::create_directories(dump_dir_, ec);
  write_text_atomically(dir_ + "/used_parameters.yml", prm_.to_yaml());
  if (stats_enabled_) {
    open_log(stats_, "statistics.csv", std::ios::trunc);
    stats_ << "step,time,dt,active,mass,momentum_x,momentum_y,momentum_z,e_kin,e_therm,e_mag,e_total,"
              "divb_max,divb_mean,wall_ms,active_per_bin,floored,fallbacks_total,dual_energy,divb_own_max,"
              "divb_own_mean\n";
  }
  open_log(timesteps_, "timesteps.txt", std::ios::trunc);
  timesteps_ << "# vpmhd " << build::version << " timesteps log\n"
             << "# host: " << hostname() << "\n# git revision: " << build::git_revision
             << "\n# compiler: " << build::compiler << "\n# flags: " << build::flags << "\n# dimension: " << dim_
             << "  Hydro.scheme: " << prm_.get_string("Hydro.scheme") << "  MHD.scheme: " << scheme
             << "\n# ranks: " << parallel::world().size << ", threads per rank: "
             << tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)
             << "\n# step time dt min_bin max_bin updates wall_ms\n";
  flush_logs();
}

// A restart: the logs are cut back to their length at the checkpoint, so that no row is doubled
// or lost, and the snapshots the interrupted run wrote after it, and any temporary a kill left,
// are removed (the snapshots are rewritten).
void RunOutput::reopen(const OutputCounters& c) {
  auto cut = [&](const char* name, long long bytes) {
    const std::string path = dir_ + '/' + name;
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    if (ec || static_cast<long long>(size) < bytes)
      throw std::runtime_error(path + ": missing or shorter than at the checkpoint (" + std::to_string(bytes) +
                               " bytes); the run directory does not belong to this checkpoint");
    fs::resize_file(path, static_cast<std::uintmax_t>(bytes), ec);
    if (ec) throw std::runtime_error(path + ": cannot truncate: " + ec.message());
  };
  if (stats_enabled_ && c.statistics_bytes >= 0) {
    cut("statistics.csv", c.statistics_bytes);
    open_log(stats_, "statistics.csv", std::ios::app);
  }
  if (c.timesteps_bytes >= 0) {
    cut("timesteps.txt", c.timesteps_bytes);
    open_log(timesteps_, "timesteps.txt", std::ios::app);
  }
  snap_count_ = c.snapshots;
  xdmf_grids_ = c.xdmf_grids;
  remove_snapshots_from(dir_, basename_, snap_count_);
  // A kill during a checkpoint leaves its temporary (never a final name) behind.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(checkpoint_directory(dir_), ec))
    if (e.path().extension() == ".tmp") fs::remove(e.path(), ec);
}

void RunOutput::open_log(std::ofstream& f, const char* name, std::ios::openmode mode) {
  const std::string path = dir_ + '/' + name;
  f.open(path, std::ios::out | mode);
  if (!f) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  f << std::setprecision(&f == &stats_ ? 17 : 10);
}

// Every row is flushed as it is written (a kill loses at most the current line), and a failed
// write — a full disk — ends the run with an error instead of leaving an empty file behind.
void RunOutput::flush_logs() {
  for (auto [f, name] : {std::pair{&stats_, "statistics.csv"}, std::pair{&timesteps_, "timesteps.txt"}}) {
    if (!f->is_open()) continue;
    f->flush();
    if (!*f) throw std::runtime_error(dir_ + '/' + name + ": write failed (disk full?)");
  }
}

OutputCounters RunOutput::counters() {
  flush_logs();
  OutputCounters c;
  c.snapshots = snap_count_;
  c.xdmf_grids = xdmf_grids_;
  std::error_code ec;
  if (stats_.is_open()) c.statistics_bytes = static_cast<long long>(fs::file_size(dir_ + "/statistics.csv", ec));
  if (timesteps_.is_open()) c.timesteps_bytes = static_cast<long long>(fs::file_size(dir_ + "/timesteps.txt", ec));
  return c;
}

void RunOutput::step_row(long step, double time, double dt, const std::vector<long>& per_bin, long active,
                         const Totals& t, double wall_ms) {
  int bmin = -1, bmax = -1;
  std::string bins;
  for (std::size_t b = 0; b < per_bin.size(); ++b) {
    if (!per_bin[b]) continue;
    if (bmin < 0) bmin = static_cast<int>(b);
    bmax = static_cast<int>(b);
    if (!bins.empty()) bins += ';';
    bins += std::to_string(b);
    bins += ':';
    bins += std::to_string(per_bin[b]);
  }
  if (stats_enabled_ && step % stats_every_ == 0) {
    stats_ << step << ',' << time << ',' << dt << ',' << active << ',' << t.mass << ',' << t.momentum[0] << ','
           << t.momentum[1] << ',' << t.momentum[2] << ',' << t.e_kin << ',' << t.e_therm << ',' << t.e_mag << ','
           << t.e_total() << ',' << t.divb_max << ',' << t.divb_mean << ',' << wall_ms << ',' << bins << ','
           << t.floored << ',' << t.fallbacks << ',' << t.dual_energy << ',' << t.divb_own_max << ','
           << t.divb_own_mean << '\n';
  }
  timesteps_ << step << ' ' << time << ' ' << dt << ' ' << bmin << ' ' << bmax << ' ' << active << ' ' << wall_ms
             << '\n';
  flush_logs();
  if (meter_) meter_->step(step, time, dt, active, wall_ms);
}

SnapshotHeader state_header(const Simulation& sim, int dim, long long npart) {
  SnapshotHeader h;
  h.time = sim.time();
  for (int d = 0; d < 3; ++d) h.box[d] = sim.box().L[d];
  h.dimension = dim;
  h.npart = npart;
  h.code_version = build::version;
  h.git_revision = build::git_revision;
  h.compiler = build::compiler;
  return h;
}

std::vector<std::pair<std::string, std::string>> snapshot_params(const config::Params& prm) {
  auto params = prm.flat();
  params.emplace_back("Kernel:support_over_h", "1");
  return params;
}

std::vector<Dataset> write_state(const std::string& path, const Simulation& sim, const config::Params& prm, int dim) {
  std::vector<Dataset> data = sim.export_datasets();
  write_snapshot(path, state_header(sim, dim, static_cast<long long>(sim.particles().n)), data, snapshot_params(prm));
  return data;
}

std::string RunOutput::next_snapshot_path() {
  std::ostringstream stem;
  stem << basename_ << '_' << std::setw(4) << std::setfill('0') << snap_count_++;
  return dir_ + '/' + stem.str() + ".hdf5";
}

void RunOutput::snapshot(const Simulation& sim, double time) {
  const std::string path = next_snapshot_path();
  snapshot_written(path, time, static_cast<long long>(sim.particles().n), write_state(path, sim, prm_, dim_));
}

void RunOutput::snapshot_written(const std::string& path, double time, long long npart, std::vector<Dataset> data) {
  const std::string hdf5 = fs::path(path).filename().string();
  const std::string stem = hdf5.substr(0, hdf5.size() - 5);
  for (Dataset& d : data) d.rows = static_cast<std::size_t>(npart);
  // The sidecars name the snapshot relative to themselves: a run directory can be moved.
  const std::string grid = xdmf_grid(hdf5, time, npart, data);
  write_file_atomically(dir_ + '/' + stem + ".xmf", xdmf_document({grid}, false));
  xdmf_grids_.push_back(grid);
  write_file_atomically(dir_ + '/' + basename_ + "s.xmf", xdmf_document(xdmf_grids_, true));
  if (meter_) {
    std::ostringstream m;
    m << "# snapshot " << path << " at t=" << time;
    meter_->message(m.str());
  }
}

void RunOutput::message(const std::string& line) {
  if (meter_) meter_->message(line);
}

void RunOutput::log_line(const std::string& line) {
  message(line);
  if (timesteps_.is_open()) {
    timesteps_ << line << '\n';
    flush_logs();
  }
}

void RunOutput::task_dump(long step, const std::vector<tasks::Task>& tasks,
                          const std::vector<std::pair<int, int>>& edges, const std::vector<tasks::TaskRecord>& recs,
                          const std::vector<int>* rank_of) {
  std::ostringstream stem;
  stem << dump_dir_ << "/tasks_step_" << std::setw(6) << std::setfill('0') << step;
  std::int64_t t0 = recs.empty() ? 0 : recs.front().start_ns;
  for (const auto& r : recs) t0 = std::min(t0, r.start_ns);
  std::ostringstream csv, json, dot, deps;
  csv << "step,task_id,type,cell_i,cell_j,depth,count,thread,start_ns,end_ns,rank\n";
  json << "{\"displayTimeUnit\":\"ns\",\"traceEvents\":[";
  bool first = true;
  for (const auto& r : recs) {
    const auto& t = tasks[r.task];
    const auto type = tasks::name(t.type);
    const int rank = rank_of ? (*rank_of)[r.task] : 0;
    csv << step << ',' << r.task << ',' << type << ',' << t.ci << ',' << t.cj << ',' << t.depth << ',' << t.count << ','
        << r.thread << ',' << (r.start_ns - t0) << ',' << (r.end_ns - t0) << ',' << rank << '\n';
    json << (first ? "" : ",") << "\n{\"name\":\"" << type << "\",\"cat\":\"" << type
         << "\",\"ph\":\"X\",\"pid\":" << rank << ",\"tid\":" << r.thread << ",\"ts\":" << std::fixed << std::setprecision(3)
         << (r.start_ns - t0) * 1e-3 << ",\"dur\":" << (r.end_ns - r.start_ns) * 1e-3
         << ",\"args\":{\"task_id\":" << r.task << ",\"cell_i\":" << t.ci << ",\"cell_j\":" << t.cj
         << ",\"depth\":" << t.depth << ",\"count\":" << t.count << "}}";
    first = false;
  }
  json << "\n]}\n";
  deps << "from,to\n";
  dot << "digraph step_" << step << " {\n  node [shape=box];\n";
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const auto& t = tasks[k];
    dot << "  t" << k << " [label=\"" << tasks::name(t.type) << "\\n" << t.ci;
    if (rank_of) dot << " r" << (*rank_of)[k];
    if (t.cj >= 0) dot << "-" << t.cj;
    dot << "\"];\n";
  }
  for (auto [a, b] : edges) {
    deps << a << ',' << b << '\n';
    dot << "  t" << a << " -> t" << b << ";\n";
  }
  dot << "}\n";
  write_text_atomically(stem.str() + ".csv", csv.str());
  write_text_atomically(stem.str() + ".json", json.str());
  write_text_atomically(stem.str() + ".dot", dot.str());
  write_text_atomically(stem.str() + "_deps.csv", deps.str());
}

void RunOutput::finish(long steps, long updates, double wall_s, std::size_t n, std::size_t bytes_pp, long fallbacks,
                       long retries) {
  const double rate = wall_s > 0 ? updates / wall_s : 0;
  std::ostringstream s;
  s << "# finished: " << steps << " steps, " << updates << " particle updates in " << wall_s << " s: " << rate
    << " updates/s (" << (updates > 0 ? 1e6 * wall_s / updates : 0) << " us per update), " << n << " particles, "
    << bytes_pp << " B/particle, HLLD->HLL fallbacks " << fallbacks << ", first-order retries " << retries;
  timesteps_ << s.str() << '\n';
  flush_logs();
  if (meter_) {
    meter_->finish();
    meter_->message(s.str());
  }
}

}  // namespace vpmhd::io
