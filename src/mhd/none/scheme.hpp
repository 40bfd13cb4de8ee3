#pragma once
// MHD.scheme: none — pure hydrodynamics. Carries no magnetic field and pays nothing for MHD:
// the pair loops compile without any magnetic code for this scheme.
namespace vpmhd::mhd {

struct None {
  static constexpr const char* name = "none";
  static constexpr bool has_B = false;
  static constexpr bool smoothing = false;
  template <int Dim> static constexpr int n_extra() { return 0; }
};

}  // namespace vpmhd::mhd
