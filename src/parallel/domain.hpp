#pragma once
// Cells over ranks (SWIFT's proxies, Schaller et al. 2016, Sec. 2.3): each top cell has an
// owner; a rank holds the particles of its own cells and a copy of every foreign cell that
// shares a pair with one of them (its halo). The pair tasks of a rank are those touching one of
// its cells, run in one-rank order on exact copies of the foreign particles, so each rank
// computes for its own particles what a one-rank run computes, bit for bit.
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/particles.hpp"
#include "geometry/cells.hpp"

namespace vpmhd::parallel {

struct Domain {
  int rank = 0, size = 1;
  std::vector<int> owner;                    // per top cell
  std::vector<int> peers;                    // ranks sharing a pair with this one, increasing
  std::vector<std::vector<int>> send_cells;  // per peer: own cells in its halo, increasing
  std::vector<std::vector<int>> recv_cells;  // per peer: its cells in this rank's halo, increasing
  std::vector<std::vector<int>> dests;       // per top cell (own ones): the peers that hold a copy

  bool on() const { return size > 1; }
  bool local(int top) const { return owner.empty() || owner[top] == rank; }
  int peer_index(int r) const;
  // The halo lists from the cell pairs and `owner`.
  void build_lists(const Cells& cs);
};

// Space-filling-curve split (Morton order of the top cells), each rank a contiguous run of the
// curve holding about the same weight.
std::vector<int> partition_sfc(const Cells& cs, const std::vector<double>& weight, int nranks);
// METIS k-way partition of the cell graph (vertices weighted by cost, edges by the pairs);
// the SFC split where METIS cannot run (one rank, fewer cells than ranks, or a METIS error).
std::vector<int> partition_metis(const Cells& cs, const std::vector<double>& weight, int nranks);

// Every registered field of particles [first, first+count), appended to `buf`; `positions`
// false packs only what the pair passes read of a neighbour (FieldFlag F_HALO) and leaves out x
// (unchanged within a step, and read concurrently by ghosts): the exchanges inside a step.
void pack_range(const Particles& p, int first, int count, bool positions, std::vector<char>& buf);
// The same layout for the particles `idx` in that order (unpack_range reads it back).
void pack_indices(const Particles& p, const std::vector<std::uint32_t>& idx, std::vector<char>& buf);
// The inverse, reading from `at` (advanced).
void unpack_range(Particles& p, int first, int count, bool positions, const char*& at);
// The bytes pack_range writes per particle.
std::size_t packed_bytes(const Particles& p, bool positions);

// A trivially copyable value appended to / read from (and `at` advanced past) a byte buffer.
template <class T>
void put(std::vector<char>& b, const T& v) {
  const std::size_t at = b.size();
  b.resize(at + sizeof(T));
  std::memcpy(b.data() + at, &v, sizeof(T));
}
template <class T>
T take(const char*& at) {
  T v;
  std::memcpy(&v, at, sizeof(T));
  at += sizeof(T);
  return v;
}

// The hmax of every cell of a top cell's tree, in walk order (the ghosts refresh them).
void pack_tree_hmax(const Cells& cs, int top, std::vector<char>& buf);
void unpack_tree_hmax(Cells& cs, int top, const char*& at);

}  // namespace vpmhd::parallel
