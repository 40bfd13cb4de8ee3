#pragma once
// Sums whose value does not depend on the order of their terms (Runtime.order_independent_sums).
// A pair loop adds a particle's terms in an order set by the cells, the tasks and the particle
// order, and rounding makes a floating-point sum depend on that order. For a mirror-symmetric
// scene that is enough to break the symmetry: a particle and its mirror image take their sums in
// different orders. With compensation each addition keeps its rounding error (Knuth's TwoSum,
// TAOCP vol. 2, Sec. 4.2.2, Theorem B) in a second accumulator, so that sum + compensation holds
// the exact sum to about 2^-100 of the terms' magnitude, and the one rounding at the fold gives
// the same double for any order, unless the exact sum falls that close to a rounding boundary.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace vpmhd {

// How a pass adds term t to element k of a summed array s (comp: the array's compensation).
// A pass is written once, generic in the adder, and `with_sums` picks the adder once per pair:
// the plain instance is the plain += and touches no compensation.
struct PlainSum {
  template <class Comp>
  [[gnu::always_inline]] void operator()(double& s, Comp&, std::size_t, double t) const {
    s += t;
  }
};
struct CompensatedSum {
  template <class Comp>
  [[gnu::always_inline]] void operator()(double& s, Comp& comp, std::size_t k, double t) const {
    const double x = s + t;
    const double z = x - s;
    comp[k] += (s - (x - z)) + (t - z);
    s = x;
  }
};

template <class F>
[[gnu::always_inline]] inline void with_sums(bool compensated, F&& f) {
  if (compensated)
    f(CompensatedSum{});
  else
    f(PlainSum{});
}

// Rounds a compensated sum into s once all its terms are in.
inline void fold_sum(double& s, double& c) {
  s += c;
  c = 0;
}

// fold_sum over elements [first, first + n) of a summed array; nothing where the run keeps plain
// sums (comp is empty).
inline void fold_sums(std::vector<double>& sum, std::vector<double>& comp, std::size_t first, std::size_t n) {
  if (comp.empty()) return;
  for (std::size_t k = first; k < first + n; ++k) fold_sum(sum[k], comp[k]);
}

// Zeroes elements [first, first + n) of a summed array and of its compensation, if it has one.
inline void clear_sums(std::vector<double>& sum, std::vector<double>& comp, std::size_t first, std::size_t n) {
  std::fill(sum.begin() + first, sum.begin() + first + n, 0.0);
  if (!comp.empty()) std::fill(comp.begin() + first, comp.begin() + first + n, 0.0);
}

}  // namespace vpmhd
