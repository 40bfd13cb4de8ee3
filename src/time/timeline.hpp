#pragma once
// The integer timeline of SWIFT (Schaller et al. 2016) and GIZMO: time between two output times
// is cut into 2^max_depth ticks; a particle in time bin b takes steps of 2^b ticks that start
// on multiples of 2^b, so every output time (a segment end) is hit exactly by every particle.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

namespace vpmhd {

class Timeline {
 public:
  static constexpr int max_depth = 56;
  static constexpr std::int64_t ticks_per_segment = std::int64_t{1} << max_depth;

  Timeline(double t_begin, double t_end, std::vector<double> outputs) : t_begin_(t_begin) {
    for (double t : outputs)
      if (t > t_begin && t < t_end) ends_.push_back(t);
    std::sort(ends_.begin(), ends_.end());
    ends_.erase(std::unique(ends_.begin(), ends_.end()), ends_.end());
    ends_.push_back(t_end);
  }

  bool finished() const { return segment_ >= ends_.size(); }
  std::int64_t tick() const { return tick_; }
  double time() const {
    if (finished()) return ends_.back();
    return segment_begin() + static_cast<double>(tick_) * tick_size();
  }
  double tick_size() const {
    const std::size_t s = std::min(segment_, ends_.size() - 1);
    return (ends_[s] - (s == 0 ? t_begin_ : ends_[s - 1])) / static_cast<double>(ticks_per_segment);
  }

  // The largest bin whose step fits dt_wanted and starts at tick `at`.
  int bin_for(double dt_wanted, std::int64_t at) const {
    int b = 0;
    if (dt_wanted > 0) {
      const double ratio = dt_wanted / tick_size();
      b = ratio >= 1 ? std::min(max_depth, static_cast<int>(std::floor(std::log2(ratio)))) : 0;
    }
    // The largest bin not above b whose step length divides `at`: what lowering b until 2^b
    // divides `at` gives, without a 64-bit division per bin (they were most of this function's
    // time, and it runs serially between steps for every active particle).
    if (at != 0) b = std::min(b, std::countr_zero(static_cast<std::uint64_t>(at)));
    return b;
  }

  // Where the run stands, for checkpoints: the segment (output interval) and the tick within it.
  std::size_t segment() const { return segment_; }
  const std::vector<double>& segment_ends() const { return ends_; }
  double begin() const { return t_begin_; }
  void restore(std::size_t segment, std::int64_t tick) {
    segment_ = segment;
    tick_ = tick;
  }

  // Move to tick ti of the current segment; true when that ends the segment (an output time),
  // after which ticks count from 0 in the next segment.
  bool advance_to(std::int64_t ti) {
    tick_ = ti;
    if (tick_ >= ticks_per_segment) {
      tick_ = 0;
      ++segment_;
      return true;
    }
    return false;
  }

 private:
  double segment_begin() const { return segment_ == 0 ? t_begin_ : ends_[segment_ - 1]; }
  double t_begin_;
  std::vector<double> ends_;
  std::size_t segment_ = 0;
  std::int64_t tick_ = 0;
};

}  // namespace vpmhd
