#pragma once
// What the step loop does differently with ranks, between the steps: the rebuild that moves
// particles to the owners of their new cells and gathers the foreign cells (the halo), the halo
// refreshes after a step and during the time-step limiter, and the gathering of every rank's
// particles for a snapshot. All of them keep the one-rank order of particles inside each cell,
// which is what makes a run's results independent of the ranks (src/parallel/domain.hpp).
#include <cstdint>
#include <vector>

#include "core/particles.hpp"
#include "geometry/cells.hpp"
#include "parallel/domain.hpp"
#include "tasks/graph.hpp"

namespace vpmhd::parallel {

struct RebuildSpec {
  double reach = 0;
  int target = 256, split = 32;
  std::size_t n_global = 0;
  bool first = false;        // p holds this rank's part of the initial conditions, rows first...
  std::size_t offset = 0;    // ...offset + p.n of the scene's order
  const std::vector<double>* cost = nullptr;  // per top cell: repartition with METIS on it
  std::vector<int>* sent_to = nullptr;        // first: the rank each initial row went to
};

// Sort the own particles (drifted and wrapped) into new cells, hand those whose cell another
// rank owns to it, and copy the foreign cells within reach from their owners. On return p holds
// the own particles and the halo, cs their cells (Cell::owner set), dom its lists.
void distribute(Particles& p, Cells& cs, Domain& dom, const Box& box, const RebuildSpec& spec);

// Every field of the halo particles and the bounds of their cell trees, from the owners.
void halo_full(Particles& p, Cells& cs, const Domain& dom);
// Bins and the integer times (and `src`, the limiter's sweep flags, when given), from the owners.
void halo_bins(Particles& p, const Cells& cs, const Domain& dom, std::vector<char>* src);

// This rank's own particles (no halo), top cell by top cell.
Particles own_particles(const Particles& p, const Cells& cs, const Domain& dom);

// Every rank's tasks, edges and records of a dumped step on rank 0, task ids offset rank by rank;
// `passes` names every pass a task may belong to (their addresses differ between processes).
struct GatheredDump {
  std::vector<tasks::Task> tasks;
  std::vector<std::pair<int, int>> edges;
  std::vector<tasks::TaskRecord> records;
  std::vector<int> rank_of;
};
GatheredDump gather_dump(const std::vector<tasks::Task>& tasks, const std::vector<std::pair<int, int>>& edges,
                         const std::vector<tasks::TaskRecord>& records, const std::vector<const tasks::Pass*>& passes);

// A particle set with the same field layout and no particles.
Particles empty_like(const Particles& p);

}  // namespace vpmhd::parallel
