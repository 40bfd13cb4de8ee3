#pragma once
// MHD.scheme: none — pure hydrodynamics. Carries no magnetic field and pays nothing for MHD:
// the pair loops compile without any magnetic code for this scheme.
#include <vector>

#include "hydro/config.hpp"
#include "tasks/graph.hpp"

namespace vpmhd::mhd {

struct None {
  static constexpr const char* name = "none";
  static constexpr bool has_B = false;
  static constexpr int n_cons = 5;  // mass, momentum, energy
  template <int Dim> static constexpr int n_extra() { return 0; }
  template <int Dim> static constexpr int n_aux() { return 0; }
  static std::vector<tasks::TaskGraph::ExtraPass> extra_passes(const PhysicsConfig&) { return {}; }
};

}  // namespace vpmhd::mhd
