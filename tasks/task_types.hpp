#pragma once
// Task types of a step, SWIFT-style (Schaller et al. 2016): each has a name and declares the
// particle fields it reads and writes, so the graph's dependencies can be checked against them.
#include <array>
#include <string_view>

namespace vpmhd::tasks {

enum class TaskType : int {
  drift, density_self, density_pair, ghost, gradient_self, gradient_pair, gradient_ghost,
  vp_smooth_self, vp_smooth_pair, smooth_ghost, cg_self, cg_pair, cg_ghost, flux_self, flux_pair, end_flux, kick, timestep,
  count
};

struct TaskTypeInfo {
  std::string_view name;
  std::string_view reads;
  std::string_view writes;
};

inline constexpr std::array<TaskTypeInfo, static_cast<int>(TaskType::count)> task_type_info{{
    {"drift", "cons dcons v", "cons v x omega(zeroed) cell-bounds"},
    {"density_self", "x h", "omega domega_dh"},
    {"density_pair", "x h", "omega domega_dh"},
    {"ghost", "x h omega cons dcons", "h volume prim grad-accumulators(zeroed) cell-hmax"},
    {"gradient_self", "x h omega prim extra", "T(E) grad gmin gmax rmax"},
    {"gradient_pair", "x h omega prim extra", "T(E) grad gmin gmax rmax"},
    {"gradient_ghost", "T(E) grad gmin gmax rmax", "T grad cond flags B_d dcons(zeroed)"},
    {"vp_smooth_self", "x h volume B_d", "prim(B)"},
    {"vp_smooth_pair", "x h volume B_d", "prim(B)"},
    {"smooth_ghost", "prim(B)", "prim(B)"},
    {"cg_self", "x h volume T prim grad", "aux(div, M)"},
    {"cg_pair", "x h volume T prim grad", "aux(div, M)"},
    {"cg_ghost", "aux grad", "grad(B)"},
    {"flux_self", "x h volume T prim grad", "dcons vsig divB gradpsi"},
    {"flux_pair", "x h volume T prim grad", "dcons vsig divB gradpsi"},
    {"end_flux", "dcons divB gradpsi prim", "dcons"},
    {"kick", "cons dcons", "cons v"},
    {"timestep", "volume vsig ch", "bin dt"},
}};

inline constexpr std::string_view name(TaskType t) { return task_type_info[static_cast<int>(t)].name; }

}  // namespace vpmhd::tasks
