// Validation of the independent 2D mesh reference (reference/fv_mhd_2d.hpp, docs/reference.md):
// second-order convergence on two smooth exact solutions, div B at round-off under constrained
// transport, the point symmetry and conservation of Orszag-Tang, Brio-Wu against the 1D solver,
// and the command line.
#include <catch2/catch.hpp>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "reference/fv_mhd_1d.hpp"
#include "reference/fv_mhd_2d.hpp"
#include "reference/scenes_2d.hpp"

namespace r2 = vpmhd::reference2d;

namespace {

// Mean over the cells of |numerical - exact| for each primitive, combined as the root of the sum
// of squares (the error-vector norm of Gardiner & Stone 2008, J. Comput. Phys. 227, 4123).
double l1_error(const std::string& scene, int n, double t) {
  const r2::Scene2D s = r2::make_scene(scene, {n});
  r2::Grid2D g = r2::make_grid(s);
  r2::run(g, t);
  double e[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const r2::Prim p = r2::to_prim(g.U[j * g.nx + i], g.gamma), q = s.exact(g.xc(i), g.yc(j), t);
      const double d[8] = {p.rho - q.rho, p.vx - q.vx, p.vy - q.vy, p.vz - q.vz,
                           p.P - q.P,     p.Bx - q.Bx, p.By - q.By, p.Bz - q.Bz};
      for (int k = 0; k < 8; ++k) e[k] += std::fabs(d[k]);
    }
  double sum = 0;
  for (double x : e) sum += (x / (g.nx * g.ny)) * (x / (g.nx * g.ny));
  return std::sqrt(sum);
}

// Least-squares slope of log(error) against log(1/N).
double fitted_order(const std::vector<int>& n, const std::vector<double>& err) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = static_cast<double>(n.size());
  for (size_t k = 0; k < n.size(); ++k) {
    const double x = -std::log(static_cast<double>(n[k])), y = std::log(err[k]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

double convergence(const std::string& scene, const std::vector<int>& n, double t, std::vector<double>& err) {
  for (int k : n) err.push_back(l1_error(scene, k, t));
  const double p = fitted_order(n, err);
  WARN(scene << " L1 errors at N = " << n[0] << ", " << n[1] << ", " << n[2] << ": " << err[0] << ", " << err[1] << ", "
             << err[2] << "; fitted order " << p);
  return p;
}

// Orszag-Tang at 64^2 to t = 0.5 (200 steps, shocks formed), shared by the tests that read it.
const r2::Grid2D& orszag_tang_64() {
  static const r2::Grid2D g = [] {
    r2::Grid2D h = r2::make_grid(r2::make_scene("orszag_tang_2d", {64}));
    r2::run(h, 0.5);
    return h;
  }();
  return g;
}

}  // namespace

TEST_CASE("2D reference: second order on the circularly polarised Alfven wave", "[validation][reference]") {
  // One period (t = 1) of the exact nonlinear wave at an angle atan 2 to the grid. VL2 + PLM is
  // formally second order; MC clips the smooth extrema at a few cells per wavelength, which
  // costs order locally, so 1.8 is the bound over N = 32..128 (measured 2.16).
  std::vector<double> err;
  const double p = convergence("alfven_wave", {32, 64, 128}, 1.0, err);
  CHECK(p >= 1.8);
  // At 128 cells along x (57 per wavelength) the error is a small fraction of the amplitude 0.1:
  // dx^2 k^2 A / 12 per variable ~ 3e-4 over the 8 components (measured 4e-4).
  CHECK(err[2] < 1e-3);
}

TEST_CASE("2D reference: second order on the Balsara MHD vortex", "[validation][reference]") {
  // The vortex advected diagonally by one unit (t = 1) on N = 32..128 cells across its box of 10;
  // measured order 2.04; the e^-12 truncation of its tails by the box is far below these errors.
  std::vector<double> err;
  const double p = convergence("mhd_vortex", {32, 64, 128}, 1.0, err);
  CHECK(p >= 1.8);
  CHECK(err[2] < 2e-4);  // measured 7.6e-5 (vx, vy, Bx, By, P together)
}

TEST_CASE("2D reference: div B stays at round-off under constrained transport", "[validation][reference]") {
  r2::Grid2D g = r2::make_grid(r2::make_scene("orszag_tang_2d", {32}));
  const double d0 = r2::max_div_b(g) * g.dx / r2::max_abs_b(g);
  r2::run(g, 1.0);  // ~200 steps through the shock-forming phase
  const double d1 = r2::max_div_b(g) * g.dx / r2::max_abs_b(g);
  WARN("Orszag-Tang 32^2: max |div B| dx / max |B| = " << d0 << " at t = 0, " << d1 << " after " << g.steps
                                                       << " steps (t = 1)");
  // Each step changes a face by one rounded difference of corner E_z: ~1e-16 per step, a random
  // walk of a few hundred steps stays ~1e-15; 1e-12 is round-off with room, and fails at once if
  // the corner E_z of two neighbouring faces were ever inconsistent (then div B ~ dt |E| / dx^2).
  CHECK(d0 < 1e-13);
  CHECK(d1 < 1e-12);
  CHECK(g.steps > 150);
}

TEST_CASE("2D reference: Orszag-Tang stays point-symmetric and conservative", "[validation][reference]") {
  const r2::Grid2D& g = orszag_tang_64();
  const r2::Grid2D g0 = r2::make_grid(r2::make_scene("orszag_tang_2d", {64}));
  // The vortex is symmetric under (x, y) -> (1 - x, 1 - y) with rho, P even and v, B odd; cell
  // (i, j) maps to (N-1-i, N-1-j). The scheme is symmetric in exact arithmetic, so only
  // round-off (different summation orders at mirrored faces) can break it; shocks amplify it
  // only mildly by t = 0.5 (measured ~1e-14 of the field scale).
  double asym = 0, scale = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const r2::Prim a = r2::to_prim(g.U[j * g.nx + i], g.gamma);
      const r2::Prim b = r2::to_prim(g.U[(g.ny - 1 - j) * g.nx + (g.nx - 1 - i)], g.gamma);
      const double d[6] = {a.rho - b.rho, a.P - b.P, a.vx + b.vx, a.vy + b.vy, a.Bx + b.Bx, a.By + b.By};
      for (double x : d) asym = std::max(asym, std::fabs(x));
      scale = std::max({scale, a.rho, a.P, std::fabs(a.vx), std::fabs(a.vy)});
    }
  // Periodic finite volume conserves mass, momentum and energy to round-off.
  double dm[5] = {0, 0, 0, 0, 0}, tot[5] = {0, 0, 0, 0, 0};
  for (size_t c = 0; c < g.U.size(); ++c)
    for (int k = 0; k < 5; ++k) dm[k] += g.U[c][k] - g0.U[c][k], tot[k] += std::fabs(g0.U[c][k]);
  double drift = 0;
  for (int k = 0; k < 5; ++k) drift = std::max(drift, std::fabs(dm[k]) / tot[k]);
  WARN("Orszag-Tang 64^2 t = 0.5: max point asymmetry " << asym << " (field scale " << scale << "), conservation drift "
                                                        << drift << ", HLL fallbacks " << g.hll_fallbacks);
  CHECK(asym < 1e-12 * scale);
  CHECK(drift < 1e-13);  // 4096 cells x 200 steps of rounded flux differences ~ 1e-16 each
}

// Options::eta on a field with every resistive term in play: B_y = b sin(k x) through A_z (so
// through the corner E_z of constrained transport) beside B_z = b (cos k x + cos k y) / sqrt 2, a
// cell variable diffused through its face fluxes, with J_x, J_y and J_z all non-zero.
r2::Grid2D resistive_grid(int n, double b, double k, double P) {
  r2::Scene2D s;
  s.name = "resistive", s.nx = s.ny = n;
  s.cell = [=](double x, double y) {
    return r2::Prim{1, 0, 0, 0, P, 0, 0, b * (std::cos(k * x) + std::cos(k * y)) / std::sqrt(2.0)};
  };
  s.az = [=](double x, double) { return b / k * std::cos(k * x); };
  return r2::make_grid(s);
}

// Every Fourier mode of the field has |k| = 2 pi, so at beta 2e4 (the field's pressure drives no
// flow worth measuring over these times) the field energy decays as exp(-2 eta k^2 t); the
// centred differences miss the rate by (k dx)^2 / 12 (3.2e-3 at 32 cells, 8e-4 at 64). Where the
// heat appears tests the resistive Poynting flux: without it, or with its sign turned, each cell
// would heat by its own field's loss, proportional to B^2; with it, by eta J^2. The heat of the
// resistive run less an ideal one (which takes out the little the field's pressure does) must
// follow J^2 (1 - exp(-2 eta k^2 t)) / (2 k^2) to the differences' error, a few per cent at 32
// cells; B^2's profile is off by more than 50 % of the peak.
TEST_CASE("2D reference: a uniform resistivity decays B at the diffusion rate and heats as eta J squared",
          "[validation][reference]") {
  const double b = 1e-2, k = 2 * M_PI;
  double err[2];
  for (int r = 0; r < 2; ++r) {
    const int n = r == 0 ? 32 : 64;
    const double eta = 1e-2, t = 0.5;
    r2::Grid2D g = resistive_grid(n, b, k, 1.0);
    auto field_energy = [&] {
      double em = 0;
      for (const auto& u : g.U) em += 0.5 * (u[5] * u[5] + u[6] * u[6] + u[7] * u[7]);
      return em;
    };
    const double em0 = field_energy();
    r2::Options opt;
    opt.eta = eta;
    r2::run(g, t, opt);
    const double rate = -std::log(field_energy() / em0) / (2 * t * eta * k * k);
    err[r] = std::fabs(rate - 1);
    WARN(n << " cells: field energy decay rate over 2 eta k^2 " << rate);
    CHECK(err[r] < 2 * (k / n) * (k / n) / 12);
  }
  CHECK(err[1] < 0.4 * err[0]);  // second order: a quarter, with room

  const int n = 32;
  const double eta = 0.1, t = 0.05;
  r2::Grid2D ideal = resistive_grid(n, b, k, 0.01), res = ideal;
  const r2::Grid2D g0 = ideal;
  r2::run(ideal, t);
  r2::Options opt;
  opt.eta = eta;
  r2::run(res, t, opt);
  const double decay = (1 - std::exp(-2 * eta * k * k * t)) / (2 * k * k);
  double worst = 0, worst_b2 = 0, peak = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int c = j * n + i;
      const double x = res.xc(i), y = res.yc(j), bk = b * k;
      const double j2 =
          bk * bk *
          (std::pow(std::cos(k * x), 2) + 0.5 * std::pow(std::sin(k * y), 2) + 0.5 * std::pow(std::sin(k * x), 2));
      const r2::Cons& u0 = g0.U[c];
      const double b2 = u0[5] * u0[5] + u0[6] * u0[6] + u0[7] * u0[7];
      const double heat =
          (r2::to_prim(res.U[c], res.gamma).P - r2::to_prim(ideal.U[c], ideal.gamma).P) / (res.gamma - 1);
      worst = std::max(worst, std::fabs(heat - j2 * decay));
      worst_b2 = std::max(worst_b2, std::fabs(heat - b2 * k * k * decay));  // each cell its own loss
      peak = std::max(peak, j2 * decay);
    }
  WARN("32 cells, eta 0.1, t = 0.05: heat against eta J^2: max deviation "
       << worst / peak << " of the peak; against the local field loss " << worst_b2 / peak);
  CHECK(worst < 0.05 * peak);
  CHECK(worst_b2 > 0.5 * peak);
}

