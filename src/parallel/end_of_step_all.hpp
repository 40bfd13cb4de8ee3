#pragma once
// The end-of-step record over ranks: each rank's counters and its own cells' tallies in one
// allgather, combined in cell order on every rank (src/time/end_of_step.hpp), so that the record
// — the next step's time, the rebuild decision, the statistics — is the same bits on every rank
// and equal to a one-rank run's.
#include <cstring>
#include <vector>

#include "parallel/comm.hpp"
#include "time/end_of_step.hpp"

namespace vpmhd::parallel {

template <int Dim, class S>
EndOfStep end_of_step_all(const Particles& p, const PhysicsConfig& cfg, const Cells& cs, const std::vector<char>& own,
                          const RankTally& mine) {
  std::vector<char> out(sizeof(RankTally));
  std::memcpy(out.data(), &mine, sizeof(RankTally));
  for (int c = 0; c < cs.n_top; ++c) {
    if (!own[c]) continue;
    const CellTally t = tally_cell<Dim, S>(p, cfg, cs.cells[c].first, cs.cells[c].count);
    const std::size_t at = out.size();
    out.resize(at + sizeof(std::int32_t) + sizeof(CellTally));
    const std::int32_t cell = c;
    std::memcpy(out.data() + at, &cell, sizeof cell);
    std::memcpy(out.data() + at + sizeof cell, &t, sizeof t);
  }
  std::vector<int> sizes;
  const std::vector<char> all = allgather_bytes(out, &sizes);
  std::vector<RankTally> ranks(sizes.size());
  std::vector<CellTally> tally(cs.n_top);
  std::vector<const CellTally*> by_cell(cs.n_top, nullptr);
  std::size_t at = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    const std::size_t end = at + static_cast<std::size_t>(sizes[r]);
    std::memcpy(&ranks[r], all.data() + at, sizeof(RankTally));
    at += sizeof(RankTally);
    while (at < end) {
      std::int32_t cell = 0;
      std::memcpy(&cell, all.data() + at, sizeof cell);
      std::memcpy(&tally[cell], all.data() + at + sizeof cell, sizeof(CellTally));
      by_cell[cell] = &tally[cell];
      at += sizeof cell + sizeof(CellTally);
    }
  }
  std::vector<const CellTally*> cells;
  for (const CellTally* t : by_cell)
    if (t) cells.push_back(t);
  return combine_tallies(cells, ranks);
}

}  // namespace vpmhd::parallel
