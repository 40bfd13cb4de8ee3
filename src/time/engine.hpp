#pragma once
// One run of the meshless scheme for a fixed dimension and MHD scheme: the step loop. A step
// sets the active particles, rebuilds the cells when drifts ask for it, runs the step's task
// graph (tasks/recipe.hpp; the task bodies are in time/task_runner.hpp), assigns the new time
// bins (time/bins.hpp) and collects the step's one record of global reductions
// (time/end_of_step.hpp). The state it continues from is the RunState.
#include <tbb/global_control.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <unordered_map>

#include "boundary/image.hpp"
#include "config/params.hpp"
#include "geometry/cells.hpp"
#include "core/failpoint.hpp"
#include "io/checkpoint.hpp"
#include "io/output.hpp"
#include "parallel/comm.hpp"
#include "parallel/domain.hpp"
#include "parallel/ranks.hpp"
#include "parallel/step_exchange.hpp"
#include "scenes/scenes.hpp"
#include "tasks/recipe.hpp"
#include "time/bins.hpp"
#include "time/checkpointer.hpp"
#include "time/decomposition.hpp"
#include "time/end_of_step.hpp"
#include "time/export.hpp"
#include "time/run_state.hpp"
#include "time/signals.hpp"
#include "time/simulation.hpp"
#include "time/startup.hpp"
#include "time/task_runner.hpp"

namespace vpmhd {

template <int Dim, class S>
class Engine final : public Simulation {
 public:
  Engine(const config::Params& prm, InitialConditions ic, const RunOptions& opts)
      : prm_(prm),
        opts_(opts),
        cfg_(physics_from_params(prm, Dim)),
        K_(cfg_.kernel),
        st_(ic.time, prm.get_double("TimeIntegration.time_end"), prm.get_double_list("Snapshots.times")),
        ckpt_(prm_, Dim, S::name),
        ranks_(prm.get_double("Runtime.rebalance_threshold"), prm.get_int("Runtime.rebalance_every"), ic.total(),
               ic.offset) {
    const long threads = opts.threads > 0 ? opts.threads : prm.get_int("Runtime.threads");
    if (threads > 0)
      control_ = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                       static_cast<std::size_t>(threads));
    if (prm.get_bool("Runtime.serial"))
      executor_ = tasks::Executor::serial;
    else if (prm.get_string("Runtime.scheduler") == "flow_graph")
      executor_ = tasks::Executor::flow_graph;
    tasks::set_pool_spin(std::chrono::microseconds(executor_ == tasks::Executor::flow_graph ? 0 : 200));
    split_size_ = static_cast<int>(prm.get_int("Runtime.cell_split_size"));
    task_size_ = static_cast<int>(prm.get_int("Runtime.task_size"));
    max_steps_ = prm.get_int("TimeIntegration.max_steps");
    dt_min_ = prm.get_double("TimeIntegration.dt_min");
    dt_max_ = prm.get_double("TimeIntegration.dt_max");
    global_step_ = prm.get_bool("TimeIntegration.global_step");
    floor_stop_ = prm.get_string("Hydro.floor_policy") == "stop";
    dump_steps_ = prm.get_int_list("TaskDump.steps");
    if (!prm.get_bool("TaskDump.enabled")) dump_steps_.clear();
    for (long s : opts.dump_steps) dump_steps_.push_back(s);
    ic_ = load_initial_conditions<Dim, S>(st_, cfg_, ic);
  }

