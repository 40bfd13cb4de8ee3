// Kernel normalisation, h from Eq. 13, and the Eq. 9 gradients on disordered particle sets.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <array>
#include <cstring>
#include <random>

#include "harness.hpp"

using namespace vpmhd;

namespace {
// Integral of W over its support by the midpoint rule in r with the d-sphere surface factor.
template <int Dim>
double kernel_integral(KernelType t) {
  const Kernel<Dim> K(t);
  const int n = 200000;
  double s = 0;
  for (int k = 0; k < n; ++k) {
    const double r = (k + 0.5) / n;
    const double area = Dim == 1 ? 2.0 : Dim == 2 ? 2.0 * std::numbers::pi * r : 4.0 * std::numbers::pi * r * r;
    s += K.W(r, 1.0) * area / n;
  }
  return s;
}
}  // namespace

TEST_CASE("kernels integrate to one in 1D 2D and 3D", "[unit][kernels]") {
  // Midpoint rule with 2e5 intervals on a C^1+ function: error far below 1e-8.
  for (auto t : {KernelType::CubicSpline, KernelType::WendlandC2, KernelType::WendlandC4}) {
    CHECK(kernel_integral<1>(t) == Approx(1.0).epsilon(1e-8));
    CHECK(kernel_integral<2>(t) == Approx(1.0).epsilon(1e-8));
    CHECK(kernel_integral<3>(t) == Approx(1.0).epsilon(1e-8));
  }
}

TEST_CASE("kernel derivatives match finite differences", "[unit][kernels]") {
  const Kernel<3> K(KernelType::WendlandC4);
  for (double r : {0.1, 0.37, 0.6, 0.9}) {
    double w, dwr, dwh;
    K.eval(r, 1.3, w, dwr, dwh);
    const double e = 1e-6;
    // Central differences: truncation ~ e^2 |W'''| ~ 1e-12, far below the 1e-6 relative bound.
    CHECK(dwr == Approx((K.W(r + e, 1.3) - K.W(r - e, 1.3)) / (2 * e)).epsilon(1e-6));
    CHECK(dwh == Approx((K.W(r, 1.3 + e) - K.W(r, 1.3 - e)) / (2 * e)).epsilon(1e-6));
  }
}

template <int Dim>
static void check_h_iteration(int n) {
  auto parts = test::disordered_set<Dim>(n, 0.4, 7, default_neighbours<Dim>());
  test::MeshlessSetup<Dim> s(std::move(parts));
  s.density_and_h();
  const double N = default_neighbours<Dim>();
  double worst = 0;
  for (std::size_t i = 0; i < s.p.n; ++i) {
    const double neff = unit_ball_volume<Dim>() * std::pow(s.p.h[i], Dim) * s.p.omega[i];
    worst = std::max(worst, std::fabs(neff - N) / N);
  }
  INFO("dimension " << Dim << ": worst relative N_NGB error " << worst);
  CHECK(worst <= s.cfg.h_tol);
  // The task-style sums equal a brute-force O(N^2) sum over minimum images (pairs vs reference).
  const Kernel<Dim> K;
  double worst_omega = 0;
  for (std::size_t i = 0; i < s.p.n; i += 7) {
    double om = 0;
    for (std::size_t j = 0; j < s.p.n; ++j) {
      const auto d = s.disp(i, j);
      om += K.W(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), s.p.h[i]);
    }
    worst_omega = std::max(worst_omega, std::fabs(om - s.p.omega[i]) / om);
  }
  // Same terms summed in another order: round-off only.
  CHECK(worst_omega < 1e-12);
}

TEST_CASE("h iteration reaches N_NGB on a disordered set", "[unit][kernels]") {
  check_h_iteration<1>(64);
  check_h_iteration<2>(24);
  check_h_iteration<3>(12);
}

