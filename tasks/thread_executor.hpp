#pragma once
// The task graph on plain std::thread workers, for ThreadSanitizer builds (VPMHD_TSAN).
// The sanitizer cannot see the happens-before edges that oneTBB's uninstrumented library draws
// (its task pool hands memory from thread to thread), so under the flow graph it reports races
// inside oneTBB that bury any real race between task bodies. This executor runs the same tasks
// along the same edges with a mutex-guarded ready list and atomic predecessor counts, all of
// which the sanitizer sees: a race it reports is one between two task bodies the graph let run
// together, i.e. a missing edge.
#include <functional>
#include <utility>
#include <vector>

namespace vpmhd::tasks {

// Runs run_one(k) for every task k in [0, n) on `threads` workers, each after all its
// predecessors along `edges` (from, to); `thread_of` receives the worker's index for the dumps.
void run_on_threads(int n, const std::vector<std::pair<int, int>>& edges, int threads,
                    const std::function<void(int task, int thread)>& run_one);

}  // namespace vpmhd::tasks
