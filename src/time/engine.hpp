#pragma once
// One run of the meshless scheme for a fixed dimension and MHD scheme: KDK leapfrog with the
// predicted state (the paper's Eq. 23-26) on the integer timeline, each step executed as the
// cell task graph of tasks/graph.hpp.
#include <tbb/global_control.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <stdexcept>

#include "config/params.hpp"
#include "geometry/cells.hpp"
#include "geometry/walk.hpp"
#include "hydro/config.hpp"
#include "hydro/passes.hpp"
#include "io/output.hpp"
#include "io/snapshot.hpp"
#include "scenes/scenes.hpp"
#include "tasks/graph.hpp"
#include "time/simulation.hpp"
#include "time/timeline.hpp"

namespace vpmhd {

PhysicsConfig physics_from_params(const config::Params& prm, int dim);

template <int Dim, class S>
class Engine final : public Simulation {
 public:
  Engine(const config::Params& prm, InitialConditions ic, const RunOptions& opts)
      : prm_(prm), opts_(opts), cfg_(physics_from_params(prm, Dim)), K_(cfg_.kernel),
        timeline_(0.0, prm.get_double("TimeIntegration.time_end"), prm.get_double_list("Snapshots.times")) {
    box_ = ic.box;
    const long threads = opts.threads > 0 ? opts.threads : prm.get_int("Runtime.threads");
    if (threads > 0)
      control_ = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                       static_cast<std::size_t>(threads));
    serial_ = prm.get_bool("Runtime.serial");
    split_size_ = static_cast<int>(prm.get_int("Runtime.cell_split_size"));
    task_size_ = static_cast<int>(prm.get_int("Runtime.task_size"));
    max_steps_ = prm.get_int("TimeIntegration.max_steps");
    dt_min_ = prm.get_double("TimeIntegration.dt_min");
    dt_max_ = prm.get_double("TimeIntegration.dt_max");
    global_step_ = prm.get_bool("TimeIntegration.global_step");
    dump_steps_ = prm.get_int_list("TaskDump.steps");
    if (!prm.get_bool("TaskDump.enabled")) dump_steps_.clear();
    for (long s : opts.dump_steps) dump_steps_.push_back(s);
    load(ic);
  }

  // ------------------------------------------------------------------ Simulation interface
  void initialise() override {
    if (initialised_) return;
    wall_start_ = clock::now();
    for (std::size_t i = 0; i < p_.n; ++i) {
      p_.flags[i] |= 4;
      p_.ti_begin[i] = p_.ti_end[i] = 0;
      p_.min_ngb_bin[i] = Timeline::max_depth;
    }
    dt_want_.assign(p_.n, 0.0);
    rebuild();
    // First pass: volumes, gradients and signal speeds at t = 0, hence the first bins. The
    // second computes the face exchanges over each pair's first window (the ti_begin of
    // -2^bin makes that window the smaller of the two first steps), which the first half kick
    // of each particle then applies, as KDK asks.
    initial_ = true;
    run_graph(0, nullptr);
    reset_initial_energy();
    assign_bins(0, false);
    if (!global_step_) limit_bins(0);
    for (std::size_t i = 0; i < p_.n; ++i) {
      p_.ti_begin[i] = -(std::int64_t{1} << p_.bin[i]);
      p_.ti_end[i] = 0;
    }
    run_graph(0, nullptr);
    for (std::size_t i = 0; i < p_.n; ++i) {
      p_.ti_begin[i] = 0;
      p_.ti_end[i] = std::int64_t{1} << p_.bin[i];
    }
    initial_ = false;
    initialised_ = true;
  }

