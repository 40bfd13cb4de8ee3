#pragma once
// The recipe of one step (the paper's Sec. 3.3 and Eq. 23-26 as a task chain):
//   drift -> density (self, pairs) -> ghost -> gradient (self, pairs) -> gradient_ghost
//         -> the scheme's passes, each (self, pairs) -> its ghost
//         -> flux (self, pairs) -> end_flux -> kick -> timestep
// per active cell and its neighbours. A cell's next pass waits only for its own chain and its
// neighbours', never for a global barrier.
#include <memory>
#include <vector>

#include "tasks/graph.hpp"

namespace vpmhd::tasks {

// `scheme_passes` are inserted between gradient_ghost and the fluxes in the order given. Only
// cells flagged in `active` (an empty list means all) get self, ghost and kick tasks; their
// neighbours are drifted and take part in the pairs.
// With ranks, `local` and `dests` are those of GraphBuilder.
std::unique_ptr<TaskGraph> step_graph(const Cells& cells, const std::vector<const Pass*>& scheme_passes,
                                      const std::vector<char>& active = {}, const std::vector<char>& local = {},
                                      const std::vector<std::vector<int>>* dests = nullptr);

}  // namespace vpmhd::tasks
