#pragma once
// Test scaffolding: disordered periodic particle sets, the passes of hydro/passes.hpp run over
// the cell tree, and brute-force O(N^2) references with the minimum-image convention.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "app/cli.hpp"
#include "config/params.hpp"
#include "geometry/cells.hpp"
#include "geometry/walk.hpp"
#include "hydro/passes.hpp"
#include "mhd/none/scheme.hpp"
#include "time/simulation.hpp"

namespace vpmhd::test {

// A jittered lattice of n^Dim particles in the unit periodic box, equal masses.
template <int Dim>
Particles disordered_set(int n, double jitter, unsigned seed, double n_ngb) {
  Particles p;
  std::size_t count = 1;
  for (int d = 0; d < Dim; ++d) count *= static_cast<std::size_t>(n);
  p.resize(count);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double dx = 1.0 / n;
  for (std::size_t k = 0; k < count; ++k) {
    std::size_t rem = k;
    for (int d = 0; d < Dim; ++d) {
      const int c = static_cast<int>(rem % n);
      rem /= n;
      double x = (c + 0.5 + jitter * u(rng)) * dx;
      p.x[d][k] = x - std::floor(x);
    }
    p.id[k] = k + 1;
    p.flags[k] = 4;  // active
    p.h[k] = std::pow(n_ngb * std::pow(dx, Dim) / unit_ball_volume<Dim>(), 1.0 / Dim) * (1.0 + 0.1 * u(rng));
  }
  return p;
}

// Minimum-image displacement x_j - x_i in the periodic unit box.
template <int Dim>
std::array<double, 3> min_image(const Particles& p, std::size_t i, std::size_t j) {
  std::array<double, 3> d{0, 0, 0};
  for (int k = 0; k < Dim; ++k) {
    d[k] = p.x[k][j] - p.x[k][i];
    d[k] -= std::round(d[k]);
  }
  return d;
}

// The brute-force O(N^2) reference: fn(i, j, dx, r2) for every pair i < j within max(h_i, h_j).
template <int Dim, class Fn>
void brute_force_pairs(const Particles& p, Fn&& fn) {
  for (std::size_t i = 0; i < p.n; ++i)
    for (std::size_t j = i + 1; j < p.n; ++j) {
      const auto dx = min_image<Dim>(p, i, j);
      double r2 = 0;
      for (int d = 0; d < Dim; ++d) r2 += dx[d] * dx[d];
      const double cut = std::max(p.h[i], p.h[j]);
      if (r2 < cut * cut) fn(static_cast<int>(i), static_cast<int>(j), dx, r2);
    }
}

// Runs the density pass and the ghost's h iteration over all cells, serially.
template <int Dim>
struct MeshlessSetup {
  Particles p;
  Box box;
  Cells cells;
  PhysicsConfig cfg;
  Kernel<Dim> K;
  std::atomic<bool> capped{false};
  FaceCounters counters;

  MeshlessSetup(Particles parts, KernelType kt = KernelType::CubicSpline) : p(std::move(parts)), K(kt) {
    box.dim = Dim;
    cfg.kernel = kt;
    cfg.n_ngb = default_neighbours<Dim>();
    cfg.h_tol = 1e-8;
    double hmax = 0;
    for (std::size_t i = 0; i < p.n; ++i) hmax = std::max(hmax, p.h[i]);
    cells = build_cells(p, box, 1.15 * hmax, 64, 8);
  }
  Passes<Dim, mhd::None> passes() {
    double w = 1e300;
    for (int d = 0; d < Dim; ++d) w = std::min(w, cells.width[d]);
    return Passes<Dim, mhd::None>{p, cells, K, cfg, w, &capped, &counters};
  }
  // Every self task, then every pair task, of one pass.
  template <class Self, class Pair>
  void all_tasks(Self&& self_task, Pair&& pair_task) {
    for (int c = 0; c < cells.n_top; ++c) self_task(c);
    for (const auto& pr : cells.pairs) pair_task(pr);
  }
  void density_and_h() {
    auto P = passes();
    std::fill(p.omega.begin(), p.omega.end(), 0.0);
    std::fill(p.domega_dh.begin(), p.domega_dh.end(), 0.0);
    all_tasks([&](int c) { P.density_self(c); }, [&](const CellPair& pr) { P.density_pair(pr); });
    for (std::size_t i = 0; i < p.n; ++i) {
      P.converge_h(static_cast<int>(i));
      p.volume[i] = 1.0 / p.omega[i];
    }
    for (int c = 0; c < cells.n_top; ++c) refresh_cell_bounds(cells, c, p, Dim);
  }
  std::array<double, 3> disp(std::size_t i, std::size_t j) const { return min_image<Dim>(p, i, j); }
};

// Writes a YAML parameter file into a fresh temporary directory and loads it like the CLI does.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    static int counter = 0;
    path = std::filesystem::temp_directory_path() /
           ("vpmhd_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const auto f = path / name;
    std::ofstream(f) << text;
    return f.string();
  }
};

inline config::Params scene_params(const std::string& scene, std::vector<std::string> sets) {
  return app::load_params("", std::move(sets), scene);
}

// A silent in-memory run of a built-in scene with --set style overrides.
inline std::unique_ptr<Simulation> quiet_sim(const std::string& scene, std::vector<std::string> sets) {
  sets.push_back("Statistics.progress=false");
  RunOptions o;
  o.quiet = true;
  o.write_output = false;
  static std::vector<std::unique_ptr<config::Params>> keep;  // a Simulation refers to its parameters
  keep.push_back(std::make_unique<config::Params>(scene_params(scene, std::move(sets))));
  return make_simulation(*keep.back(), o);
}

inline const io::Dataset& field(const std::vector<io::Dataset>& ds, const std::string& name) {
  for (const auto& d : ds)
    if (d.name == name) return d;
  throw std::runtime_error("no dataset " + name);
}

// FNV-1a over the bytes of every dataset (by name), particles taken in ParticleID order, so that
// the hash depends neither on the order datasets are listed in nor on how the cells sorted them.
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ c[k]) * 1099511628211ull;
  }
};

inline std::uint64_t state_hash(const Simulation& sim) {
  auto ds = sim.export_datasets();
  std::sort(ds.begin(), ds.end(), [](const io::Dataset& a, const io::Dataset& b) { return a.name < b.name; });
  const auto& ids = field(ds, "ParticleIDs").i;
  std::vector<std::size_t> order(ids.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
  Fnv f;
  const double t = sim.time();
  const long steps = sim.steps_done();
  f.bytes(&t, sizeof t);
  f.bytes(&steps, sizeof steps);
  for (const auto& d : ds) {
    f.bytes(d.name.data(), d.name.size());
    for (std::size_t i : order) {
      if (!d.f.empty()) f.bytes(&d.f[i * d.cols], sizeof(double) * d.cols);
      if (!d.i.empty()) f.bytes(&d.i[i * d.cols], sizeof(long long) * d.cols);
    }
  }
  return f.h;
}

}  // namespace vpmhd::test