TEST_CASE("2D reference: 2D Brio-Wu is one-dimensional and agrees with the 1D solver", "[validation][reference]") {
  r2::Grid2D g = r2::make_grid(r2::make_scene("brio_wu", {128}));  // 512 x 32 cells
  r2::run(g, 0.2);
  const vpmhd::reference::FVResult ref = vpmhd::reference::brio_wu_reference(g.nx);
  double ydev = 0, l1 = 0;
  int count = 0;
  for (int i = 0; i < g.nx; ++i) {
    const r2::Prim p = r2::to_prim(g.U[i], g.gamma);
    for (int j = 1; j < g.ny; ++j)
      ydev = std::max(ydev, std::fabs(r2::to_prim(g.U[j * g.nx + i], g.gamma).rho - p.rho));
    // The seam x = 0 = 4 is a second jump in the periodic box (waves from it reach 0.4 by
    // t = 0.2), the 1D run has open ends: compare where neither has arrived.
    if (g.xc(i) > 1.5 && g.xc(i) < 2.5) l1 += std::fabs(p.rho - ref.q[i].rho) * g.dx, ++count;
  }
  WARN("Brio-Wu 512x32: max y-variation of rho " << ydev
                                                 << ", L1(rho, [1.5, 2.5]) against the 1D "
                                                    "MUSCL-Hancock solver at the same dx "
                                                 << l1 << " over " << count << " cells");
  CHECK(ydev < 1e-13);  // identical rows see identical fluxes: any y-dependence is a bug
  // Two second-order schemes at the same dx differ by a fraction of each one's error, which the
  // 1D test puts at 1.7e-3 for 2048 cells on (0,4); four times coarser here: 5e-3.
  CHECK(l1 < 5e-3);
}

