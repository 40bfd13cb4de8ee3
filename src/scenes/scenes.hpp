#pragma once
// Built-in initial conditions. Each scene is a generator plus the parameter defaults that make
// `vpmhd run --scene NAME` reproduce its documented setup.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "geometry/cells.hpp"

namespace vpmhd {
namespace config {
class Params;
}

struct InitialConditions {
  Box box;
  std::vector<std::array<double, 3>> x, v, B, A;  // A: vector potential (A_z in 2D) for vp
  std::vector<double> m, rho, P;
  std::vector<std::array<double, 2>> ep;  // Euler potentials (alpha, beta)
  std::vector<std::uint64_t> id;
  std::array<double, 3> B0{0, 0, 0};  // mean field kept apart from A (vp/ep)
  double time = 0;                    // where the run's timeline starts (an IC file's Time)
  // With ranks each holds a part: the scene's rows [offset, offset + size()) of total().
  std::size_t offset = 0, n_total = 0;
  std::size_t size() const { return x.size(); }
  std::size_t total() const { return n_total ? n_total : size(); }
  void keep_rows(std::size_t first, std::size_t count);  // this part only
  void add(const std::array<double, 3>& pos, double mass, double density, double pressure,
           const std::array<double, 3>& vel, const std::array<double, 3>& b = {0, 0, 0},
           const std::array<double, 3>& a = {0, 0, 0});
};

struct SceneInfo {
  std::string name;
  int dim;
  std::string description;
  std::map<std::string, std::string> defaults;  // parameter key -> YAML value
};

const std::vector<SceneInfo>& scene_list();
const SceneInfo& scene_info(const std::string& name);  // throws for an unknown name
// The scene, or with ranks this rank's part of it (an IC file's rows are read by their ranks only).
InitialConditions make_scene(const config::Params& params);
// The rows [first, first + count) of n that rank `rank` of `ranks` holds.
std::pair<std::size_t, std::size_t> part_of(std::size_t n, int rank, int ranks);

// The particles make_scene would create and their dimension, known without creating them (for
// the memory estimate); `key` is the parameter that sets the count.
struct SceneSize {
  double n = 0;
  int dim = 2;
  std::string key = "Scene.resolution";
};
SceneSize scene_size(const config::Params& params);

}  // namespace vpmhd