  // ------------------------------------------------------------------ Simulation interface
  // h, volumes, gradients and signal speeds at t = 0, hence the first bins; then the face
  // exchanges over each pair's first window (the ti_begin of -2^bin makes that window the
  // smaller of the two first steps), which the first half kick of each particle applies, as KDK
  // asks.
  void initialise() override {
    if (st_.initialised) return;
    wall_start_ = clock::now();
    Particles& p = st_.p;
    for (std::size_t i = 0; i < p.n; ++i) {
      p.flags[i] |= 4;
      p.ti_begin[i] = p.ti_end[i] = 0;
      p.min_ngb_bin[i] = Timeline::max_depth;
    }
    double hmax = 0;
    for (std::size_t i = 0; i < p.n; ++i) hmax = std::max(hmax, p.h[i]);
    parallel::allreduce_max(&hmax, 1);
    rebuild(hmax);
    decide_planar();
    run_graph(0, nullptr, false, true);
    reset_initial_energy<Dim, S>(p, cfg_, ic_, cells_, ranks_.own());
    parallel::halo_full(p, cells_, ranks_.domain());
    TimeBins<Dim> bins = time_bins();
    bins.assign(0, false, true);
    if (!global_step_) {
      bins.limit(0);
      bins.sync(nullptr);
    }
    for (std::size_t i = 0; i < p.n; ++i) {
      p.ti_begin[i] = -(std::int64_t{1} << p.bin[i]);
      p.ti_end[i] = 0;
    }
    run_graph(0, nullptr, false, true);
    parallel::halo_full(p, cells_, ranks_.domain());
    for (std::size_t i = 0; i < p.n; ++i) {
      p.ti_begin[i] = 0;
      p.ti_end[i] = std::int64_t{1} << p.bin[i];
    }
    eos_ = end_of_step();
    st_.initialised = true;
  }

  bool step() override {
    if (!st_.initialised) initialise();
    if (done()) return false;
    const auto t0 = clock::now();
    Particles& p = st_.p;
    const std::int64_t ti_old = st_.timeline.tick();
    const std::int64_t ti_now = eos_.ti_next;
    const double dt = static_cast<double>(ti_now - ti_old) * st_.timeline.tick_size();
    if (dt < dt_min_)
      throw std::runtime_error("time step " + std::to_string(dt) + " fell below TimeIntegration.dt_min=" +
                               std::to_string(dt_min_) + " at t=" + std::to_string(st_.timeline.time()));
    // Every particle, the halo's too (the top cells hold them all), each cell on its owner thread.
    tasks::for_each_owned(cells_.n_top, sweep_domains(), [&](int c) {
      for (int i = cells_.cells[c].first; i < cells_.cells[c].first + cells_.cells[c].count; ++i) {
        const bool a = p.ti_end[i] == ti_now;
        p.flags[i] = static_cast<std::uint8_t>((p.flags[i] & ~4u) | (a ? 4u : 0u));
      }
    });
    const long active = eos_.active;
    const std::vector<long> per_bin = eos_.per_bin;
    maybe_rebuild(dt);
    tasks::TaskGraph* graph = graph_.get();
    if (active < eos_.n) {
      mark_active_cells(cells_, p);
      graph = partial_graph({cells_.has_active.begin(), cells_.has_active.begin() + cells_.n_top});
    }
    const bool record = std::find(dump_steps_.begin(), dump_steps_.end(), st_.steps + 1) != dump_steps_.end();
    {
      // The marks hold for this graph's active flags only.
      struct Clear {
        std::vector<char>& v;
        ~Clear() { v.clear(); }
      } clear{cells_.has_active};
      run_graph(ti_now, graph, record, false);
    }
    failpoint::reach("step");
    bool output_time = false;
    {
      const auto t1 = clock::now();
      parallel::halo_full(p, cells_, ranks_.domain());
      output_time = st_.timeline.advance_to(ti_now);
      time_bins().assign(ti_now, output_time, false);
      if (ranks_.on()) ranks_.comm_since(t1);
    }
    ++st_.steps;
    st_.updates += active;
    st_.dt_last = dt;
    {
      const auto t1 = clock::now();
      eos_ = end_of_step();
      if (ranks_.on()) ranks_.comm_since(t1);
    }
    const double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    const bool snap = output_time && (!st_.timeline.finished() || prm_.get_bool("Snapshots.write_final"));
    parallel::GatheredDump dump;
    if (record && ranks_.on()) dump = parallel::gather_dump(graph->tasks(), graph->edges(), records_, all_passes());
    if (out_) {
      out_->step_row(st_.steps, st_.timeline.time(), dt, per_bin, active, eos_.totals, ms);
      if (record && ranks_.on()) out_->task_dump(st_.steps, dump.tasks, dump.edges, dump.records, &dump.rank_of);
      if (record && !ranks_.on()) out_->task_dump(st_.steps, graph->tasks(), graph->edges(), records_);
    }
    if (snap) snapshot_now();
    last_graph_ = graph == graph_.get() ? nullptr : graph;
    // A floor hides a failure of positivity; with Hydro.floor_policy=stop it ends the run.
    if (floor_stop_ && eos_.totals.floored > 0)
      throw std::runtime_error(std::to_string(eos_.totals.floored) + " particles on Hydro.u_floor at t=" +
                               std::to_string(st_.timeline.time()) + " (step " + std::to_string(st_.steps) +
                               "; Hydro.floor_policy=stop)");
    return !done();
  }

