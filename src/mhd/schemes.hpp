#pragma once
// The MHD schemes compiled into vpmhd. Each lives in its own folder with the same small
// interface (per-particle state, face hooks, ghost/finish hooks, I/O fields).
#include "mhd/cg/scheme.hpp"
#include "mhd/direct/scheme.hpp"
#include "mhd/ep/scheme.hpp"
#include "mhd/none/scheme.hpp"
#include "mhd/vp/scheme.hpp"

namespace vpmhd::mhd {
template <class... S> struct SchemeList {};
using AllSchemes = SchemeList<None, Direct, CG, VP, EP>;
}  // namespace vpmhd::mhd
