#include "tasks/recipe.hpp"

namespace vpmhd::tasks {

std::unique_ptr<TaskGraph> step_graph(const Cells& cs, const std::vector<const Pass*>& scheme_passes,
                                      const std::vector<char>& active, const std::vector<char>& local,
                                      const std::vector<std::vector<int>>* dests) {
  auto g = std::make_unique<TaskGraph>();
  GraphBuilder b(*g, cs, active, local, dests);
  const std::vector<int> drift = b.per_cell({Shape::drift}, b.needed(), {});
  // A drifted neighbour that is not active has no ghosts: its pass entries stay its drift.
  int slot = 0;
  std::vector<int> entry = b.ghost(pass::density, b.neighbour_pass(pass::density, drift), drift, slot++);
  entry = b.ghost(pass::gradient, b.neighbour_pass(pass::gradient, entry), drift, slot++);
  for (const Pass* x : scheme_passes) entry = b.ghost(*x, b.neighbour_pass(*x, entry), drift, slot++);
  const std::vector<int> flux = b.neighbour_pass(pass::flux, entry);
  b.per_cell({Shape::end_flux, Shape::kick, Shape::timestep}, b.active(), flux);
  g->finalise();
  return g;
}

}  // namespace vpmhd::tasks