  // Checkpoints between steps when due (time/checkpointer.hpp); SIGTERM and SIGINT end the run
  // after the step they arrived in, with a checkpoint and the status 128 + the signal.
  int run() override {
    if (resume_ && done())
      return parallel::world().root() ? ckpt_.finished_message(std::cerr, st_.steps, st_.timeline.time()) : 0;
    initialise();  // before the output: a run that fails to start leaves the directory as it was
    writing_ = opts_.write_output;
    if (writing_ && parallel::world().root())
      out_ = std::make_unique<io::RunOutput>(prm_, opts_.quiet, Dim, S::name, resume_.get(), opts_.overwrite);
    if (!resume_ && prm_.get_bool("Snapshots.write_initial")) snapshot_now();
    signals::Watch watch;
    failpoint::reach("start");
    try {
      while (step())
        if (checkpoint_due()) {
          checkpoint();
          if (ckpt_.stop_signal()) {
            if (!parallel::world().root()) return 128 + ckpt_.stop_signal();
            return ckpt_.stop_message(std::cerr, st_.steps, st_.timeline.time());
          }
        }
    } catch (const config::ParamError&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string(e.what()) + crash_record());
    }
    const bool final_snap = max_steps_ > 0 && st_.steps >= max_steps_ && !st_.timeline.finished() &&
                            prm_.get_bool("Snapshots.write_final");
    if (final_snap) snapshot_now();
    if (ranks_.on()) {
      const std::string line = ranks_.communication_line(cells_, st_.p.n, wall_seconds(), st_.steps);
      if (out_) out_->log_line(line);
    }
    if (out_) {
      out_->finish(st_.steps, st_.updates, wall_seconds(), static_cast<std::size_t>(eos_.n),
                   st_.p.bytes_per_particle(), riemann_fallbacks(), riemann_retries());
    }
    if (ckpt_.at_end(st_.steps)) checkpoint();
    if (parallel::world().root()) warn_floors(std::cerr);
    return 0;
  }

  // With ranks, each writes its part (its cells, their halo and its counters; rank r > 0 as
  // CHECKPOINT.rankR) and rank 0 publishes the set once all are complete.
  std::string checkpoint() override {
    if (!st_.initialised) initialise();
    std::string path;
    io::CheckpointInfo c = ckpt_.next(path);
    c.wall_seconds = wall_seconds();
    if (out_) c.output = out_->counters();
    io::write_checkpoint(Decomposition::part(path, ranks_.rank()), st_, cells_, c, prm_.flat());
    parallel::barrier();
    failpoint::reach("publish");
    ckpt_.written(path, c, parallel::world().root());
    if (out_) out_->message("# checkpoint " + path + " at step " + std::to_string(st_.steps));
    return path;
  }

  // The state, the cells and the output counters of the checkpoint; the graph and the
  // end-of-step record are derived from them exactly as the interrupted run derived them.
  void restore(const std::string& path, const io::CheckpointInfo& info) override {
    int parts = 1;
    while (std::filesystem::exists(Decomposition::part(path, parts))) ++parts;
    if (parts != ranks_.size())
      throw config::ParamError(path + ": written by " + std::to_string(parts) + " rank" + (parts > 1 ? "s" : "") +
                               "; restart it on as many (mpirun -np " + std::to_string(parts) + ")");
    io::read_checkpoint(Decomposition::part(path, ranks_.rank()), st_, cells_);
    if (cfg_.shear.on) cfg_.shear.Lx = st_.box.shear.Lx = st_.box.L[0];
    centre_box(st_.box, cfg_);
    cells_.lo = st_.box.lo;
    if (ranks_.on()) ranks_.adopt(cells_, st_.steps);
    for (int d = 0; d < 3; ++d) cfg_.B0[d] = st_.B0[d];
    if (cfg_.shear.on) shear_images(cells_, cfg_.shear);
    rebuild_graph();
    decide_planar();
    eos_ = end_of_step();
    ic_ = StartupFields{};
    resume_ = std::make_unique<io::OutputCounters>(info.output);
    ckpt_.resumed_from(info.number);
  }

  Totals totals() const override {
    if (ranks_.on()) return eos_.totals;  // a collective: the last step's
    return collect_end_of_step<Dim, S>(st_.p, cfg_, cells_, rank_tally()).totals;
  }
  // With ranks, this rank's own particles and its halo copies.
  const Particles& particles() const override { return st_.p; }
  const Box& box() const override { return st_.box; }
  double time() const override { return st_.timeline.time(); }
  long steps_done() const override { return st_.steps; }
  double dt_last() const override { return st_.dt_last; }
  long particle_updates() const override { return st_.updates; }
  double wall_seconds() const override { return std::chrono::duration<double>(clock::now() - wall_start_).count(); }
  long riemann_fallbacks() const override { return ranks_.on() ? eos_.fallbacks : st_.faces.fallbacks.load(); }
  bool planar() const override { return cfg_.planar; }
  long riemann_retries() const override { return ranks_.on() ? eos_.retries : st_.faces.retries.load(); }
  int max_bin_gap() const override { return ranks_.on() ? eos_.bin_gap : st_.bin_gap; }
  long woken() const override { return ranks_.on() ? eos_.woken : st_.woken; }
  std::vector<io::Dataset> export_datasets() const override {
    return vpmhd::export_datasets<Dim, S>(particles(), st_.box, cfg_);
  }
  const std::vector<tasks::TaskRecord>& task_records() const override { return records_; }
  const std::vector<tasks::Task>& graph_tasks() const override {
    return last_graph_ ? last_graph_->tasks() : graph_->tasks();
  }
  const std::vector<std::pair<int, int>>& graph_edges() const override {
    return last_graph_ ? last_graph_->edges() : graph_->edges();
  }

 private:
  // A 2D flow whose particles all have v_z = 0 and zero S::planar_zero_extras potentials, with
  // no B0_z and no shearing box, stays planar: ideal MHD has no source of v_z or B_z in in-plane
  // data, and Eq. 24's in-plane components then vanish. Decided on every rank alike, at the start
  // and again at a restart, from the state itself.
  void decide_planar() {
    constexpr int k = S::template planar_zero_extras<Dim>();
    const Particles& p = st_.p;
    double off = (k == 0 || cfg_.shear.on || cfg_.B0[2] != 0) ? 1.0 : 0.0;
    if (off == 0)
      for_own_particles(cells_, ranks_.own(), [&](int i) {
        if (p.v[2][i] != 0) off = 1;
        for (int e = 0; e < k; ++e)
          if (p.extra[i * p.n_extra + e] != 0) off = 1;
      });
    parallel::allreduce_max(&off, 1);
    cfg_.planar = off == 0;
  }

  using clock = std::chrono::steady_clock;

  // Where and how a run failed, and the state it failed in, written as crash_NNNNNN.hdf5 (the
  // step it failed in) beside the snapshots.
  std::string crash_record() const {
    std::string note = " (step " + std::to_string(st_.steps + 1) + ", t=" + std::to_string(st_.timeline.time()) +
                       ", MHD.scheme=" + S::name + ", Hydro.scheme=" + prm_.get_string("Hydro.scheme") + ")";
    if (!out_ || ranks_.on()) return note;
    char name[48];
    std::snprintf(name, sizeof name, "/crash_%06ld.hdf5", st_.steps + 1);
    const std::string path = out_->directory() + name;
    try {
      io::write_state(path, *this, prm_, Dim);
      return note + "; its state is in " + path;
    } catch (const std::exception& w) {
      return note + "; the crash snapshot could not be written: " + w.what();
    }
  }

  // The end-of-run word on floors and fallbacks; a warning when more than 1 % of the particles
  // finish on the floor.
  void warn_floors(std::ostream& os) const {
    const long n = static_cast<long>(st_.p.n), fl = eos_.totals.floored;
    if (n > 0 && 100 * fl > n)
      os << "warning: " << fl << " of " << n << " particles (" << 100.0 * fl / n << " %) end on Hydro.u_floor="
         << cfg_.u_floor << "; HLL fallbacks " << st_.faces.fallbacks.load() << "\n";
  }

  bool done() const { return st_.timeline.finished() || (max_steps_ > 0 && st_.steps >= max_steps_); }

  // Bring every particle to the current time, wrap positions that left the box (the cells that
  // relied on the unwrapped values are rebuilt now) and sort them into new cells.
  void rebuild(double hmax, bool rebalance = false) {
    Particles& p = st_.p;
    Integrator<Dim, S> I{p, cfg_};
    const std::int64_t now = st_.timeline.tick();
    auto settle = [&](std::size_t i) {
      I.drift(i, now, st_.timeline.tick_size());
      if (cfg_.shear.on) shear_wrap(cfg_.shear, p, i);
      for (int d = 0; d < Dim; ++d) wrap_position(p.x[d][i], st_.box.L[d], st_.box.lo[d]);
    };
    // This rank's particles only: the halo copies are replaced by their owners' after the
    // rebuild. With one rank, or before the first distribution, there is no halo (and, at
    // start-up, no cells yet).
    if (ranks_.own().empty())
      for (std::size_t i = 0; i < p.n; ++i) settle(i);
    else
      for_own_particles(cells_, ranks_.own(), settle);
    if (ranks_.on()) {
      ranks_.distribute(p, cells_, st_.box, 1.3 * hmax, task_size_, split_size_, rebalance, st_.steps, ic_);
    } else {
      cells_ = build_cells(p, st_.box, 1.3 * hmax, task_size_, split_size_);
    }
    rebuild_graph();
    st_.drift_since_rebuild = 0;
  }

  std::vector<const tasks::Pass*> all_passes() const {
    std::vector<const tasks::Pass*> v{&tasks::pass::density, &tasks::pass::gradient, &tasks::pass::flux};
    for (const tasks::Pass* x : S::passes(cfg_)) v.push_back(x);
    return v;
  }

  TimeBins<Dim> time_bins() {
    TimeBins<Dim> b{st_, cells_, global_step_};
    b.owner = &sweep_domains();
    if (!ranks_.on()) return b;
    b.own = &ranks_.own();
    b.sync = [this](std::vector<char>* src) { parallel::halo_bins(st_.p, cells_, ranks_.domain(), src); };
    b.min_all = [](int x) {
      std::int64_t v = x;
      parallel::allreduce_min_i64(&v, 1);
      return static_cast<int>(v);
    };
    b.any_all = [](bool a) {
      std::int64_t v = a ? 1 : 0;
      parallel::allreduce_max_i64(&v, 1);
      return v != 0;
    };
    return b;
  }

  RankTally rank_tally() const {
    RankTally r;
    r.fallbacks = st_.faces.fallbacks.load();
    r.retries = st_.faces.retries.load();
    r.woken = st_.woken;
    r.bin_gap = st_.bin_gap;
    r.h_capped = st_.h_capped.load() ? 1 : 0;
    r.work_ns = ranks_.work_ns();
    r.signal = signals::peek();
    r.checkpoint_time_up = ckpt_.time_up() ? 1 : 0;
    return r;
  }

  // The step's record: this rank's own cells and counters, one reduction over the ranks.
  EndOfStep end_of_step() {
    return collect_end_of_step<Dim, S>(st_.p, cfg_, cells_, rank_tally(), ranks_.own(), sweep_domains());
  }

  // The per-cell sweeps between graphs run each cell on the thread that owns it in the graphs,
  // which keeps its particles in that core's caches; with Runtime.serial, one after another.
  const std::vector<int>& sweep_domains() const {
    static const std::vector<int> serial;
    return executor_ == tasks::Executor::serial ? serial : thread_domains_;
  }

  // A snapshot of the current state, when the run writes output. With ranks all ranks call it:
  // each writes its own particles' rows of one file collectively (io::write_snapshot_collective),
  // in rank order, cell by cell within a rank; rank 0 names the file and writes the sidecars.
  void snapshot_now() {
    if (!writing_) return;
    if (!ranks_.on()) {
      if (out_) out_->snapshot(*this, st_.timeline.time());
      return;
    }
    std::string path = out_ ? out_->next_snapshot_path() : std::string();
    parallel::broadcast(path, 0);
    const Particles own = parallel::own_particles(st_.p, cells_, ranks_.domain());
    const std::vector<io::Dataset> data = vpmhd::export_datasets<Dim, S>(own, st_.box, cfg_);
    const long long offset = parallel::exclusive_sum(static_cast<long long>(own.n));
    const io::SnapshotHeader h = io::state_header(*this, Dim, static_cast<long long>(ranks_.n_global()));
    io::write_snapshot_collective(path, h, data, io::snapshot_params(prm_), io::Slab{offset});
    if (out_) out_->snapshot_written(path, st_.timeline.time(), h.npart, data);
  }

  // A step's graph over the current cells, for the cells flagged active (empty: all).
  std::unique_ptr<tasks::TaskGraph> make_step_graph(const std::vector<char>& active) const {
    auto g = tasks::step_graph(cells_, S::passes(cfg_), active, ranks_.own(), ranks_.dests());
    g->set_domains(thread_domains_);
    return g;
  }

  // The graph of a step whose active top cells are `active`, built once per pattern. The cache
  // is dropped when it would hold more than four full graphs' tasks.
  tasks::TaskGraph* partial_graph(const std::vector<char>& active) {
    auto it = partial_graphs_.find(active);
    if (it != partial_graphs_.end()) return it->second.get();
    std::unique_ptr<tasks::TaskGraph> g = make_step_graph(active);
    std::size_t held = g->tasks().size();
    for (const auto& [key, kept] : partial_graphs_) held += kept->tasks().size();
    if (held > 4 * graph_->tasks().size()) drop_partial_graphs();
    return partial_graphs_.emplace(active, std::move(g)).first->second.get();
  }
  void drop_partial_graphs() {
    last_graph_ = nullptr;
    partial_graphs_.clear();
  }

  // New cells: the full graph, and the threads' domains that every graph over these cells shares,
  // drawn as rank domains are (contiguous along the cells' Morton curve, equal in particles) so
  // that few cells lie on a border between two threads.
  void rebuild_graph() {
    const int threads =
        static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    std::vector<double> weight(cells_.n_top);
    for (int c = 0; c < cells_.n_top; ++c) weight[c] = cells_.cells[c].count;
    thread_domains_ = parallel::partition_sfc(cells_, weight, threads);
    drop_partial_graphs();
    graph_ = make_step_graph({});
  }

  double min_cell_width() const {
    double w = 1e300;
    for (int d = 0; d < Dim; ++d) w = std::min(w, cells_.width[d]);
    return w;
  }

  // Neighbours within max(h_i, h_j) must sit in adjacent top cells for the whole step.
  // A repartition waits for the next rebuild, when the particles are sorted into new cells
  // anyway: moving cells at any other time would change the order of sums that a one-rank run
  // keeps, so it is never done then.
  void maybe_rebuild(double dt) {
    const double step_drift = eos_.v_max * dt;
    if (min_cell_width() - 2.0 * (st_.drift_since_rebuild + step_drift) < 1.1 * eos_.h_max || eos_.h_capped) {
      st_.h_capped = false;
      rebuild(eos_.h_max, ranks_.rebalance_due(st_.steps, eos_.imbalance()));
    }
    st_.drift_since_rebuild += step_drift;
    hcap_ = min_cell_width() - 2.0 * st_.drift_since_rebuild;
    if (hcap_ < eos_.h_max)
      throw std::runtime_error("smoothing lengths outgrew the box: h=" + std::to_string(eos_.h_max) +
                               " needs cells wider than " + std::to_string(min_cell_width()));
  }

  void run_graph(std::int64_t ti_now, tasks::TaskGraph* graph, bool record, bool initial) {
    if (!graph) graph = graph_.get();
    if (hcap_ <= 0) hcap_ = min_cell_width();
    Passes<Dim, S> P{st_.p, cells_, K_, cfg_, hcap_, &st_.h_capped, &st_.faces, ti_now, st_.timeline.tick_size()};
    P.initial = initial;
    TaskRunner<Dim, S> runner{st_.p, cells_, cfg_, dt_max_};
    records_.clear();
    std::unique_ptr<parallel::StepExchange> ex;
    if (ranks_.on())
      ex = std::make_unique<parallel::StepExchange>(ranks_.domain(), st_.p, cells_, graph->tasks(),
                                                    executor_ != tasks::Executor::serial);
    const std::function<void(const tasks::Task&)> body = [&](const tasks::Task& t) {
      if (t.type.shape == tasks::Shape::send) {
        ex->send(t);
      } else if (t.type.shape == tasks::Shape::recv) {
        ex->recv_wait(t);
      } else if (!ex) {
        runner.execute(P, t);
      } else {
        const std::int64_t t0 = tasks::now_ns();
        try {
          runner.execute(P, t);
        } catch (const std::exception& e) {
          // The other ranks wait for this one's messages, and its graph for theirs: a task that
          // fails on one rank ends the job here, with the rank and the step named.
          std::cerr << "rank " << ranks_.rank() << ": vpmhd: " << e.what() << " (step " << st_.steps + 1
                    << ", t=" << st_.timeline.time() << ", MHD.scheme=" << S::name << ")" << std::endl;
          parallel::abort(1);
        }
        ranks_.charge(t, tasks::now_ns() - t0);
      }
    };
    const tasks::TaskGraph::AsyncBody async = [&](const tasks::Task& t, tasks::TaskGraph::Done done) {
      ex->recv_async(t, std::move(done));
    };
    graph->run(body, executor_, record, &records_, ex && executor_ != tasks::Executor::serial ? &async : nullptr);
    if (ex) {
      const auto t0 = clock::now();
      ex->finish();
      ranks_.comm_since(t0, ex->busy_seconds(), ex->bytes_sent(), ex->messages_sent());
    }
  }

  bool checkpoint_due() {
    if (!ranks_.on()) return ckpt_.due(st_.steps);
    const Checkpointer::Agreed a{eos_.signal, eos_.checkpoint_time_up};
    return ckpt_.due(st_.steps, &a);
  }

  const config::Params prm_;  // a copy: a restarted run's parameters come from its checkpoint
  RunOptions opts_;
  PhysicsConfig cfg_;
  Kernel<Dim> K_;
  RunState st_;
  Checkpointer ckpt_;
  std::unique_ptr<io::OutputCounters> resume_;  // set by restore(): the output continues
  EndOfStep eos_;
  StartupFields ic_;  // the initial u and B by particle id, until the first evaluation has volumes
  // Rebuilt from the state, never carried across steps: the cells, the graphs and their traces.
  Cells cells_;
  std::unique_ptr<tasks::TaskGraph> graph_;
  // The step graphs of the active-cell patterns met since the cells were built: the bins repeat,
  // and so do the patterns, while building a graph is work on one thread.
  std::map<std::vector<char>, std::unique_ptr<tasks::TaskGraph>> partial_graphs_;
  const tasks::TaskGraph* last_graph_ = nullptr;  // the last step's, where not graph_
  Decomposition ranks_;  // with ranks: the owners of the cells, this rank's, their measured costs
  bool writing_ = false;  // run() writes output (every rank knows, rank 0 holds the writer)
  std::vector<tasks::TaskRecord> records_;
  double hcap_ = 0;
  // Fixed by the parameters.
  std::unique_ptr<tbb::global_control> control_;
  std::unique_ptr<io::RunOutput> out_;
  std::vector<long> dump_steps_;
  bool global_step_ = true, floor_stop_ = false;
  tasks::Executor executor_ = tasks::Executor::owner_queues;
  std::vector<int> thread_domains_;  // owning thread per top cell, under owner queues
  int split_size_ = 32, task_size_ = 256;
  long max_steps_ = 0;
  double dt_min_ = 0, dt_max_ = 1e30;
  clock::time_point wall_start_ = clock::now();
};

}  // namespace vpmhd