TEST_CASE("2D reference: the MHD blast runs through with positivity kept locally", "[validation][reference]") {
  // Gardiner-Stone blast (beta 0.2, pressure ratio 100) at 128 x 192 to t = 0.2: PLM with MC
  // leaves a few cells at the staircase edge of the initial circle with P < 0 after the
  // corrector, and those steps are redone at first order around them.
  r2::Grid2D g = r2::make_grid(r2::make_scene("mhd_blast_2d", {128}));
  const r2::Grid2D g0 = g;
  r2::run(g, 0.2);
  double pmin = 1e300, mass = 0, mass0 = 0;
  for (size_t c = 0; c < g.U.size(); ++c) {
    pmin = std::min(pmin, r2::to_prim(g.U[c], g.gamma).P);
    mass += g.U[c][0], mass0 += g0.U[c][0];
  }
  const double frac = static_cast<double>(g.first_order_cells) / (static_cast<double>(g.steps) * g.U.size());
  const double divb = r2::max_div_b(g) * g.dx / r2::max_abs_b(g);
  WARN("MHD blast 128x192 t = 0.2: " << g.steps << " steps, min P " << pmin << ", first-order cell-steps "
       << g.first_order_cells << " (fraction " << frac << "), HLL fallbacks " << g.hll_fallbacks
       << ", relative div B " << divb << ", mass drift " << (mass - mass0) / mass0);
  CHECK(pmin > 0.0);
  CHECK(frac < 1e-4);  // measured 1e-5: the fix is local and rare, not a first-order scheme
  CHECK(std::fabs(mass - mass0) / mass0 < 1e-13);
  CHECK(divb < 1e-12);
}