// Periodic cells over a test set (which they reorder), split down to split_size particles a leaf.
template <int Dim>
static Cells driver_cells(Particles& parts, int split_size) {
  double hmax = 0;
  for (std::size_t i = 0; i < parts.n; ++i) hmax = std::max(hmax, parts.h[i]);
  Box box;
  box.dim = Dim;
  return build_cells(parts, box, 1.15 * hmax, 64, split_size);
}
// A flag on all but one particle in `every` (every = 2: a random half), drawn from seed.
static std::vector<char> random_flags(std::size_t n, unsigned seed, unsigned every) {
  std::mt19937 rng(seed);
  std::vector<char> flag(n);
  for (auto& f : flag) f = static_cast<char>(rng() % every != 0);
  return flag;
}

// The pair driver's branch-free cut-offs (PairDriver::visit_row): with a random half of the
// particles flagged, every pair within max(h_i, h_j) with a flagged side is visited exactly
// once, with its flags and separation, and each row's partners in increasing order. Leaves of up
// to 8 particles take the compacted rows; with a split size of 400 most leaves hold more than
// PairDriver::kRow and take the plain loop. A reach below 1 (a pass whose support is shorter
// than the kernel's, S::pass_reach) cuts at reach * max(h_i, h_j) instead.
template <int Dim>
static void check_pair_driver(int n, int split_size, double reach = 1.0) {
  auto parts = test::disordered_set<Dim>(n, 0.45, 5, default_neighbours<Dim>());
  const Cells cs = driver_cells<Dim>(parts, split_size);
  const Particles& p = parts;
  const std::vector<char> flag = random_flags(p.n, 17, 2);
  const FlagMask upd{flag.data()};
  const PairDriver drv{p, cs, reach};
  std::vector<int> seen(p.n * p.n, 0);
  long bad_flags = 0, bad_dx = 0, bad_order = 0, visits = 0;
  int last_i = -1, last_j = -1;
  auto fn = [&](int i, int j, const double* dx, double r2, bool ui, bool uj) {
    ++visits;
    ++seen[std::min(i, j) * p.n + std::max(i, j)];
    if (ui != (flag[i] != 0) || uj != (flag[j] != 0)) ++bad_flags;
    const auto d = test::min_image<Dim>(p, i, j);
    double q2 = 0;
    for (int k = 0; k < Dim; ++k) {
      q2 += dx[k] * dx[k];
      if (std::fabs(d[k] - dx[k]) > 1e-14) ++bad_dx;
    }
    if (q2 != r2) ++bad_dx;
    if (i == last_i && j <= last_j) ++bad_order;
    last_i = i;
    last_j = j;
  };
  auto self = [](int) {};
  for (int c = 0; c < cs.n_top; ++c) {
    last_i = -1;
    drv.self_task<Dim>(c, upd, fn, self);
  }
  for (const auto& pr : cs.pairs) {
    last_i = -1;
    drv.pair_task<Dim>(pr, upd, fn);
  }
  long missing = 0, extra = 0, expected = 0;
  for (std::size_t i = 0; i < p.n; ++i)
    for (std::size_t j = i + 1; j < p.n; ++j) {
      const auto d = test::min_image<Dim>(p, i, j);
      double r2 = 0;
      for (int k = 0; k < Dim; ++k) r2 += d[k] * d[k];
      const double cut = reach * std::max(p.h[i], p.h[j]);
      const bool want = (flag[i] || flag[j]) && r2 < cut * cut;
      expected += want;
      const int got = seen[i * p.n + j];
      if (want && got != 1) ++missing;
      if (!want && got != 0) ++extra;
    }
  INFO("dimension " << Dim << ", split size " << split_size << ", reach " << reach << ": " << visits << " visits, "
                    << expected << " pairs expected");
  REQUIRE(expected > 100);
  CHECK(visits == expected);
  CHECK(missing == 0);
  CHECK(extra == 0);
  CHECK(bad_flags == 0);
  CHECK(bad_dx == 0);
  CHECK(bad_order == 0);
}

