#pragma once
// The end-of-step record over ranks: each rank's counters and its own cells' tallies in one
// allgather, combined in cell order on every rank (src/time/end_of_step.hpp), so that the record
// — the next step's time, the rebuild decision, the statistics — is the same bits on every rank
// and equal to a one-rank run's.
#include <vector>

#include "parallel/comm.hpp"
#include "parallel/domain.hpp"
#include "time/end_of_step.hpp"

namespace vpmhd::parallel {

template <int Dim, class S>
EndOfStep end_of_step_all(const Particles& p, const PhysicsConfig& cfg, const Cells& cs, const std::vector<char>& own,
                          const RankTally& mine) {
  std::vector<char> out;
  put(out, mine);
  for (int c = 0; c < cs.n_top; ++c) {
    if (!own[c]) continue;
    put(out, static_cast<std::int32_t>(c));
    put(out, tally_cell<Dim, S>(p, cfg, cs.cells[c].first, cs.cells[c].count));
  }
  std::vector<int> sizes;
  const std::vector<char> all = allgather_bytes(out, &sizes);
  std::vector<RankTally> ranks;
  std::vector<CellTally> tally(cs.n_top);
  std::vector<const CellTally*> by_cell(cs.n_top, nullptr);
  const char* at = all.data();
  for (int size : sizes) {
    const char* end = at + size;
    ranks.push_back(take<RankTally>(at));
    while (at < end) {
      const std::int32_t cell = take<std::int32_t>(at);
      tally[cell] = take<CellTally>(at);
      by_cell[cell] = &tally[cell];
    }
  }
  std::vector<const CellTally*> cells;
  for (const CellTally* t : by_cell)
    if (t) cells.push_back(t);
  return combine_tallies(cells, ranks);
}

}  // namespace vpmhd::parallel
