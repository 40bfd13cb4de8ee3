#pragma once
// The one place where MHD.scheme maps to a template instance (AthenaK-style dispatch): a new
// scheme is a folder under src/mhd/ plus one line in mhd/schemes.hpp.
#include <memory>
#include <string>

#include "config/params.hpp"
#include "time/simulation.hpp"

namespace vpmhd {
struct InitialConditions;

std::unique_ptr<Simulation> make_engine_1d(const config::Params&, InitialConditions&&, const RunOptions&,
                                           const std::string& scheme);
std::unique_ptr<Simulation> make_engine_2d(const config::Params&, InitialConditions&&, const RunOptions&,
                                           const std::string& scheme);
std::unique_ptr<Simulation> make_engine_3d(const config::Params&, InitialConditions&&, const RunOptions&,
                                           const std::string& scheme);

}  // namespace vpmhd
