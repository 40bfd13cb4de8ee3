#pragma once
// The axisymmetric shearing box (Hawley, Gammie & Balbus 1995, ApJ 440, 742; the paper's
// Sec. 4.4): a local patch of a disc rotating at Omega, the code's x radial (from the box centre),
// y vertical and z azimuthal, with the background shear v_z = -q Omega x. Three things make it:
//  - the Coriolis and tidal accelerations of the paper's D(rho v)/Dt = -2 Omega z^ x rho v +
//    2 rho q Omega^2 x x^ (its z^ is our y^, its y our z): a_x = 2 Omega (v_z + q Omega x),
//    a_z = -2 Omega v_x, and their work 2 q Omega^2 x v_x (the Coriolis force does none);
//  - images across x see the azimuthal velocity jump by -q Omega L_x per +L_x of offset (Image.dv);
//  - a particle wrapped across x is boosted by the same jump (its conserved state, the exchanges
//    it has banked and its rate are all re-expressed in the new frame, a linear map).
// With the paper's gauge for A (docs/shearing_box.md) the in-plane potentials also change sign
// across x (its A1(x) = -A1(x + L_x)); with the periodic gauge A needs nothing at the boundary.
// Other scenes never construct an image that transforms and never call these functions.
#include <cstddef>
#include <cmath>

#include "boundary/image.hpp"
#include "core/particles.hpp"

namespace vpmhd {

enum class ShearGauge { periodic, paper };

struct ShearingBox {
  bool on = false;
  double q = 1.5, omega = 1.0;
  double Lx = 1.0;    // radial side; x is measured from the box centre
  double x_lo = 0.0;  // the radial lower edge in particle coordinates (Box::lo)
  ShearGauge gauge = ShearGauge::periodic;

  double x_of(double x_box) const { return x_box - (x_lo + 0.5 * Lx); }
  double shear_rate() const { return q * omega; }
};

// The image of a neighbour cell shifted by dx: the shear's velocity jump, and the paper gauge's
// sign change of the in-plane potentials. Only a radial offset transforms.
inline void shear_image(const ShearingBox& sb, Image& img) {
  if (!sb.on || img.dx[0] == 0) return;
  img.dv[2] = -sb.shear_rate() * img.dx[0];
  if (sb.gauge == ShearGauge::paper) img.sA = {-1, -1, 1};
  img.transforms = true;
}

// A Galilean boost by dv of a block of conserved quantities (mass, momentum, energy; the rest
// are frame-independent): linear, so a state, its pending exchanges and its rate map alike.
inline void boost_conserved(double* u, const double* dv) {
  const double dv2 = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2];
  double pdv = 0;
  for (int d = 0; d < 3; ++d) pdv += u[C_MOMX + d] * dv[d];
  u[C_ENERGY] += pdv + 0.5 * dv2 * u[C_MASS];
  for (int d = 0; d < 3; ++d) u[C_MOMX + d] += u[C_MASS] * dv[d];
}

// The Coriolis and tidal sources at the evaluated state, over dt (dt = 1 gives the rate), added to
// du as the fluxes are, so the KDK halves of Eq. 23 apply them with the exchanges.
inline void shear_source(const ShearingBox& sb, const Particles& p, std::size_t i, double dt, double* du) {
  const double* w = &p.prim[i * p.n_prim];
  const double m = w[W_RHO] * p.volume[i];
  const double x = sb.x_of(p.x[0][i]), O = sb.omega;
  du[C_MOMX] += dt * m * 2 * O * (w[W_VZ] + sb.shear_rate() * x);
  du[C_MOMZ] -= dt * m * 2 * O * w[W_VX];
  du[C_ENERGY] += dt * m * 2 * sb.shear_rate() * O * x * w[W_VX];
}

// Wrap a particle's radial position into the box; a crossing re-expresses its state in the
// frame of the side it enters, and, in the paper's gauge, flips the in-plane potentials.
inline void shear_wrap(const ShearingBox& sb, Particles& p, std::size_t i) {
  const double x0 = p.x[0][i];
  wrap_position(p.x[0][i], sb.Lx, sb.x_lo);
  const double shift = p.x[0][i] - x0;
  if (shift == 0) return;
  const double dv[3] = {0, 0, -sb.shear_rate() * shift};
  const int nc = p.n_cons;
  boost_conserved(&p.cons[i * nc], dv);
  boost_conserved(&p.dcons[i * nc], dv);
  boost_conserved(&p.rate[i * nc], dv);
  boost_conserved(&p.pending[i * nc], dv);
  p.v[2][i] += dv[2];
  p.prim[i * p.n_prim + W_VZ] += dv[2];
  if (sb.gauge == ShearGauge::paper && p.n_extra == 3)
    for (int k = 0; k < 2; ++k) p.extra[i * p.n_extra + k] = -p.extra[i * p.n_extra + k];
}

// A neighbour as the particle on the other side of a transforming image sees it: primitives with
// the velocity jump, potentials (and their gradients) with the image's signs and jumps. `dir` is
// +1 for j seen from i, -1 for i seen from j.
struct SeenNeighbour {
  static constexpr int max_extra = 4;
  double q[N_PRIM_MAX] = {};
  double e[max_extra] = {};
  double g[(N_PRIM_MAX + max_extra) * 3] = {};

  SeenNeighbour(const Particles& p, int k, const Image& img, double dir) {
    const int np = p.n_prim, ne = p.n_extra, ng = p.n_grad;
    for (int f = 0; f < np; ++f) q[f] = p.prim[k * np + f];
    for (int d = 0; d < 3; ++d) q[W_VX + d] += dir * img.dv[d];
    for (int f = 0; f < ne; ++f) e[f] = img.sA[f] * p.extra[k * ne + f] + dir * img.dA[f];
    for (int f = 0; f < ng; ++f) {
      const double s = f < np ? 1.0 : img.sA[f - np];
      for (int d = 0; d < 3; ++d) g[3 * f + d] = s * p.grad[(k * ng + f) * 3 + d];
    }
  }
};

}  // namespace vpmhd
