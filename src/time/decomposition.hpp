#pragma once
// What a run over ranks keeps beside the state (docs/parallel.md): the owners of the top cells
// and the halo lists, which top cells are this rank's, the measured task time per own cell that
// a repartition weighs, and the time and traffic spent communicating. On one rank it is inert:
// on() is false, own() empty (every cell is this rank's) and each call returns at once.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/cells.hpp"
#include "parallel/domain.hpp"
#include "tasks/graph.hpp"
#include "time/startup.hpp"

namespace vpmhd {

class Decomposition {
 public:
  Decomposition(double rebalance_threshold, long rebalance_every, std::size_t n_global, std::size_t ic_offset);

  bool on() const { return dom_.on(); }
  int rank() const { return dom_.rank; }
  int size() const { return dom_.size; }
  const parallel::Domain& domain() const { return dom_; }
  const std::vector<char>& own() const { return own_; }  // per top cell; empty on one rank
  std::size_t n_global() const { return n_global_; }
  const std::vector<std::vector<int>>* dests() const { return on() ? &dom_.dests : nullptr; }

  // A rebuild's share: the owners (kept, drawn, or repartitioned on the measured costs when
  // `rebalance`), the migration and the halo (parallel::distribute). The first call also sends
  // the initial fields of the particles it moves to their new ranks.
  void distribute(Particles& p, Cells& cells, const Box& box, double reach, int target, int split, bool rebalance,
                  long step, StartupFields& startup);
  // Whether the rebuild due now should also repartition: imbalance above the threshold, and
  // the last repartition at least rebalance_every steps ago.
  bool rebalance_due(long step, double imbalance) const {
    return on() && step - balanced_at_ >= rebalance_every_ && imbalance > rebalance_threshold_;
  }
  // After a restore: the decomposition the checkpoint's cells carry (their owners).
  void adopt(const Cells& cells, long step);

  // A task's time, to this rank's work and to the own cells it works for (halves for a pair of two).
  void charge(const tasks::Task& t, std::int64_t ns) {
    work_.fetch_add(ns, std::memory_order_relaxed);
    const bool i = t.ci >= 0 && own_[t.ci], j = t.cj >= 0 && own_[t.cj];
    if (i && j) {
      cell_ns_[t.ci].fetch_add(ns / 2, std::memory_order_relaxed);
      cell_ns_[t.cj].fetch_add(ns - ns / 2, std::memory_order_relaxed);
    } else if (i || j) {
      cell_ns_[i ? t.ci : t.cj].fetch_add(ns, std::memory_order_relaxed);
    }
  }
  std::int64_t work_ns() const { return work_.load(); }  // since the last repartition

  // Wall time spent communicating between steps (and, `extra`, by the progress thread), with
  // the bytes and messages the halo tasks sent.
  void comm_since(std::chrono::steady_clock::time_point since, double extra = 0, long long bytes = 0,
                  long messages = 0);
  // timesteps.txt's line on communication (a collective): the largest and smallest share of the
  // wall time, the halo copies per own particle, the peers and the halo tasks' traffic per step.
  std::string communication_line(const Cells& cells, std::size_t n_held, double wall_seconds, long steps) const;

  // Rank r's part of a checkpoint set: PATH for rank 0, PATH.rankR beside it.
  static std::string part(const std::string& path, int rank) {
    return rank == 0 ? path : path + ".rank" + std::to_string(rank);
  }

 private:
  void mark_own(const Cells& cells);

  parallel::Domain dom_;
  std::vector<char> own_;
  bool distributed_ = false;
  std::size_t n_global_ = 0, ic_offset_ = 0;  // all ranks' particles; the scene's row of this rank's first
  double rebalance_threshold_ = 0.1;
  long rebalance_every_ = 100, balanced_at_ = 0, rebalances_ = 0;
  std::atomic<std::int64_t> work_{0};
  std::vector<std::atomic<long long>> cell_ns_;  // own cells' task time since the last repartition
  double comm_seconds_ = 0;
  long long comm_bytes_ = 0;
  long comm_messages_ = 0;
};

}  // namespace vpmhd
