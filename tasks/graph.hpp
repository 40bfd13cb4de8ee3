#pragma once
// A task graph: one node per task, an edge per dependency, run on oneTBB's flow graph or, for
// debugging, serially in index order (and, in ThreadSanitizer builds, on the plain threads of
// tasks/thread_executor.hpp). The graph knows nothing of what a step does: the step's
// recipe (tasks/recipe.hpp) builds it from shapes and passes with the helpers below.
// Pair tasks that share a cell are chained in a fixed order (a "conflict edge"), so that no two
// tasks writing the same cell run together: race-free without locks, exactly conservative, and
// bitwise reproducible whatever the thread count.
#include <cstdint>
#include <functional>
#include <initializer_list>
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
  int count = 0;  // particles touched
};

struct TaskRecord {  // one executed task, for the dumps
  int task;
  int thread;
  std::int64_t start_ns, end_ns;
};

class TaskGraph {
 public:
  TaskGraph();
  ~TaskGraph();
  TaskGraph(const TaskGraph&) = delete;
  TaskGraph& operator=(const TaskGraph&) = delete;

  int add(const Task& t);
  void edge(int from, int to) { edges_.push_back({from, to}); }
  void finalise();  // drop duplicate edges; no task or edge may be added afterwards

  const std::vector<Task>& tasks() const { return tasks_; }
  const std::vector<std::pair<int, int>>& edges() const { return edges_; }

  // Run every task once: through the oneTBB flow graph, or one after another in index order
  // (a topological order) when `serial` is set. With `record`, each task's thread and
  // start/end times are appended to `records` (thread-safe).
  void run(const std::function<void(const Task&)>& body, bool serial, bool record, std::vector<TaskRecord>* records);

 private:
  struct Flow;
  std::vector<Task> tasks_;
  std::vector<std::pair<int, int>> edges_;
  std::unique_ptr<Flow> flow_;
};

// Building blocks of a recipe over the top cells of `cells`. `active` flags the cells that hold
// particles whose step ends now; `needed` those that take part (active ones and their neighbours).
class GraphBuilder {
 public:
  GraphBuilder(TaskGraph& g, const Cells& cells, std::vector<char> active);
  const std::vector<char>& active() const { return active_; }
  const std::vector<char>& needed() const { return needed_; }
  // Per flagged cell, one task of each shape in turn, each after the one before (the first after
  // `after[c]` where that is >= 0); returns the last, -1 elsewhere.
  std::vector<int> per_cell(std::initializer_list<Shape> shapes, const std::vector<char>& which,
                            const std::vector<int>& after);
  // Self tasks of the active cells and pair tasks touching one, chained per cell; returns, per
  // cell, the last task of its chain (its entry where it has none).
  std::vector<int> neighbour_pass(const Pass& pass, const std::vector<int>& entry);
  // The pass's ghost on active cells; a needed but inactive cell keeps `idle[c]` as its entry.
  std::vector<int> ghost(const Pass& pass, const std::vector<int>& last, const std::vector<int>& idle);

 private:
  TaskGraph& g_;
  const Cells& cs_;
  std::vector<char> active_, needed_;
  std::vector<int> order_;  // pairs by offset class, then by colour
};

std::int64_t now_ns();

}  // namespace vpmhd::tasks