  bool step() override {
    if (!initialised_) initialise();
    if (timeline_.finished() || (max_steps_ > 0 && steps_ >= max_steps_)) return false;
    const auto t0 = clock::now();
    const std::int64_t ti_old = timeline_.tick();
    std::int64_t ti_now = Timeline::ticks_per_segment;
    for (std::size_t i = 0; i < p_.n; ++i) ti_now = std::min(ti_now, p_.ti_end[i]);
    const double dt = static_cast<double>(ti_now - ti_old) * timeline_.tick_size();
    if (dt < dt_min_)
      throw std::runtime_error("time step " + std::to_string(dt) + " fell below TimeIntegration.dt_min=" +
                               std::to_string(dt_min_) + " at t=" + std::to_string(timeline_.time()));
    long active = 0;
    std::vector<long> per_bin(Timeline::max_depth + 1, 0);
    for (std::size_t i = 0; i < p_.n; ++i) {
      const bool a = p_.ti_end[i] == ti_now;
      p_.flags[i] = static_cast<std::uint8_t>((p_.flags[i] & ~4u) | (a ? 4u : 0u));
      if (a) {
        ++active;
        ++per_bin[p_.bin[i]];
      }
    }
    maybe_rebuild(dt);
    std::unique_ptr<tasks::TaskGraph> partial;
    if (active < static_cast<long>(p_.n)) {
      std::vector<char> cell_active(cells_.n_top, 0);
      for (int c = 0; c < cells_.n_top; ++c) {
        const Cell& C = cells_.cells[c];
        for (int i = C.first; i < C.first + C.count && !cell_active[c]; ++i) cell_active[c] = p_.active(i);
      }
      partial = std::make_unique<tasks::TaskGraph>(cells_, S::extra_passes(cfg_), cell_active);
    }
    const bool record = std::find(dump_steps_.begin(), dump_steps_.end(), steps_ + 1) != dump_steps_.end();
    tasks::TaskGraph* graph = partial ? partial.get() : graph_.get();
    run_graph(ti_now, graph, record);
    const bool output_time = timeline_.advance_to(ti_now);
    assign_bins(ti_now, output_time);
    ++steps_;
    updates_ += active;
    dt_last_ = dt;
    const double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    if (out_) {
      out_->step_row(steps_, timeline_.time(), dt, per_bin, active, totals(), ms);
      if (record) out_->task_dump(steps_, graph->tasks(), graph->edges(), records_);
      if (output_time && (!timeline_.finished() || prm_.get_bool("Snapshots.write_final")))
        out_->snapshot(*this, timeline_.time());
    }
    last_graph_ = std::move(partial);
    return !(timeline_.finished() || (max_steps_ > 0 && steps_ >= max_steps_));
  }

  int run() override {
    if (opts_.write_output) out_ = std::make_unique<io::RunOutput>(prm_, opts_.quiet, Dim, S::name);
    initialise();
    if (out_ && prm_.get_bool("Snapshots.write_initial")) out_->snapshot(*this, 0.0);
    while (step()) {
    }
    if (out_) {
      if (max_steps_ > 0 && steps_ >= max_steps_ && !timeline_.finished() &&
          prm_.get_bool("Snapshots.write_final"))
        out_->snapshot(*this, timeline_.time());
      out_->finish(steps_, updates_, wall_seconds(), p_.n, p_.bytes_per_particle(), riemann_fallbacks(),
                   riemann_retries());
    }
    return 0;
  }

