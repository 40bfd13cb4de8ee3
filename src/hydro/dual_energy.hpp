#pragma once
// The dual-energy switch (Ryu et al. 1993, ApJ 414, 1, Sec. 2.3; Bryan et al. 1995, Comput.
// Phys. Commun. 89, 149, Eq. 6-7; the entropy switch of GIZMO and SWIFT). The thermal energy
// u_E = (E - E_kin - E_mag) / m is a small difference of large numbers where the gas is cold
// next to fast flow or a strong field, and there the truncation errors of E, E_kin and E_mag —
// for vp, a B rebuilt from A and smoothed every step, whose energy E was never told about —
// decide its sign (docs/vp.md, "Positivity"). Where u_E falls below a fraction eta of the
// kinetic plus magnetic energy, u comes instead from the entropy function s = P / rho^gamma,
// which a particle carries unchanged between kicks (the flow there is adiabatic: a shock would
// have raised u_E above the threshold); everywhere else s follows u_E, shocks included.
#include <algorithm>
#include <cmath>

#include "hydro/config.hpp"

namespace vpmhd {

inline double entropy_of(double u, double rho, const PhysicsConfig& cfg) {
  return (cfg.gamma - 1.0) * u / std::pow(rho, cfg.gamma - 1.0);
}

inline double thermal_of_entropy(double s, double rho, const PhysicsConfig& cfg) {
  return s * std::pow(rho, cfg.gamma - 1.0) / (cfg.gamma - 1.0);
}

// Whether u_E is too small a part of the specific energy to be trusted.
inline bool use_entropy(double uE, double e_nonthermal, const PhysicsConfig& cfg) {
  return cfg.dual_energy > 0 && uE < cfg.dual_energy * e_nonthermal;
}

// The specific thermal energy of a state: u_E, or the entropy's where u_E cannot be trusted,
// never below Hydro.u_floor.
inline double thermal_energy(double uE, double e_nonthermal, double s, double rho, const PhysicsConfig& cfg) {
  const double u = use_entropy(uE, e_nonthermal, cfg) ? thermal_of_entropy(s, rho, cfg) : uE;
  return std::max(u, cfg.u_floor);
}

}  // namespace vpmhd
