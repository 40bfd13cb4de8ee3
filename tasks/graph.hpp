#pragma once
// A task graph: one node per task, an edge per dependency, run on owner queues
// (tasks/owner_queues.hpp), on oneTBB's flow graph, or, for debugging, serially in index order.
// The graph knows nothing of what a step does: the step's recipe (tasks/recipe.hpp) builds it
// from shapes and passes with the helpers below.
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
#include "tasks/owner_queues.hpp"
#include "tasks/task_types.hpp"

namespace vpmhd::tasks {

struct Task {
  TaskType type;
  int ci = -1, cj = -1;  // top cells; cj = -1 for self and per-cell tasks
  int pair = -1;         // index into Cells::pairs for pair tasks
  int depth = 0;
  int count = 0;  // particles touched
  int slot = -1;  // send and recv: which ghost's state (0 density, 1 gradient, 2... scheme passes)
  bool urgent = false;  // works on a cell other ranks wait for: scheduled before the others
};

struct TaskRecord {  // one executed task, for the dumps
  int task;
  int thread;
  std::int64_t start_ns, end_ns;
};

// How a graph's tasks are run (`Runtime.scheduler`, `Runtime.serial`). ThreadSanitizer builds
// run flow_graph as owner_queues: the sanitizer cannot see oneTBB's hand-offs between threads.
enum class Executor { serial, owner_queues, flow_graph };

class TaskGraph {
 public:
  TaskGraph();
  ~TaskGraph();
  TaskGraph(const TaskGraph&) = delete;
  TaskGraph& operator=(const TaskGraph&) = delete;

  int add(const Task& t);
  void edge(int from, int to) { edges_.push_back({from, to}); }
  void finalise();  // drop duplicate edges; no task or edge may be added afterwards
  // The thread that owns each top cell under owner queues (a task belongs to its first cell's).
  void set_domains(std::vector<int> owner_of_cell) { domains_ = std::move(owner_of_cell); }

  const std::vector<Task>& tasks() const { return tasks_; }
  const std::vector<std::pair<int, int>>& edges() const { return edges_; }

  // Run every task once, on the owner queues or the oneTBB flow graph (threads: oneTBB's
  // max_allowed_parallelism), or one after another in index order (a topological order). With
  // `record`, each task's thread and start/end times are appended to `records` (thread-safe).
  // recv tasks (Shape::recv) are asynchronous when `async` is given: async(task, done) starts
  // them and returns; whoever completes them calls done() (from any thread), and their
  // successors run after that. Serially, and without `async`, body() runs them to completion.
  using Done = std::function<void()>;
  using AsyncBody = std::function<void(const Task&, Done)>;
  void run(const std::function<void(const Task&)>& body, Executor exec, bool record, std::vector<TaskRecord>* records,
           const AsyncBody* async = nullptr);

 private:
  struct Flow;
  void start_async(Flow* f, int id);
  void run_owned(const std::function<void(const Task&)>& body, bool record, std::vector<TaskRecord>* records,
                 const AsyncBody* async);
  std::vector<Task> tasks_;
  std::vector<std::pair<int, int>> edges_;
  std::vector<int> domains_;
  std::unique_ptr<Flow> flow_;
  std::unique_ptr<OwnedGraph> owned_;
};

// Building blocks of a recipe over the top cells of `cells`. `active` flags the cells that hold
// particles whose step ends now; with ranks, `local` the cells this rank owns and `dests` per
// own cell the ranks holding a copy (empty lists: one rank). `active()` is then the own active
// cells (they get self, ghost and per-cell tasks), the pairs those touching an own cell, and
// `needed()` every cell a task reads (own and foreign ones, drifted here).
class GraphBuilder {
 public:
  GraphBuilder(TaskGraph& g, const Cells& cells, std::vector<char> active, std::vector<char> local = {},
               const std::vector<std::vector<int>>* dests = nullptr);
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
  // With ranks, an own cell that others hold sends its state after the ghost, and a foreign
  // active cell receives it after this rank's tasks on it (`slot` names the exchange).
  std::vector<int> ghost(const Pass& pass, const std::vector<int>& last, const std::vector<int>& idle, int slot);

 private:
  bool runs(const CellPair& pr) const;
  int add(Task t);  // marks the tasks on cells that other ranks copy as urgent
  TaskGraph& g_;
  const Cells& cs_;
  std::vector<char> has_active_, local_, active_, needed_;
  const std::vector<std::vector<int>>* dests_ = nullptr;
  std::vector<int> order_;  // pairs by offset class, then by colour
};

std::int64_t now_ns();

}  // namespace vpmhd::tasks
