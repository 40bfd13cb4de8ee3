#pragma once
// Two doubles as one value (GCC's and Clang's vector extension): the packed SSE2 arithmetic that
// every x86-64 core has, without -march flags. Each operation is the IEEE operation of the scalar
// code on each lane, so a computation written on packs gives the scalar bits lane by lane.
#include <cmath>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace vpmhd::simd {

using D = double __attribute__((vector_size(16)));
using M = decltype(D{} < D{});  // a lane mask: all bits set where true
constexpr int width = 2;

inline D splat(double x) { return D{x, x}; }
inline D load(const double* a) {
  D v;
  std::memcpy(&v, a, sizeof v);
  return v;
}
inline void store(double* a, D v) { std::memcpy(a, &v, sizeof v); }
inline D sel(M m, D a, D b) { return m ? a : b; }
// std::min and std::max exactly: the first argument where the lanes compare equal.
inline D min(D a, D b) { return b < a ? b : a; }
inline D max(D a, D b) { return a < b ? b : a; }
inline D sqrt(D x) {
#if defined(__SSE2__)
  return _mm_sqrt_pd(x);
#else
  return D{std::sqrt(x[0]), std::sqrt(x[1])};
#endif
}
inline D abs(D x) {
#if defined(__SSE2__)
  return _mm_andnot_pd(splat(-0.0), x);
#else
  return D{std::fabs(x[0]), std::fabs(x[1])};
#endif
}
inline bool lane(M m, int k) { return m[k] != 0; }
inline M mask(bool a, bool b) { return M{a ? -1 : 0, b ? -1 : 0}; }

}  // namespace vpmhd::simd
