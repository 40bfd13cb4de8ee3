#include "time/decomposition.hpp"

#include <algorithm>
#include <cstdio>

#include "parallel/comm.hpp"
#include "parallel/ranks.hpp"

namespace vpmhd {

Decomposition::Decomposition(double rebalance_threshold, long rebalance_every, std::size_t n_global,
                             std::size_t ic_offset)
    : n_global_(n_global),
      ic_offset_(ic_offset),
      rebalance_threshold_(rebalance_threshold),
      rebalance_every_(rebalance_every) {
  dom_.rank = parallel::world().rank;
  dom_.size = parallel::world().size;
}

void Decomposition::distribute(Particles& p, Cells& cells, const Box& box, double reach, int target, int split,
                               bool rebalance, long step, StartupFields& startup) {
  parallel::RebuildSpec spec;
  spec.reach = reach;
  spec.target = target;
  spec.split = split;
  spec.n_global = n_global_;
  spec.first = !distributed_;
  spec.offset = ic_offset_;
  std::vector<int> sent_to;
  if (spec.first) spec.sent_to = &sent_to;
  // Each cell weighs what its owner's tasks on it cost since the last repartition.
  std::vector<double> cost(cell_ns_.begin(), cell_ns_.end());
  if (rebalance) {
    parallel::allreduce_sum(cost.data(), static_cast<int>(cost.size()));
    spec.cost = &cost;
    ++rebalances_;
  }
  parallel::distribute(p, cells, dom_, box, spec);
  if (spec.first) startup = send_startup_fields(std::move(startup), sent_to);
  if (rebalance || spec.first) {
    balanced_at_ = step;
    work_ = 0;
  }
  distributed_ = true;
  mark_own(cells);
}

void Decomposition::adopt(const Cells& cells, long step) {
  dom_.owner.assign(cells.n_top, 0);
  for (int c = 0; c < cells.n_top; ++c) dom_.owner[c] = cells.cells[c].owner;
  dom_.build_lists(cells);
  std::int64_t n = 0;
  for (int c = 0; c < cells.n_top; ++c)
    if (dom_.local(c)) n += cells.cells[c].count;
  parallel::allreduce_sum_i64(&n, 1);
  n_global_ = static_cast<std::size_t>(n);
  distributed_ = true;
  mark_own(cells);
  balanced_at_ = step;
}

void Decomposition::mark_own(const Cells& cells) {
  cell_ns_ = std::vector<std::atomic<long long>>(cells.n_top);
  own_.assign(cells.n_top, 0);
  for (int c = 0; c < cells.n_top; ++c) own_[c] = dom_.local(c);
}

void Decomposition::comm_since(std::chrono::steady_clock::time_point since, double extra, long long bytes,
                               long messages) {
  comm_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count() + extra;
  comm_bytes_ += bytes;
  comm_messages_ += messages;
}

std::string Decomposition::communication_line(const Cells& cells, std::size_t n_held, double wall_seconds,
                                              long steps) const {
  const double wall = std::max(wall_seconds, 1e-30);
  double share[2] = {comm_seconds_ / wall, -comm_seconds_ / wall};
  parallel::allreduce_max(share, 2);
  std::int64_t own = 0;
  for (int c = 0; c < cells.n_top; ++c)
    if (own_[c]) own += cells.cells[c].count;
  std::int64_t traffic[4] = {comm_bytes_, comm_messages_, own, static_cast<std::int64_t>(n_held) - own};
  parallel::allreduce_sum_i64(traffic, 4);
  std::int64_t peers = static_cast<std::int64_t>(dom_.peers.size());
  parallel::allreduce_max_i64(&peers, 1);
  steps = std::max<long>(steps, 1);
  char line[400];
  std::snprintf(line, sizeof line,
                "# ranks: %d, repartitions %ld; communication %.1f %% of the wall time on the busiest rank (%.1f %% on "
                "the least); halo copies %.3f per own particle, at most %ld peers; halo tasks sent %lld B in %lld "
                "messages per step",
                dom_.size, rebalances_, 100 * share[0], -100 * share[1],
                static_cast<double>(traffic[3]) / static_cast<double>(std::max<std::int64_t>(traffic[2], 1)),
                static_cast<long>(peers), static_cast<long long>(traffic[0] / steps),
                static_cast<long long>(traffic[1] / steps));
  return line;
}

}  // namespace vpmhd
