// The magnetorotational instability in the axisymmetric shearing box of the paper's Sec. 4.4
// (after Hopkins & Raives 2016, Sec. 4.4): the paper's x-z plane is the code's x-y, its azimuth
// y the code's z. rho = P = 1, v = (dv, -q Omega x, dv) in the paper's axes with |dv| <=
// Scene.perturbation from the seeded generator, gamma 5/3, Omega = 1, q = 3/2, the box
// [-0.5, 0.5]^2 (shifted here to [0, 1)^2, x measured from its centre).
//  - mri_2d: B = (0, 0, B0 sin 2 pi x) in the paper's axes, i.e. B_y = B0 sin(2 pi x) here, with
//    the potential A_z = B0 cos(2 pi x) / (2 pi) (the paper's A2 = -B0 cos(2 pi x)/(2 pi) in its
//    left-handed relabelling);
//  - mri_2d_netflux: a uniform vertical field B0, kept apart as the mean field for vp; with
//    Scene.eps_p > 0 the growing m = 4 channel eigenmode of ideal MRI (k_x = 0) is added, with
//    that radial velocity amplitude, so its growth can be measured from t = 0.
// B0 = sqrt(15) / (8 pi m), m = 4, makes the m = 4 vertical mode the fastest growing one of ideal
// MRI, at q Omega / 2.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "config/params.hpp"
#include "scenes/mri.hpp"

namespace vpmhd {

ShearingBox scene_shearing_box(const config::Params& prm) {
  const std::string name = prm.get_string("Scene.name");
  if (name != "mri_2d" && name != "mri_2d_netflux") return {};
  const long dim = prm.get_int("Scene.dimension");
  if (dim != 0 && dim != 2)
    throw config::ParamError("Scene.dimension=" + std::to_string(dim) + ": the shearing box scenes are 2D");
  if (prm.get_string("MHD.scheme") == "ep")
    throw config::ParamError("MHD.scheme=ep: the Euler potentials are not available in the shearing box");
  for (const char* key : {"MHD.vp_resistivity", "MHD.resistivity"})
    if (prm.get_double(key) > 0)
      throw config::ParamError(std::string(key) + ": not available in the shearing box (0 turns it off)");
  ShearingBox sb;
  sb.on = true;
  sb.q = 1.5;
  sb.omega = 1.0;
  sb.gauge = prm.get_string("ShearingBox.gauge") == "paper" ? ShearGauge::paper : ShearGauge::periodic;
  return sb;
}

namespace {

// The growing ideal-MRI channel mode of vertical wavenumber k in a uniform vertical field B0
// (incompressible, k_x = 0): s^4 + s^2 (kappa^2 + 2 w^2) + w^2 (w^2 - 2 q Omega^2) = 0 with
// w = k B0, and the velocity, field and potential of the mode of radial velocity eps cos(k y).
struct ChannelMode {
  double s = 0, vz = 0, bx = 0, bz = 0;
  ChannelMode(const ShearingBox& sb, double k, double B0) {
    const double O = sb.omega, w2 = k * B0 * k * B0, kap2 = 2 * (2 - sb.q) * O * O;
    const double b = kap2 + 2 * w2, c = w2 * (w2 - 2 * sb.q * O * O);
    s = std::sqrt(std::max(0.0, (-b + std::sqrt(b * b - 4 * c)) / 2));
    if (!(s > 0)) return;
    const double w = k * B0;
    vz = (s + w2 / s) / (2 * O);
    bx = -w / s;
    bz = -w / s * (vz - sb.shear_rate() / s);
  }
};

}  // namespace

double mri_growth_rate(const ShearingBox& sb, double k, double B0) { return ChannelMode(sb, k, B0).s; }

double mri_b0(int m) { return std::sqrt(15.0) / (8.0 * std::numbers::pi * m); }

InitialConditions mri_2d(const config::Params& prm, bool netflux) {
  InitialConditions ic;
  ic.box.dim = 2;
  const int n = static_cast<int>(prm.get_int("Scene.resolution"));
  const int layers = static_cast<int>(prm.get_int("Scene.slab_layers")), nx = layers > 0 ? layers : n;
  ic.box.L = {static_cast<double>(nx) / n, 1, 1};
  ic.box.shear = scene_shearing_box(prm);
  ic.box.shear.Lx = ic.box.L[0];
  const ShearingBox& sb = ic.box.shear;
  const double B0 = prm.get_double("Scene.B0"), dvmax = prm.get_double("Scene.perturbation");
  const auto bulk = prm.get_double_list("Scene.velocity");
  std::mt19937_64 rng(static_cast<std::uint64_t>(prm.get_int("Scene.seed")));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double m = 1.0 / (static_cast<double>(n) * n), k = 2 * std::numbers::pi / ic.box.L[0];
  const double eps = netflux ? prm.get_double("Scene.eps_p") : 0.0, kz = 2 * std::numbers::pi * 4 / ic.box.L[1];
  const ChannelMode mode(sb, kz, B0);
  if (eps > 0 && !(mode.s > 0))
    throw config::ParamError("Scene.eps_p=" + std::to_string(eps) + ": Scene.B0=" + std::to_string(B0) +
                             " has no growing m = 4 channel mode to seed");
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::array<double, 3> pos{(i + 0.5) / n, (j + 0.5) / n, 0};
      const double x = sb.x_of(pos[0]);
      std::array<double, 3> v{0, 0, -sb.shear_rate() * x};
      for (int d = 0; d < 3 && d < static_cast<int>(bulk.size()); ++d) v[d] += bulk[d];
      v[0] += dvmax * u(rng);
      v[1] += dvmax * u(rng);
      std::array<double, 3> B{0, netflux ? B0 : B0 * std::sin(k * x), 0};
      std::array<double, 3> A{0, 0, netflux ? 0.0 : B0 * std::cos(k * x) / k};
      if (eps > 0) {
        // b_x = eps bx sin(k y) = d_y A_z and b_z = eps bz sin(k y) = -d_y A_x
        const double c = std::cos(kz * pos[1]), sn = std::sin(kz * pos[1]);
        v[0] += eps * c;
        v[2] += eps * mode.vz * c;
        B[0] += eps * mode.bx * sn;
        B[2] += eps * mode.bz * sn;
        A[2] -= eps * mode.bx * c / kz;
        A[0] += eps * mode.bz * c / kz;
      }
      ic.add(pos, m, 1.0, 1.0, v, B, A);
    }
  if (netflux) ic.B0 = {0, B0, 0};
  return ic;
}

}  // namespace vpmhd