  Totals totals() const override {
    Totals t;
    const int nc = p_.n_cons;
    double divsum = 0;
    double e_all = 0;
    for (std::size_t i = 0; i < p_.n; ++i) {
      const double* c = &p_.cons[i * nc];
      // What is conserved includes the exchanges banked by inactive particles and the half
      // kicks not yet applied.
      const double* pend = &p_.pending[i * nc];
      const double half = (p_.flags[i] & 8) ? 0.5 : 0.0;
      const double* du = &p_.dcons[i * nc];
      t.mass += c[C_MASS] + pend[C_MASS] + half * du[C_MASS];
      e_all += c[C_ENERGY] + pend[C_ENERGY] + half * du[C_ENERGY];
      double p2 = 0;
      for (int d = 0; d < 3; ++d) {
        t.momentum[d] += c[C_MOMX + d] + pend[C_MOMX + d] + half * du[C_MOMX + d];
        p2 += c[C_MOMX + d] * c[C_MOMX + d];
      }
      const double ek = 0.5 * p2 / c[C_MASS];
      double em = 0;
      if constexpr (S::has_B) {
        em = S::template magnetic_energy<Dim>(p_, cfg_, i);
        const double d = S::template divb_measure<Dim>(p_, cfg_, i);
        t.divb_max = std::max(t.divb_max, d);
        divsum += d;
      }
      t.e_kin += ek;
      t.e_mag += em;
    }
    t.e_therm = e_all - t.e_kin - t.e_mag;
    if (p_.n) t.divb_mean = divsum / static_cast<double>(p_.n);
    return t;
  }
  const Particles& particles() const override { return p_; }
  const Box& box() const override { return box_; }
  double time() const override { return timeline_.time(); }
  long steps_done() const override { return steps_; }
  double dt_last() const override { return dt_last_; }
  long particle_updates() const override { return updates_; }
  double wall_seconds() const override {
    return std::chrono::duration<double>(clock::now() - wall_start_).count();
  }
  long riemann_fallbacks() const override {
    if constexpr (S::has_B) return S::fallback_count();
    else return 0;
  }
  long riemann_retries() const override { return retries_.load(); }
  int max_bin_gap() const override { return bin_gap_; }
  long woken() const override { return woken_; }
  std::vector<io::Dataset> export_datasets() const override {
    const std::size_t n = p_.n;
    const int nc = p_.n_cons;
    auto vec3 = [&](const char* name) { return io::Dataset{name, n, 3, std::vector<double>(3 * n, 0.0), {}}; };
    auto scal = [&](const char* name) { return io::Dataset{name, n, 1, std::vector<double>(n, 0.0), {}}; };
    io::Dataset X = vec3("Coordinates"), V = vec3("Velocities"), B = vec3("MagneticField");
    io::Dataset M = scal("Masses"), R = scal("Density"), U = scal("InternalEnergy"), P = scal("Pressure"),
                H = scal("SmoothingLength"), Vol = scal("Volume"), Div = scal("DivergenceOfMagneticField");
    io::Dataset ID{"ParticleIDs", n, 1, {}, std::vector<long long>(n)};
    io::Dataset TB{"TimeBin", n, 1, {}, std::vector<long long>(n)};
    for (std::size_t i = 0; i < n; ++i) {
      const double* c = &p_.cons[i * nc];
      const double m = c[C_MASS], vol = p_.volume[i];
      double v2 = 0;
      for (int d = 0; d < 3; ++d) {
        double x = d < Dim ? p_.x[d][i] : 0.0;
        if (d < Dim) x -= box_.L[d] * std::floor(x / box_.L[d]);
        X.f[3 * i + d] = x;
        V.f[3 * i + d] = c[C_MOMX + d] / m;
        v2 += V.f[3 * i + d] * V.f[3 * i + d];
      }
      double em = 0;
      if constexpr (S::has_B) {
        double b[3];
        S::template field_at<Dim>(p_, cfg_, i, b);
        for (int d = 0; d < 3; ++d) B.f[3 * i + d] = b[d];
        em = S::template magnetic_energy<Dim>(p_, cfg_, i);
        Div.f[i] = p_.divB[i];
      }
      M.f[i] = m;
      R.f[i] = m / vol;
      U.f[i] = std::max((c[C_ENERGY] - 0.5 * m * v2 - em) / m, cfg_.u_floor);
      P.f[i] = (cfg_.gamma - 1.0) * R.f[i] * U.f[i];
      H.f[i] = p_.h[i];
      Vol.f[i] = vol;
      ID.i[i] = static_cast<long long>(p_.id[i]);
      TB.i[i] = p_.bin[i];
    }
    std::vector<io::Dataset> out{X, V, M, R, U, P, B, H, Vol, ID, TB, Div};
    if constexpr (S::has_B) S::template export_extra<Dim>(p_, cfg_, out);
    return out;
  }
  const std::vector<tasks::TaskRecord>& task_records() const override { return records_; }
  const std::vector<tasks::Task>& graph_tasks() const override {
    return last_graph_ ? last_graph_->tasks() : graph_->tasks();
  }
  const std::vector<std::pair<int, int>>& graph_edges() const override {
    return last_graph_ ? last_graph_->edges() : graph_->edges();
  }

 private:
  using clock = std::chrono::steady_clock;

