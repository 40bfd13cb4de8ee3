#pragma once
// Smoothing kernels W(r, H) with compact support H (the GADGET/GIZMO convention: H is the
// support radius, the "h" of the paper's Eq. 13). Cubic spline (Monaghan & Lattanzio 1985),
// Wendland C2 and C4 (Wendland 1995; Dehnen & Aly 2012 normalisations).
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace vpmhd {

enum class KernelType { CubicSpline, WendlandC2, WendlandC4 };

inline KernelType kernel_from_string(const std::string& s) {
  if (s == "cubic_spline") return KernelType::CubicSpline;
  if (s == "wendland_c2") return KernelType::WendlandC2;
  if (s == "wendland_c4") return KernelType::WendlandC4;
  throw std::invalid_argument("Kernel.type=" + s + ": allowed values: cubic_spline, wendland_c2, wendland_c4");
}

// V^(1/Dim), a particle's linear size from its volume, by sqrt or cbrt: std::pow's general
// path took 1.3 % of a cg run's samples where these take a few cycles.
template <int Dim>
inline double dim_root(double v) {
  if constexpr (Dim == 1)
    return v;
  else if constexpr (Dim == 2)
    return std::sqrt(v);
  else
    return std::cbrt(v);
}

// C_nu of Eq. 13: the volume of the unit ball. The paper writes C_1 = 1; we use 2 (as GIZMO does)
// so that N_NGB counts neighbours inside the support in every dimension alike.
template <int Dim>
constexpr double unit_ball_volume() {
  if constexpr (Dim == 1)
    return 2.0;
  else if constexpr (Dim == 2)
    return std::numbers::pi;
  else
    return 4.0 * std::numbers::pi / 3.0;
}

template <int Dim>
constexpr double default_neighbours() {
  if constexpr (Dim == 1)
    return 5.0;
  else if constexpr (Dim == 2)
    return 20.0;
  else
    return 32.0;
}

template <int Dim>
struct Kernel {
  KernelType type = KernelType::CubicSpline;
  double sigma = 0;  // normalisation of w(q) for support 1

  explicit Kernel(KernelType t = KernelType::CubicSpline) : type(t) {
    constexpr double pi = std::numbers::pi;
    switch (t) {
      case KernelType::CubicSpline: sigma = Dim == 1 ? 4.0 / 3.0 : Dim == 2 ? 40.0 / (7.0 * pi) : 8.0 / pi; break;
      case KernelType::WendlandC2: sigma = Dim == 1 ? 5.0 / 4.0 : Dim == 2 ? 7.0 / pi : 21.0 / (2.0 * pi); break;
      case KernelType::WendlandC4: sigma = Dim == 1 ? 3.0 / 2.0 : Dim == 2 ? 9.0 / pi : 495.0 / (32.0 * pi); break;
    }
  }

  // w(q) and dw/dq on q in [0,1]; zero outside. Forced inline: GCC otherwise calls it from the
  // pair loops, and W and eval are called per pair side.
  [[gnu::always_inline]] inline void shape(double q, double& w, double& dw) const {
    if (q >= 1.0) {
      w = 0;
      dw = 0;
      return;
    }
    switch (type) {
      case KernelType::CubicSpline: {
        // Both pieces, then a select: neighbours fall on either side of q = 1/2 at random, and a
        // mispredicted branch costs more than the other piece.
        const double t = 1.0 - q;
        const double w_in = 1.0 - 6.0 * q * q + 6.0 * q * q * q, dw_in = -12.0 * q + 18.0 * q * q;
        const double w_out = 2.0 * t * t * t, dw_out = -6.0 * t * t;
        const bool inner = q < 0.5;
        w = inner ? w_in : w_out;
        dw = inner ? dw_in : dw_out;
        return;
      }
      case KernelType::WendlandC2:
        if constexpr (Dim == 1) {
          const double t = 1.0 - q;
          w = t * t * t * (1.0 + 3.0 * q);
          dw = -12.0 * q * t * t;
        } else {
          const double t = 1.0 - q, t3 = t * t * t;
          w = t3 * t * (1.0 + 4.0 * q);
          dw = -20.0 * q * t3;
        }
        return;
      case KernelType::WendlandC4:
        if constexpr (Dim == 1) {
          const double t = 1.0 - q, t4 = t * t * t * t;
          w = t4 * t * (1.0 + 5.0 * q + 8.0 * q * q);
          dw = -14.0 * q * t4 * (1.0 + 4.0 * q);
        } else {
          const double t = 1.0 - q, t5 = t * t * t * t * t;
          w = t5 * t * (1.0 + 6.0 * q + 35.0 / 3.0 * q * q);
          dw = -56.0 / 3.0 * q * t5 * (1.0 + 5.0 * q);
        }
        return;
    }
    w = 0;
    dw = 0;
  }

  // 1/H^Dim from 1/H: the support is inverted once per evaluation (divisions are the pair loops'
  // bottleneck, docs/performance.md "Roofline").
  static inline double inv_pow_of_inverse(double hi) {
    if constexpr (Dim == 1)
      return hi;
    else if constexpr (Dim == 2)
      return hi * hi;
    else
      return hi * hi * hi;
  }

  [[gnu::always_inline]] inline double W(double r, double H) const { return W_of_inverse(r, 1.0 / H); }
  // W(r, H) from hi = 1 / H, for a loop that keeps one support.
  [[gnu::always_inline]] inline double W_of_inverse(double r, double hi) const {
    double w, dw;
    shape(r * hi, w, dw);
    return sigma * inv_pow_of_inverse(hi) * w;
  }
  // W, dW/dr and dW/dH in one evaluation (the density pass needs all three).
  inline void eval(double r, double H, double& Wv, double& dWdr, double& dWdH) const {
    const double hi = 1.0 / H;
    const double q = r * hi;
    double w, dw;
    shape(q, w, dw);
    const double norm = sigma * inv_pow_of_inverse(hi);
    Wv = norm * w;
    dWdr = norm * dw * hi;
    dWdH = -norm * hi * (Dim * w + q * dw);
  }
};

}  // namespace vpmhd
