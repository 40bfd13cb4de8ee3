#pragma once
// The checks of an IC file read in parts, one per rank, that need every part: the first
// defect over all ranks (so each rank reports the line a one-rank run reports), repeated
// positions and ParticleIDs (found by sending each key to the rank its hash names), and the
// sums and extrema over all particles. On one rank each is the plain local computation.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vpmhd::io {

// Every rank's `at` (the global index of its first defect, -1 for a defect of the file as a
// whole, none: no defect) and message; returns the message of the smallest `at` (the lowest
// rank's among equals) on every rank, or "" when no rank found a defect.
inline constexpr std::int64_t none = INT64_MAX;
std::string first_defect(std::int64_t at, const std::string& message);

// Two particles with equal keys: b the smallest global index that repeats the key of an earlier
// particle, a the first particle with that key (a = b = -1: none); labels are their ParticleIDs
// as the file gives them (-1 without).
struct Repeat {
  std::int64_t a = -1, b = -1, label_a = -1, label_b = -1;
  std::array<double, 3> x{0, 0, 0};  // the shared position (positions)
  std::uint64_t id = 0;              // the shared ID (IDs)
};
// Positions: x is 3 per particle; labels may be empty. The same answer on every rank.
Repeat first_repeated_position(const std::vector<double>& x, std::size_t offset, const std::vector<long long>& labels);
Repeat first_repeated_id(const std::vector<std::uint64_t>& id, std::size_t offset);

// Over all ranks: the exact sum (order-independent, so the same bits on any rank count).
double sum_all(const std::vector<double>& v);
// Over all ranks: whether every rank's flag is true; the largest value.
bool all_ranks(bool flag);
double max_all(double v);

}  // namespace vpmhd::io
