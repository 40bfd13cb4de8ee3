#pragma once
// The step's task graph: one node per (task type, cell or cell pair), an edge per dependency.
// Pair tasks that share a cell are chained in a fixed order (a "conflict edge"), so that no two
// tasks writing the same cell run together: race-free without locks, exactly conservative, and
// bitwise reproducible whatever the thread count.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "geometry/cells.hpp"
#include "tasks/task_types.hpp"

namespace vpmhd::tasks {

struct Task {
  TaskType type;
  int ci = -1, cj = -1;  // top cells; cj = -1 for self and per-cell tasks
  int pair = -1;         // index into Cells::pairs for pair tasks
  int depth = 0;
  int count = 0;         // particles touched
};

struct TaskRecord {  // one executed task, for the dumps
  int task;
  int thread;
  std::int64_t start_ns, end_ns;
};

class TaskGraph {
 public:
  // A self/pair pass with its ghost, inserted between gradient_ghost and the fluxes (the VP
  // smoothing, or one constrained-gradient iteration).
  struct ExtraPass {
    TaskType self, pair, ghost;
  };
  // Build the tasks and dependencies of one step. Only cells flagged in `active` (holding
  // particles whose step ends now) get self, ghost and kick tasks; their neighbours are drifted
  // and take part in the pairs. An empty `active` means every cell.
  TaskGraph(const Cells& cells, const std::vector<ExtraPass>& extra, const std::vector<char>& active = {});
  ~TaskGraph();
  TaskGraph(const TaskGraph&) = delete;
  TaskGraph& operator=(const TaskGraph&) = delete;

  const std::vector<Task>& tasks() const { return tasks_; }
  const std::vector<std::pair<int, int>>& edges() const { return edges_; }

  // Run every task once: through the oneTBB flow graph, or one after another in index order
  // (a topological order) when `serial` is set. With `record`, each task's thread and
  // start/end times are appended to `records` (thread-safe).
  void run(const std::function<void(const Task&)>& body, bool serial, bool record,
           std::vector<TaskRecord>* records);

 private:
  struct Flow;
  std::vector<Task> tasks_;
  std::vector<std::pair<int, int>> edges_;
  std::unique_ptr<Flow> flow_;
  int add(const Task& t);
  void edge(int from, int to) { edges_.push_back({from, to}); }
};

std::int64_t now_ns();

}  // namespace vpmhd::tasks
