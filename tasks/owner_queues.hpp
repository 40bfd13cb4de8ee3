#pragma once
// Owner queues: the graph's tasks on a pool of plain threads, each top cell owned by one of them
// (SWIFT's per-thread queues; Schaller et al. 2016, Sec. 3). A task that becomes ready goes to
// the queue of its first cell's owner; a thread takes the newest task of its own queue and, only
// when that is empty, the oldest of another's. A cell's particles then stay in one core's caches
// from pass to pass, where a scheduler that hands each ready task to whichever thread is free
// moves them between cores several times a step; on two cores that costs more than the idle
// time it saves (docs/performance.md, "Where two threads lose").
// Which thread runs a task never changes a result: tasks that write the same cell are chained
// by the graph's edges, so every sum is taken in the same order.
// The pool is the process's; between graphs its threads spin briefly, then sleep. Its
// synchronisation is mutexes and atomics only, which ThreadSanitizer sees, so sanitizer builds
// run every graph on it.
#include <chrono>
#include <functional>
#include <utility>
#include <vector>

namespace vpmhd::tasks {

struct OwnedGraph {
  int n = 0;
  std::vector<int> succ_first, succ;  // successors of task k: succ[succ_first[k] .. succ_first[k + 1])
  std::vector<int> npred;             // predecessors per task
  std::vector<int> owner;             // owning thread per task
  std::vector<char> urgent;           // taken before the others of its queue
};

// Builds the successor lists from `edges` (from, to).
OwnedGraph owned_graph(int n, const std::vector<std::pair<int, int>>& edges, std::vector<int> owner,
                       std::vector<char> urgent);

// Runs every task of `g` once, each after its predecessors, on `threads` threads (the caller's
// is thread 0). run_one(k, thread, done) runs task k and returns true; or it starts an
// asynchronous task, returns false and arranges for done(k) to be called, from any thread,
// once the task has finished. The first exception a task throws stops the run (tasks already
// started finish) and is rethrown here.
using RunOne = std::function<bool(int task, int thread, const std::function<void(int)>& done)>;
void run_owned(const OwnedGraph& g, int threads, const RunOne& run_one);

// How long the pool's threads spin for their next job before they sleep (200 µs unless set).
// Zero while oneTBB's flow graph runs the graphs: its threads would share the cores with
// spinning ones.
void set_pool_spin(std::chrono::microseconds spin);

// body(c) once for each c in [0, n), with no order among them, each on the thread that owns it
// (`owner[c]`, the graphs' thread domains) on oneTBB's max_allowed_parallelism threads; one
// after another on this thread when `owner` does not hold n entries or one thread is allowed.
// For the per-cell sweeps between graphs (the step's record, the time bins): each body writes
// only its own cell's particles and slots, so the result has the bits of a serial sweep.
void for_each_owned(int n, const std::vector<int>& owner, const std::function<void(int)>& body);

}  // namespace vpmhd::tasks
