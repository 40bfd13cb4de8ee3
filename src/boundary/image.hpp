#pragma once
// Boundaries as images: a neighbour seen across a box face is the particle transformed by the
// cell pair's image {dx, dv, sA, dA} — the position offset, the velocity jump and the sign and
// jump of the vector potential's periodic part. A periodic box needs only dx; the shear-periodic
// box (boundary/shearing_box.hpp) adds the azimuthal velocity jump q Omega L_x and, in the
// paper's gauge, the sign change of the in-plane potentials. Every pass sees neighbours through
// the same image; those of images that do not transform take the plain path, bit for bit.
#include <array>
#include <cmath>

namespace vpmhd {

struct Image {
  std::array<double, 3> dx{0, 0, 0};  // added to the neighbour's position
  std::array<double, 3> dv{0, 0, 0};  // added to the neighbour's velocity (shear-periodic)
  std::array<double, 3> sA{1, 1, 1};  // multiplies the neighbour's vector potential, before dA
  std::array<double, 3> dA{0, 0, 0};  // added to the neighbour's vector potential (shear-periodic)
  bool transforms = false;            // dv, sA or dA differ from the identity
};

// The image of a top cell at grid offset `q` (one step outside [0, n) at most) in a periodic box of
// side L: the wrapped index and the shift that brings its particles next to the origin cell.
inline int periodic_image(int q, int n, double L, double& shift) {
  shift = 0;
  if (q < 0) {
    q += n;
    shift = -L;
  }
  if (q >= n) {
    q -= n;
    shift = L;
  }
  return q;
}

// The one place positions are brought back into [lo, lo + L): after the drift of a rebuild and
// for output. With lo = -L/2 a position and its reflection -x wrap to reflections.
inline void wrap_position(double& x, double L, double lo) {
  x -= L * std::floor((x - lo) / L);
  if (x >= lo + L) x -= L;
  if (x < lo) x += L;
}

}  // namespace vpmhd