  void load(const InitialConditions& ic) {
    const std::size_t n = ic.size();
    p_.n_cons = S::n_cons;
    p_.n_prim = S::has_B ? N_PRIM_MAX : N_PRIM_HYDRO;
    p_.n_extra = S::template n_extra<Dim>();
    if constexpr (S::has_B) p_.n_aux = S::template n_aux<Dim>();
    p_.n_grad = p_.n_prim + p_.n_extra;
    p_.resize(n);
    const double gamma = cfg_.gamma;
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < 3; ++d) {
        p_.x[d][i] = d < Dim ? ic.x[i][d] : 0.0;
        p_.v[d][i] = d < Dim || S::has_B ? ic.v[i][d] : 0.0;
      }
      const double m = ic.m[i], rho = ic.rho[i];
      const double V = m / rho;
      p_.id[i] = ic.id[i];
      // Initial h from the local volume (Eq. 13 with a uniform neighbourhood); the ghost refines it.
      p_.h[i] = std::pow(cfg_.n_ngb * V / unit_ball_volume<Dim>(), 1.0 / Dim);
      p_.volume[i] = V;
      double* c = &p_.cons[i * p_.n_cons];
      c[C_MASS] = m;
      double v2 = 0;
      for (int d = 0; d < 3; ++d) {
        c[C_MOMX + d] = m * p_.v[d][i];
        v2 += p_.v[d][i] * p_.v[d][i];
      }
      c[C_ENERGY] = m * (ic.P[i] / ((gamma - 1.0) * rho) + 0.5 * v2);
      ic_u_.push_back(ic.P[i] / ((gamma - 1.0) * rho));
      ic_B_.push_back(ic.B[i]);
      ic_id_.push_back(ic.id[i]);
      if constexpr (S::has_B) S::template load<Dim>(p_, cfg_, ic, i, V);
    }
    for (int d = 0; d < 3; ++d) cfg_.B0[d] = ic.B0[d];
  }

  double max_h() const {
    double h = 0;
    for (std::size_t i = 0; i < p_.n; ++i) h = std::max(h, p_.h[i]);
    return h;
  }

  void rebuild() {
    // Bring every particle to the current time, then wrap positions that left the box: the
    // cells that relied on the unwrapped values are rebuilt now.
    const std::int64_t now = timeline_.tick();
    for (std::size_t i = 0; i < p_.n; ++i) drift_particle(i, now, timeline_.tick_size());
    for (int d = 0; d < Dim; ++d)
      for (std::size_t i = 0; i < p_.n; ++i) {
        double& x = p_.x[d][i];
        x -= box_.L[d] * std::floor(x / box_.L[d]);
        if (x >= box_.L[d]) x -= box_.L[d];
      }
    const double reach = 1.3 * max_h();
    cells_ = build_cells(p_, box_, reach, task_size_, split_size_);
    graph_ = std::make_unique<tasks::TaskGraph>(cells_, S::extra_passes(cfg_));
    drift_since_rebuild_ = 0;
  }

  // Neighbours within max(h_i, h_j) must sit in adjacent top cells for the whole step.
  void maybe_rebuild(double dt) {
    double vmax = 0;
    const int nc = p_.n_cons;
    for (std::size_t i = 0; i < p_.n; ++i) {
      const double* c = &p_.cons[i * nc];
      double v2 = 0;
      for (int d = 0; d < Dim; ++d) {
        const double v = (std::fabs(c[C_MOMX + d]) + std::fabs(p_.dcons[i * nc + C_MOMX + d])) / c[C_MASS];
        v2 += v * v;
      }
      vmax = std::max(vmax, v2);
    }
    const double step_drift = std::sqrt(vmax) * dt;
    auto min_width = [&]() {
      double w = 1e300;
      for (int d = 0; d < Dim; ++d) w = std::min(w, cells_.width[d]);
      return w;
    };
    if (min_width() - 2.0 * (drift_since_rebuild_ + step_drift) < 1.1 * max_h() || h_capped_.load()) {
      h_capped_ = false;
      rebuild();
    }
    drift_since_rebuild_ += step_drift;
    hcap_ = min_width() - 2.0 * drift_since_rebuild_;
    if (hcap_ < max_h())
      throw std::runtime_error("smoothing lengths outgrew the box: h=" + std::to_string(max_h()) +
                               " needs cells wider than " + std::to_string(min_width()));
  }

  void run_graph(std::int64_t ti_now, tasks::TaskGraph* graph, bool record = false) {
    if (!graph) graph = graph_.get();
    if (hcap_ <= 0) {
      hcap_ = 1e300;
      for (int d = 0; d < Dim; ++d) hcap_ = std::min(hcap_, cells_.width[d]);
    }
    Passes<Dim, S> P{p_, cells_, K_, cfg_, hcap_, &h_capped_, &retries_, ti_now, timeline_.tick_size()};
    records_.clear();
    const std::function<void(const tasks::Task&)> body = [&](const tasks::Task& t) { execute(P, t); };
    graph->run(body, serial_, record, &records_);
  }

  // New bins for the particles whose step just ended (CFL, at most 2 above any neighbour, on
  // a multiple of the bin), and the wake-up of inactive neighbours of much faster particles
  // (Saitoh & Makino 2009).
  void assign_bins(std::int64_t ti_now, bool segment_end) {
    const std::int64_t start = segment_end ? 0 : ti_now;
    bin_gap_ = 0;  // largest bin difference across a face evaluated this step (the limiter's)
    for (std::size_t i = 0; i < p_.n; ++i)
      if (p_.min_ngb_bin[i] < Timeline::max_depth) bin_gap_ = std::max(bin_gap_, p_.bin[i] - p_.min_ngb_bin[i]);
    int bmin = Timeline::max_depth;
    for (std::size_t i = 0; i < p_.n; ++i) {
      if (!p_.active(i)) continue;
      int b = timeline_.bin_for(dt_want_[i], start);
      if (!global_step_ && !initial_) b = std::min(b, p_.min_ngb_bin[i] + 2);
      p_.bin[i] = std::max(b, 0);
      bmin = std::min(bmin, p_.bin[i]);
    }
    if (!global_step_ && !initial_) limit_bins(ti_now);
    for (std::size_t i = 0; i < p_.n; ++i) {
      if (global_step_) p_.bin[i] = bmin;
      if (p_.active(i)) {
        p_.ti_begin[i] = start;
        p_.ti_end[i] = start + (std::int64_t{1} << p_.bin[i]);
        if (segment_end) p_.ti_drift[i] = 0;
      } else if (segment_end) {
        throw std::logic_error("a particle was not synchronised at an output time");
      }
      p_.min_ngb_bin[i] = Timeline::max_depth;
    }
  }

  // The initial conditions give u and B; the total energy must use the B the scheme actually
  // has (the kernel volumes' V B for direct, the smoothed curl A for vp) or the difference would
  // appear as spurious pressure.
  void reset_initial_energy() {
    const int nc = p_.n_cons;
    // The cells have reordered the particles since loading: find their initial values by id.
    std::unordered_map<std::uint64_t, std::size_t> load_index;
    for (std::size_t k = 0; k < ic_id_.size(); ++k) load_index[ic_id_[k]] = k;
    for (std::size_t i = 0; i < p_.n; ++i) {
      const std::size_t k = load_index.at(p_.id[i]);
      double* c = &p_.cons[i * nc];
      double v2 = 0;
      for (int d = 0; d < 3; ++d) v2 += p_.v[d][i] * p_.v[d][i];
      double em = 0;
      if constexpr (S::has_B) {
        S::template reset_field<Dim>(p_, ic_B_[k], i);
        em = S::template magnetic_energy<Dim>(p_, cfg_, i);
      }
      c[C_ENERGY] = c[C_MASS] * (ic_u_[k] + 0.5 * v2) + em;
    }
    ic_id_.clear();
    ic_u_.clear();
    ic_B_.clear();
  }

  // The time-step limiter (Saitoh & Makino 2009; SWIFT's limiter tasks): no particle may sit
  // more than 2 bins above a neighbour. Sweeps start from the particles whose bins were just
  // set and spread to the neighbours they lowered: an active neighbour takes the smaller bin,
  // an inactive one is woken to end its step early. Runs serially between steps and walks only
  // the cells around the particles that changed.
  void limit_bins(std::int64_t ti_now) {
    std::vector<char> src(p_.n, 0), next(p_.n, 0);
    for (std::size_t i = 0; i < p_.n; ++i) src[i] = p_.active(i);
    auto lower = [&](int b, int nb) {
      if (p_.bin[b] <= nb) return false;
      p_.bin[b] = nb;
      if (!p_.active(b)) {
        const std::int64_t len = std::int64_t{1} << nb;
        const std::int64_t end = (ti_now / len + 1) * len;
        if (end < p_.ti_end[b]) {
          p_.ti_end[b] = end;
          ++woken_;
        }
      }
      return true;
    };
    auto pair_ij = [&](int i, int j, const std::array<double, 3>* sh) {
      double r2 = 0;
      for (int d = 0; d < Dim; ++d) {
        const double dx = p_.x[d][j] + (sh ? (*sh)[d] : 0.0) - p_.x[d][i];
        r2 += dx * dx;
      }
      // Positions of cells no task touched this step may lag: a 20% wider reach covers them.
      const double reach = 1.2 * std::max(p_.h[i], p_.h[j]);
      if (r2 >= reach * reach) return;
      if (src[i] && lower(j, p_.bin[i] + 2)) next[j] = 1;
      if (src[j] && lower(i, p_.bin[j] + 2)) next[i] = 1;
    };
    auto leaf_pair = [&](int a, int b, const std::array<double, 3>* sh) {
      const Cell& A = cells_.cells[a];
      const Cell& B = cells_.cells[b];
      for (int i = A.first; i < A.first + A.count; ++i)
        for (int j = B.first; j < B.first + B.count; ++j) pair_ij(i, j, sh);
    };
    for (int sweep = 0; sweep < 2 * Timeline::max_depth; ++sweep) {
      std::vector<char> cell_src(cells_.n_top, 0);
      bool any = false;
      for (int c = 0; c < cells_.n_top; ++c) {
        const Cell& C = cells_.cells[c];
        for (int i = C.first; i < C.first + C.count && !cell_src[c]; ++i) cell_src[c] = src[i];
        any = any || cell_src[c];
      }
      if (!any) break;
      std::fill(next.begin(), next.end(), 0);
      static constexpr std::array<double, 3> zero{0, 0, 0};
      for (int c = 0; c < cells_.n_top; ++c)
        if (cell_src[c])
          walk_self<Dim>(
              cells_, c, 1.2,
              [&](int a) {
                const Cell& A = cells_.cells[a];
                for (int i = A.first; i < A.first + A.count; ++i)
                  for (int j = i + 1; j < A.first + A.count; ++j) pair_ij(i, j, nullptr);
              },
              [&](int a, int b) { leaf_pair(a, b, &zero); });
      for (const auto& pr : cells_.pairs)
        if (cell_src[pr.ci] || cell_src[pr.cj])
          walk_pair<Dim>(cells_, pr.ci, pr.cj, pr.shift, 1.2, [&](int a, int b) { leaf_pair(a, b, &pr.shift); });
      src.swap(next);
    }
  }

  // Apply a pending first half kick, then move the particle (and its potentials) to tick `to`.
  void drift_particle(std::size_t i, std::int64_t to, double tick) {
    const int nc = p_.n_cons;
    double* u = &p_.cons[i * nc];
    if (p_.flags[i] & 8) {
      const double* du = &p_.dcons[i * nc];
      for (int k = 0; k < nc; ++k) u[k] += 0.5 * du[k];
      p_.flags[i] &= static_cast<std::uint8_t>(~8u);
    }
    for (int d = 0; d < 3; ++d) p_.v[d][i] = u[C_MOMX + d] / u[C_MASS];
    const double dt = static_cast<double>(to - p_.ti_drift[i]) * tick;
    if (dt != 0) {
      for (int d = 0; d < Dim; ++d) p_.x[d][i] += dt * p_.v[d][i];
      if constexpr (S::has_B) S::template drift<Dim>(p_, cfg_, i, dt);
    }
    p_.ti_drift[i] = to;
  }

  // The state at tick ti extrapolated from the last kick with the last evaluation's rate, plus
  // what neighbours have exchanged since (Eq. 26's predicted state).
  void predicted(std::size_t i, std::int64_t ti, double tick, double* up) const {
    const int nc = p_.n_cons;
    const double* u = &p_.cons[i * nc];
    const double* du = &p_.dcons[i * nc];
    const double* pend = &p_.pending[i * nc];
    const double w = p_.dt_eval[i] > 0
                         ? (static_cast<double>(ti - p_.ti_begin[i]) * tick - 0.5 * p_.dt_eval[i]) / p_.dt_eval[i]
                         : 0.0;
    for (int k = 0; k < nc; ++k) up[k] = u[k] + w * du[k] + pend[k];
  }

  void set_primitives(std::size_t i, const double* up, double V) {
    double* w = &p_.prim[i * p_.n_prim];
    const double m = up[C_MASS];
    w[W_RHO] = m / V;
    double v2 = 0;
    for (int d = 0; d < 3; ++d) {
      w[W_VX + d] = up[C_MOMX + d] / m;
      v2 += w[W_VX + d] * w[W_VX + d];
    }
    double emag = 0;
    if constexpr (S::has_B) emag = S::template predict_field<Dim>(p_, cfg_, i, up, V, w);
    const double eint = std::max((up[C_ENERGY] - 0.5 * m * v2 - emag) / m, cfg_.u_floor);
    w[W_P] = (cfg_.gamma - 1.0) * w[W_RHO] * eint;
  }

  void execute(Passes<Dim, S>& P, const tasks::Task& t) {
    using tasks::TaskType;
    static constexpr std::array<double, 3> zero{0, 0, 0};
    const auto pair_of = [&](const tasks::Task& tk) -> const CellPair& { return cells_.pairs[tk.pair]; };
    switch (t.type) {
      case TaskType::drift: drift(P, t.ci); break;
      case TaskType::density_self:
        walk_self<Dim>(cells_, t.ci, 1.0, [&](int a) { P.density_leaf_self(a); },
                       [&](int a, int b) { P.density_leaf_pair(a, b, zero); });
        break;
      case TaskType::density_pair: {
        const CellPair& pr = pair_of(t);
        walk_pair<Dim>(cells_, pr.ci, pr.cj, pr.shift, 1.0,
                       [&](int a, int b) { P.density_leaf_pair(a, b, pr.shift); });
        break;
      }
      case TaskType::ghost: ghost(P, t.ci); break;
      case TaskType::gradient_self:
        walk_self<Dim>(cells_, t.ci, 1.0, [&](int a) { P.gradient_leaf_self(a); },
                       [&](int a, int b) { P.gradient_leaf_pair(a, b, zero); });
        break;
      case TaskType::gradient_pair: {
        const CellPair& pr = pair_of(t);
        walk_pair<Dim>(cells_, pr.ci, pr.cj, pr.shift, 1.0,
                       [&](int a, int b) { P.gradient_leaf_pair(a, b, pr.shift); });
        break;
      }
      case TaskType::gradient_ghost: gradient_ghost(P, t.ci); break;
      case TaskType::vp_smooth_self:
      case TaskType::vp_smooth_pair:
      case TaskType::smooth_ghost:
      case TaskType::cg_self:
      case TaskType::cg_pair:
      case TaskType::cg_ghost:
        if constexpr (S::has_B) S::template extra_task<Dim>(P, cells_, t);
        break;
      case TaskType::flux_self:
        walk_self<Dim>(cells_, t.ci, 1.0, [&](int a) { P.flux_leaf_self(a); },
                       [&](int a, int b) { P.flux_leaf_pair(a, b, zero); });
        break;
      case TaskType::flux_pair: {
        const CellPair& pr = pair_of(t);
        walk_pair<Dim>(cells_, pr.ci, pr.cj, pr.shift, 1.0,
                       [&](int a, int b) { P.flux_leaf_pair(a, b, pr.shift); });
        break;
      }
      case TaskType::end_flux:
        if constexpr (S::has_B) P.for_particles(t.ci, [&](int i) { S::template end_flux<Dim>(p_, cfg_, i, P.dt_own(i)); });
        break;
      case TaskType::kick: kick(P, t.ci); break;
      case TaskType::timestep: timestep(P, t.ci); break;
      case TaskType::count: break;
    }
  }

  // Pending first half kicks, the drift to now (KDK, Eq. 23-24), the reset of the density sums of
  // the active particles and the predicted state of the inactive ones that neighbours will see.
  void drift(Passes<Dim, S>& P, int c) {
    const Cell& C = cells_.cells[c];
    double up[N_CONS_MAX];
    for (int i = C.first; i < C.first + C.count; ++i) {
      drift_particle(i, P.ti_now, P.tick);
      if (p_.active(i)) {
        p_.omega[i] = 0;
        p_.domega_dh[i] = 0;
      } else {
        predicted(i, P.ti_now, P.tick, up);
        set_primitives(i, up, p_.volume[i]);
      }
    }
    refresh_cell_bounds(cells_, c, p_, Dim);
  }

  // Finish h and the volumes, build the predicted primitives of Eq. 26 and reset the gradient sums.
  void ghost(Passes<Dim, S>& P, int c) {
    const int ng = p_.n_grad;
    double up[N_CONS_MAX];
    P.for_particles(c, [&](int i) {
      P.converge_h(i);
      const double V = 1.0 / p_.omega[i];
      p_.volume[i] = V;
      predicted(i, P.ti_now, P.tick, up);
      set_primitives(i, up, V);
      std::fill(&p_.T[i * 9], &p_.T[i * 9] + 9, 0.0);
      std::fill(&p_.grad[i * ng * 3], &p_.grad[i * ng * 3] + ng * 3, 0.0);
      p_.rmax[i] = 0;
      const int np = p_.n_prim;
      for (int f = 0; f < np; ++f) p_.gmin[i * np + f] = p_.gmax[i * np + f] = p_.prim[i * np + f];
    });
    refresh_cell_hmax(c);
  }

  void refresh_cell_hmax(int c) {
    // Only hmax: the bounding boxes are read concurrently by neighbouring ghosts.
    struct Rec {
      static double go(Cells& cs, int ci, const Particles& p) {
        Cell& cl = cs.cells[ci];
        double h = 0;
        if (cl.leaf())
          for (int k = cl.first; k < cl.first + cl.count; ++k) h = std::max(h, p.h[k]);
        else
          for (int o = 0; o < cl.n_children; ++o) h = std::max(h, go(cs, cl.child_first + o, p));
        cs.cells[ci].hmax = h;
        return h;
      }
    };
    Rec::go(cells_, c, p_);
  }

  void gradient_ghost(Passes<Dim, S>& P, int c) {
    const int nc = p_.n_cons;
    P.for_particles(c, [&](int i) {
      P.finish_gradients(i);
      if constexpr (S::has_B) S::template gradient_ghost<Dim>(p_, cfg_, i);
      std::fill(&p_.dcons[i * nc], &p_.dcons[i * nc] + nc, 0.0);
      p_.vsig[i] = 0;
      p_.divB[i] = 0;
      for (int d = 0; d < 3; ++d) p_.gradpsi[i * 3 + d] = 0;
    });
  }

  // Second half kick with this evaluation's exchanges plus everything banked while inactive;
  // the first half kick of the next step waits for the next drift.
  void kick(Passes<Dim, S>& P, int c) {
    const int nc = p_.n_cons;
    P.for_particles(c, [&](int i) {
      double* u = &p_.cons[i * nc];
      const double* du = &p_.dcons[i * nc];
      double* pend = &p_.pending[i * nc];
      if (!initial_)
        for (int k = 0; k < nc; ++k) u[k] += 0.5 * du[k] + pend[k];
      std::fill(pend, pend + nc, 0.0);
      if (!(u[C_MASS] > 0))
        throw std::runtime_error("particle " + std::to_string(p_.id[i]) + " lost all its mass (MFV)");
      for (int d = 0; d < 3; ++d) p_.v[d][i] = u[C_MOMX + d] / u[C_MASS];
      p_.flags[i] |= 8;
      p_.dt_eval[i] = P.dt_own(i);
    });
  }

  // CFL from the pairwise signal speed (Hopkins 2015, Eq. 31), on the particle's own size.
  void timestep(Passes<Dim, S>& P, int c) {
    P.for_particles(c, [&](int i) {
      const double vs = p_.vsig[i];
      if constexpr (S::has_B) p_.ch[i] = cfg_.ch_factor * vs;  // Sec. 3.1: c_h,i = v_sig,i^max / 2
      const double L = std::pow(p_.volume[i], 1.0 / Dim);
      dt_want_[i] = vs > 0 ? std::min(2.0 * cfg_.cfl * L / vs, dt_max_) : dt_max_;
    });
  }

  const config::Params& prm_;
  RunOptions opts_;
  PhysicsConfig cfg_;
  Kernel<Dim> K_;
  Timeline timeline_;
  Box box_;
  Particles p_;
  Cells cells_;
  std::unique_ptr<tasks::TaskGraph> graph_;
  std::unique_ptr<tbb::global_control> control_;
  std::unique_ptr<io::RunOutput> out_;
  std::vector<double> dt_want_;
  std::vector<double> ic_u_;                 // initial specific energies and fields, until the
  std::vector<std::array<double, 3>> ic_B_;  // first evaluation has the volumes
  std::vector<std::uint64_t> ic_id_;
  std::unique_ptr<tasks::TaskGraph> last_graph_;
  bool global_step_ = true;
  long woken_ = 0;
  int bin_gap_ = 0;
  std::vector<tasks::TaskRecord> records_;
  std::vector<long> dump_steps_;
  std::atomic<bool> h_capped_{false};
  std::atomic<long> retries_{0};
  bool serial_ = false, initialised_ = false;
  int split_size_ = 32, task_size_ = 256;
  long max_steps_ = 0, steps_ = 0, updates_ = 0;
  double dt_min_ = 0, dt_max_ = 1e30, dt_last_ = 0, hcap_ = 0, drift_since_rebuild_ = 0;
  bool initial_ = false;
  clock::time_point wall_start_ = clock::now();
};

}  // namespace vpmhd
