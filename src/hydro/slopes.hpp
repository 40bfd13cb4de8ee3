#pragma once
// The two steps that turn a particle's Eq. 9 moments into the slopes its faces reconstruct with:
// the gradient T * moments (T = E^-1), and the per-particle slope limiter of Hopkins (2015,
// MNRAS 450, 53, Sec. 2.4) that keeps the reconstruction at half the neighbour reach within the
// neighbours' extrema. The gradient pass and vp's same-step slopes both use them.
#include <algorithm>
#include <cmath>

#include "core/particles.hpp"
#include "hydro/config.hpp"

namespace vpmhd {

// g <- T g (Dim x Dim part of a row-major 3x3 T); zero where E could not be inverted.
template <int Dim>
inline void apply_gradient_matrix(const double* T, bool ok, double* g) {
  double out[3] = {0, 0, 0};
  if (ok)
    for (int r = 0; r < Dim; ++r)
      for (int s = 0; s < Dim; ++s) out[r] += T[3 * r + s] * g[s];
  for (int d = 0; d < 3; ++d) g[d] = out[d];
}

// The limiter's reach for primitive f: B has its own (MHD.field_slope_limiter_beta).
inline double limiter_beta(const PhysicsConfig& cfg, int f) {
  return (f >= W_BX && f <= W_BZ) ? cfg.beta_B : cfg.beta;
}

// Scale g so that q + g . dx stays within [lo, hi] (times beta) out to |dx| = reach; beta <= 0
// turns the limiter off.
template <int Dim>
inline void limit_slope(double* g, double q, double lo, double hi, double reach, double beta) {
  if (!(beta > 0)) return;
  double gn = 0;
  for (int d = 0; d < Dim; ++d) gn += g[d] * g[d];
  gn = std::sqrt(gn);
  const double dq = gn * reach;
  if (!(dq > 0)) return;
  const double room = std::min(hi - q, q - lo);
  const double alpha = std::clamp(beta * room / dq, 0.0, 1.0);
  for (int d = 0; d < Dim; ++d) g[d] *= alpha;
}

}  // namespace vpmhd