TEST_CASE("the pair driver visits every pair within reach once, with a flagged side", "[unit][kernels]") {
  check_pair_driver<1>(96, 8);
  check_pair_driver<2>(24, 8);
  check_pair_driver<2>(24, 400);
  check_pair_driver<3>(12, 8);
  check_pair_driver<2>(24, 8, 0.95);  // vp's smoothing, MHD.vp_smoothing_length's default
  check_pair_driver<2>(24, 400, 0.6);
  check_pair_driver<3>(12, 8, 0.6);
}

// A pass that takes whole rows (PairRow) sees the pairs of the pair-by-pair visit, in the same
// order, with the same flags and the same separation bits.
template <int Dim>
static void check_pair_rows(int n, int split_size) {
  auto parts = test::disordered_set<Dim>(n, 0.45, 7, default_neighbours<Dim>());
  const Cells cs = driver_cells<Dim>(parts, split_size);
  const std::vector<char> flag = random_flags(parts.n, 23, 3);
  const FlagMask upd{flag.data()};
  const PairDriver drv{parts, cs, 1.0};
  using Visit = std::array<double, 7>;  // i, j, dx (3), r2, flags
  auto record = [](std::vector<Visit>& out, int i, int j, const double* dx, double r2, bool ui, bool uj) {
    out.push_back({double(i), double(j), dx[0], Dim > 1 ? dx[1] : 0.0, Dim > 2 ? dx[2] : 0.0, r2, ui + 2.0 * uj});
  };
  struct ByPair {
    std::vector<Visit>& out;
    decltype(record)& rec;
    void operator()(int i, int j, const double* dx, double r2, bool ui, bool uj) const {
      rec(out, i, j, dx, r2, ui, uj);
    }
  };
  struct ByRow : ByPair {
    long* rows;
    void row(const PairRow& r) const {
      ++*rows;
      for (int m = 0; m < r.n; ++m) {
        double dx[3] = {0, 0, 0};
        for (int d = 0; d < Dim; ++d) dx[d] = r.dx[d][m];
        this->rec(this->out, r.i, r.j[m], dx, r.r2[m], r.ui, r.uj[m]);
      }
    }
  };
  std::vector<Visit> a, b;
  long rows = 0;
  const ByPair fa{a, record};
  const ByRow fb{{b, record}, &rows};
  auto self = [](int) {};
  for (int c = 0; c < cs.n_top; ++c) {
    drv.self_task<Dim>(c, upd, fa, self);
    drv.self_task<Dim>(c, upd, fb, self);
  }
  for (const auto& pr : cs.pairs) {
    drv.pair_task<Dim>(pr, upd, fa);
    drv.pair_task<Dim>(pr, upd, fb);
  }
  long differ = 0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    differ += std::memcmp(a[k].data(), b[k].data(), sizeof(Visit)) != 0;
  INFO("dimension " << Dim << ", split size " << split_size << ": " << a.size() << " pairs, " << rows << " rows");
  REQUIRE(a.size() > 100);
  CHECK(rows > 0);
  CHECK(b.size() == a.size());
  CHECK(differ == 0);
}

TEST_CASE("a pass taking whole rows sees the pair-by-pair visit, bit for bit", "[unit][kernels]") {
  check_pair_rows<1>(96, 8);
  check_pair_rows<2>(24, 8);
  check_pair_rows<2>(24, 400);
  check_pair_rows<3>(12, 8);
}

