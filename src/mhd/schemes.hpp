#pragma once
// The MHD schemes compiled into vpmhd. Each lives in its own folder and implements the interface
// of mhd/scheme.hpp; adding one is a folder plus one entry in AllSchemes.
#include <stdexcept>
#include <string>

#include "mhd/cg/scheme.hpp"
#include "mhd/direct/scheme.hpp"
#include "mhd/ep/scheme.hpp"
#include "mhd/none/scheme.hpp"
#include "mhd/scheme.hpp"
#include "mhd/vp/scheme.hpp"

namespace vpmhd::mhd {
template <class... S>
struct SchemeList {};
using AllSchemes = SchemeList<None, Direct, CG, VP, EP>;

// What "the scheme's own" resolves to for the keys that leave the choice to the scheme.
struct SchemeDefaults {
  double dedner_cr;
  double field_reach_max;
};
template <class... S>
SchemeDefaults defaults_of(SchemeList<S...>, const std::string& name) {
  SchemeDefaults d{};
  const bool found = ((name == S::name ? (d = SchemeDefaults{S::dedner_cr, S::field_reach_max}, true) : false) || ...);
  if (!found) throw std::invalid_argument("MHD.scheme=" + name + ": not a scheme of this build");
  return d;
}

static_assert(MhdScheme<None, 1> && MhdScheme<None, 2> && MhdScheme<None, 3>);
static_assert(MhdScheme<Direct, 2> && MhdScheme<CG, 2> && MhdScheme<VP, 3> && MhdScheme<EP, 2>);
}  // namespace vpmhd::mhd
