#pragma once
// An exact sum of doubles: every term is added without rounding into a fixed-point accumulator
// that spans the whole double range (Kulisch's long accumulator), and only the final value is
// rounded. The result does not depend on the order of the terms nor on how they are split between
// ranks, which is what lets the end-of-step record be one element-wise MPI reduction and still
// the same bits on any rank count (src/time/end_of_step.hpp). Plain data: it travels as bytes.
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>

namespace vpmhd {

class ExactSum {
 public:
  // 32 value bits per 64-bit limb: the spare bits absorb up to 2^31 unnormalised additions.
  static constexpr int limbs = 70;  // bits 2^-1126 (below the least subnormal's unit) to 2^1114

  void add(double x) {
    if (x == 0) return;
    if (!std::isfinite(x)) {
      special_ += x;  // an infinity or NaN dominates the sum, as it would a rounded one
      return;
    }
    int e = 0;
    const double m = std::frexp(x, &e);
    const auto M = static_cast<std::int64_t>(std::ldexp(m, 53));  // exact: |M| < 2^53
    const int b = e - 53 + bias;                                   // x = M 2^(b - bias), b >= 0
    const int k = b >> 5;
    const auto w = static_cast<unsigned __int128>(M < 0 ? -M : M) << (b & 31);  // < 2^84
    const std::int64_t s = M < 0 ? -1 : 1;
    limb_[k] += s * static_cast<std::int64_t>(static_cast<std::uint32_t>(w));
    limb_[k + 1] += s * static_cast<std::int64_t>(static_cast<std::uint32_t>(w >> 32));
    limb_[k + 2] += s * static_cast<std::int64_t>(w >> 64);
    if (++pending_ == (1 << 30)) normalise();
  }

  void add(const ExactSum& o) { merge(o); }

  // The exact sum of two accumulators (the reduction's combine).
  void merge(const ExactSum& o) {
    ExactSum a = o;
    a.normalise();
    normalise();
    for (int k = 0; k < limbs; ++k) limb_[k] += a.limb_[k];
    special_ += a.special_;
    pending_ = 1;
  }

  // The sum rounded to the nearest double (ties to even) — a function of the exact sum only.
  double value() const {
    if (special_ != 0) return special_;  // true for NaN too
    ExactSum a = *this;
    a.normalise();
    bool neg = a.limb_[limbs - 1] < 0;
    if (neg) {
      for (auto& l : a.limb_) l = -l;
      a.normalise();
    }
    int t = limbs - 1;
    while (t >= 0 && a.limb_[t] == 0) --t;
    if (t < 0) return 0.0;
    // The top four limbs hold at least 97 significant bits; any lower bit set only decides ties,
    // so it is folded into the lowest bit (a sticky bit) before the one rounding.
    unsigned __int128 top = 0;
    for (int k = t; k > t - 4; --k) top = (top << 32) | static_cast<std::uint32_t>(k >= 0 ? a.limb_[k] : 0);
    for (int k = t - 4; k >= 0; --k)
      if (a.limb_[k] != 0) {
        top |= 1;
        break;
      }
    const double v = std::ldexp(static_cast<double>(top), 32 * (t - 3) - bias);
    return neg ? -v : v;
  }

 private:
  static constexpr int bias = 1126;  // 1074 (least subnormal exponent) + 52 (mantissa bits)

  // Carries moved up so that every limb but the top one lies in [0, 2^32).
  void normalise() {
    for (int k = 0; k < limbs - 1; ++k) {
      const std::int64_t c = limb_[k] >> 32;  // floor division: arithmetic shift
      limb_[k] -= c * (std::int64_t{1} << 32);
      limb_[k + 1] += c;
    }
    pending_ = 0;
  }

  std::array<std::int64_t, limbs> limb_{};
  double special_ = 0;
  std::int64_t pending_ = 0;
};

static_assert(std::is_trivially_copyable_v<ExactSum>, "an accumulator travels as bytes");

}  // namespace vpmhd