// Individual time steps leave most leaves of an active top cell without an active particle:
// marked (mark_active_cells), such leaves are skipped, and every pass must still see the pairs of
// the unmarked visit, in the same order, with the same separation bits. Activity is clustered as
// a refined region's is (x < 0.3, and one particle in 50 elsewhere).
template <int Dim>
static void check_idle_leaves(int n, int split_size) {
  auto parts = test::disordered_set<Dim>(n, 0.45, 13, default_neighbours<Dim>());
  Cells cs = driver_cells<Dim>(parts, split_size);
  Particles& p = parts;
  p.flags.assign(p.n, 0);
  std::mt19937 rng(29);
  for (std::size_t i = 0; i < p.n; ++i)
    if (p.x[0][i] < 0.3 || rng() % 50 == 0) p.flags[i] = 4;
  const ActiveMask upd{p};
  using Visit = std::array<double, 7>;  // i, j, dx (3), r2, flags
  auto visit_all = [&](std::vector<Visit>& out) {
    const PairDriver drv{p, cs, 1.0};
    auto fn = [&](int i, int j, const double* dx, double r2, bool ui, bool uj) {
      out.push_back({double(i), double(j), dx[0], Dim > 1 ? dx[1] : 0.0, Dim > 2 ? dx[2] : 0.0, r2, ui + 2.0 * uj});
    };
    auto self = [&](int i) { out.push_back({double(i), -1, 0, 0, 0, 0, 0}); };
    for (int c = 0; c < cs.n_top; ++c) drv.self_task<Dim>(c, upd, fn, self);
    for (const auto& pr : cs.pairs) drv.pair_task<Dim>(pr, upd, fn);
  };
  std::vector<Visit> a, b, none;
  visit_all(a);
  mark_active_cells(cs, p);
  long leaves = 0, idle = 0, wrong = 0;
  for (std::size_t c = 0; c < cs.cells.size(); ++c) {
    const Cell& C = cs.cells[c];
    if (C.leaf()) ++leaves, idle += cs.has_active[c] == 0;
    bool any = false;  // every cell's mark, parents' and top cells' too, against its particles
    for (int i = C.first; i < C.first + C.count; ++i) any = any || p.active(i);
    wrong += (cs.has_active[c] != 0) != any;
  }
  visit_all(b);
  // Every leaf marked idle: nothing is visited, so the marks are what the driver reads.
  std::fill(cs.has_active.begin(), cs.has_active.end(), 0);
  visit_all(none);
  long differ = 0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    differ += std::memcmp(a[k].data(), b[k].data(), sizeof(Visit)) != 0;
  INFO("dimension " << Dim << ", split size " << split_size << ": " << a.size() << " visits, " << idle << " of "
                    << leaves << " leaves idle");
  REQUIRE(a.size() > 100);
  CHECK(wrong == 0);
  CHECK(idle > 0);  // some leaves are skipped (over half of the small leaves, 2 of 9 large ones)
  CHECK(b.size() == a.size());
  CHECK(differ == 0);
  CHECK(none.empty());
}

TEST_CASE("leaves without an active particle are skipped, and the pairs visited stay bit for bit", "[unit][kernels]") {
  check_idle_leaves<1>(400, 8);
  check_idle_leaves<2>(24, 8);
  check_idle_leaves<2>(24, 400);
  check_idle_leaves<3>(12, 8);
}