#ifdef VPMHD_REFERENCE_BINARY
TEST_CASE("2D reference: the command line writes the HDF5 layout and rejects bad arguments",
          "[validation][reference]") {
  const std::string bin = VPMHD_REFERENCE_BINARY;
  const auto dir = std::filesystem::temp_directory_path() / ("vpmhd_ref2d_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "ot.h5").string(), quiet = " >/dev/null 2>&1";
  auto status = [](const std::string& cmd) { return WEXITSTATUS(std::system(cmd.c_str())); };
  CHECK(status(bin + " nosuch --out " + out + quiet) == 2);
  CHECK(status(bin + " orszag_tang_2d --resolution 0 --out " + out + quiet) == 2);
  CHECK(status(bin + " orszag_tang_2d --limiter superbee --out " + out + quiet) == 2);
  CHECK(status(bin + " orszag_tang_2d --resolution 16" + quiet) == 2);  // no --out
  REQUIRE(status(bin + " mhd_blast_2d --resolution 16 --time 0.01 --B0 10 --pfloor 1e-3 --out " + out + quiet) == 0);
  CHECK_FALSE(std::filesystem::exists(out + ".tmp"));
  const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  for (const char* name : {"rho", "P", "vx", "vy", "Bx", "By"}) {
    const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    REQUIRE(d >= 0);
    const hid_t sp = H5Dget_space(d);
    hsize_t dims[2] = {0, 0};
    CHECK(H5Sget_simple_extent_ndims(sp) == 2);
    H5Sget_simple_extent_dims(sp, dims, nullptr);
    CHECK(dims[0] == 24);  // (N_y, N_x) of the 1 x 1.5 box at 16 cells per unit
    CHECK(dims[1] == 16);
    H5Sclose(sp);
    H5Dclose(d);
  }
  double t = -1, divb = -1;
  const hid_t at = H5Aopen(f, "time", H5P_DEFAULT), ad = H5Aopen(f, "max_divB_relative", H5P_DEFAULT);
  H5Aread(at, H5T_NATIVE_DOUBLE, &t);
  H5Aread(ad, H5T_NATIVE_DOUBLE, &divb);
  H5Aclose(at), H5Aclose(ad), H5Fclose(f);
  CHECK(t == Approx(0.01).epsilon(1e-12));
  CHECK(divb < 1e-12);
  std::filesystem::remove_all(dir);
}
#endif
