#pragma once
// Tasks are a shape (what a node of the graph does to its cells) combined with a pass (which
// neighbour loop it belongs to), SWIFT-style (Schaller et al. 2016). Passes are declared by whoever
// owns them — the meshless passes by src/hydro, scheme passes by their scheme folder — and each
// says which particle fields its pair loop and its ghost read and write, so the graph's
// dependencies can be checked against them.
#include <cstdint>
#include <string>
#include <string_view>

namespace vpmhd::tasks {

// send and recv carry a cell's state after a ghost to and from the ranks that hold it as a
// foreign cell (src/parallel/step_exchange.hpp).
enum class Shape : std::uint8_t { drift, self, pair, ghost, end_flux, kick, timestep, send, recv, count };

struct Pass {
  int id;                                      // unique per pass; hydro's below 100, a scheme's from 100
  std::string_view name;                       // its self/pair tasks are NAME_self, NAME_pair
  std::string_view ghost;                      // the ghost that finishes it ("" when end_flux does)
  std::string_view reads, writes;              // of the self/pair tasks
  std::string_view ghost_reads, ghost_writes;  // of the ghost
};

// What a task is: its shape, and for self, pair and ghost tasks the pass (static storage).
struct TaskType {
  Shape shape = Shape::drift;
  const Pass* pass = nullptr;
  bool operator==(const TaskType& o) const { return shape == o.shape && pass == o.pass; }
};

struct ShapeInfo {
  std::string_view name, reads, writes;
};
inline constexpr ShapeInfo shape_info[] = {
    {"drift", "cons dcons v", "cons v x omega(zeroed) cell-bounds"},
    {"self", "", ""},
    {"pair", "", ""},
    {"ghost", "", ""},
    {"end_flux", "dcons divB gradpsi prim", "dcons"},
    {"kick", "cons dcons", "cons v"},
    {"timestep", "volume vsig ch", "bin dt"},
    {"send", "every field but x", ""},
    {"recv", "", "every field but x, tree hmax"},
};

// The name in task dumps: density_self, gradient_ghost, vp_smooth_pair, kick, ...
inline std::string name(const TaskType& t) {
  switch (t.shape) {
    case Shape::self: return std::string(t.pass->name) + "_self";
    case Shape::pair: return std::string(t.pass->name) + "_pair";
    case Shape::ghost: return std::string(t.pass->ghost);
    default: return std::string(shape_info[static_cast<int>(t.shape)].name);
  }
}
inline std::string_view reads(const TaskType& t) {
  if (t.shape == Shape::ghost) return t.pass->ghost_reads;
  if (t.shape == Shape::self || t.shape == Shape::pair) return t.pass->reads;
  return shape_info[static_cast<int>(t.shape)].reads;
}
inline std::string_view writes(const TaskType& t) {
  if (t.shape == Shape::ghost) return t.pass->ghost_writes;
  if (t.shape == Shape::self || t.shape == Shape::pair) return t.pass->writes;
  return shape_info[static_cast<int>(t.shape)].writes;
}

// The meshless method's own passes (src/hydro/passes.hpp runs them).
namespace pass {
inline constexpr Pass density{0,
                              "density",
                              "ghost",
                              "x h",
                              "omega domega_dh",
                              "x h omega cons dcons",
                              "h volume prim grad-accumulators(zeroed) cell-hmax"};
inline constexpr Pass gradient{1,
                               "gradient",
                               "gradient_ghost",
                               "x h omega prim extra",
                               "T(E) grad gmin gmax rmax",
                               "T(E) grad gmin gmax rmax",
                               "T grad cond flags B_d dcons(zeroed)"};
inline constexpr Pass flux{2, "flux", "", "x h volume T prim grad", "dcons vsig divB gradpsi", "", ""};
}  // namespace pass

}  // namespace vpmhd::tasks