template <int Dim>
static void check_linear_gradients(int n) {
  auto parts = test::disordered_set<Dim>(n, 0.45, 11, default_neighbours<Dim>());
  test::MeshlessSetup<Dim> s(std::move(parts));
  s.density_and_h();
  Particles& p = s.p;
  p.n_prim = N_PRIM_HYDRO;
  p.n_grad = N_PRIM_HYDRO;
  p.prim.assign(p.n * p.n_prim, 0.0);
  p.grad.assign(p.n * p.n_grad * 3, 0.0);
  p.gmin.assign(p.n * p.n_grad, 0.0);
  p.gmax.assign(p.n * p.n_grad, 0.0);
  // A linear field per primitive slot, f = a + g.x, evaluated on the particle's own position.
  const double g[N_PRIM_HYDRO][3] = {
      {1.5, -2.0, 0.7}, {0.3, 0.9, -1.1}, {-0.4, 0.2, 2.5}, {2.0, 1.0, 0.5}, {-3.0, 0.1, 0.2}};
  for (std::size_t i = 0; i < p.n; ++i)
    for (int f = 0; f < N_PRIM_HYDRO; ++f) {
      double v = 1.0 + f;
      for (int d = 0; d < Dim; ++d) v += g[f][d] * p.x[d][i];
      p.prim[i * p.n_prim + f] = v;
    }
  s.cfg.beta = s.cfg.beta_B = 0;  // the limiter is off: we test the operator of Eq. 9 itself
  auto P = s.passes();
  std::fill(p.T.begin(), p.T.end(), 0.0);
  std::fill(p.rmax.begin(), p.rmax.end(), 0.0);
  s.all_tasks([&](int c) { P.gradient_self(c); }, [&](const CellPair& pr) { P.gradient_pair(pr); });
  for (std::size_t i = 0; i < p.n; ++i) P.finish_gradients(static_cast<int>(i));
  // Particles whose kernel crosses the periodic boundary see the jump of the non-periodic
  // linear field; test the interior ones.
  double worst = 0;
  int tested = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    bool interior = true;
    for (int d = 0; d < Dim; ++d) interior = interior && p.x[d][i] > p.h[i] && p.x[d][i] < 1 - p.h[i];
    if (!interior) continue;
    ++tested;
    for (int f = 0; f < N_PRIM_HYDRO; ++f)
      for (int d = 0; d < Dim; ++d) worst = std::max(worst, std::fabs(p.grad[(i * p.n_grad + f) * 3 + d] - g[f][d]));
  }
  INFO("dimension " << Dim << ": " << tested << " interior particles, worst gradient error " << worst);
  REQUIRE(tested > 10);
  // Eq. 9 is exact for linear fields; a few hundred terms of O(1) values: round-off ~1e-13.
  CHECK(worst < 1e-11);
}

TEST_CASE("Eq. 9 gradients of linear fields are exact on disordered sets", "[unit][kernels]") {
  check_linear_gradients<1>(64);
  check_linear_gradients<2>(24);
  check_linear_gradients<3>(12);
}

TEST_CASE("effective faces are antisymmetric bit for bit", "[unit][kernels]") {
  auto parts = test::disordered_set<3>(10, 0.45, 3, default_neighbours<3>());
  test::MeshlessSetup<3> s(std::move(parts));
  s.density_and_h();
  Particles& p = s.p;
  auto P = s.passes();
  p.prim.assign(p.n * p.n_prim, 1.0);
  std::fill(p.T.begin(), p.T.end(), 0.0);
  s.all_tasks([&](int c) { P.gradient_self(c); }, [&](const CellPair& pr) { P.gradient_pair(pr); });
  for (std::size_t i = 0; i < p.n; ++i) P.finish_gradients(static_cast<int>(i));
  const Kernel<3> K;
  long faces = 0, mismatches = 0;
  for (std::size_t i = 0; i < p.n; ++i)
    for (std::size_t j = 0; j < p.n; ++j) {
      if (i == j) continue;
      const auto dij = s.disp(i, j);
      const double r = std::sqrt(dij[0] * dij[0] + dij[1] * dij[1] + dij[2] * dij[2]);
      if (r >= std::max(p.h[i], p.h[j])) continue;
      double Aij[3], Aji[3];
      face_area<3>(p, K, static_cast<int>(i), static_cast<int>(j), dij.data(), r, Aij);
      const std::array<double, 3> dji{-dij[0], -dij[1], -dij[2]};
      face_area<3>(p, K, static_cast<int>(j), static_cast<int>(i), dji.data(), r, Aji);
      ++faces;
      for (int d = 0; d < 3; ++d) mismatches += (Aij[d] != -Aji[d]);
    }
  INFO(faces << " faces");
  REQUIRE(faces > 1000);
  CHECK(mismatches == 0);
}
