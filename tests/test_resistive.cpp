// Resistive Orszag-Tang: vp with MHD.resistivity against the mesh reference with the same eta
// (docs/vp.md, "The resistive Orszag-Tang centre"). In ideal MHD the centre at t = 1 is set by
// how each code reconnects at its own grid or particle scale; with an eta that the runs resolve,
// both solve the same equations and must agree, the centre included.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "harness.hpp"
#include "reference/fv_mhd_2d.hpp"
#include "reference/scenes_2d.hpp"
#include "time/simulation.hpp"

using namespace vpmhd;
namespace r2 = vpmhd::reference2d;

namespace {

constexpr double kEta = 1e-3;

struct Field2D {
  int n = 0;
  std::vector<double> rho, P;  // cell-centred, index j * n + i
};

Field2D mesh_orszag_tang(int n, double eta) {
  r2::Grid2D g = r2::make_grid(r2::make_scene("orszag_tang_2d", {n}));
  r2::Options opt;
  opt.eta = eta;
  r2::run(g, 1.0, opt);
  Field2D f;
  f.n = n;
  for (const auto& u : g.U) {
    const r2::Prim q = r2::to_prim(u, g.gamma);
    f.rho.push_back(q.rho);
    f.P.push_back(q.P);
  }
  return f;
}

// Bilinear, periodic, on the unit box's cell centres (as examples/verify/verify.py samples).
double sample(const Field2D& f, const std::vector<double>& q, double x, double y) {
  const double gx = x * f.n - 0.5, gy = y * f.n - 0.5;
  const double fx = std::floor(gx), fy = std::floor(gy);
  const double ax = gx - fx, ay = gy - fy;
  auto at = [&](double i, double j) {
    const int ii = ((static_cast<int>(i) % f.n) + f.n) % f.n, jj = ((static_cast<int>(j) % f.n) + f.n) % f.n;
    return q[jj * f.n + ii];
  };
  return (1 - ay) * ((1 - ax) * at(fx, fy) + ax * at(fx + 1, fy)) +
         ay * ((1 - ax) * at(fx, fy + 1) + ax * at(fx + 1, fy + 1));
}

// The volume-weighted L1(rho) of a vp run at t = 1 against the mesh, relative to the mesh's mean,
// and the peak pressure within r < 0.02 of the centre (examples/common/centre.py's `peak`).
struct Score {
  double l1 = 0, peak = 0;
};

Score vp_orszag_tang(int n, double eta, const Field2D& mesh) {
  auto sim =
      test::quiet_sim("orszag_tang_2d", {"Scene.resolution=" + std::to_string(n), "MHD.scheme=vp",
                                         "MHD.resistivity=" + std::to_string(eta), "TimeIntegration.time_end=1"});
  while (sim->step()) {}
  const auto ds = sim->export_datasets();
  const auto &X = test::field(ds, "Coordinates"), &R = test::field(ds, "Density"), &M = test::field(ds, "Masses"),
             &U = test::field(ds, "InternalEnergy");
  double num = 0, vol = 0, mean = 0;
  Score s;
  for (double r : mesh.rho) mean += r / static_cast<double>(mesh.rho.size());
  for (std::size_t i = 0; i < X.rows; ++i) {
    const double x = X.f[3 * i], y = X.f[3 * i + 1], V = M.f[i] / R.f[i];
    num += V * std::fabs(R.f[i] - sample(mesh, mesh.rho, x, y));
    vol += V;
    if (std::hypot(x - 0.5, y - 0.5) < 0.02) s.peak = std::max(s.peak, (5.0 / 3.0 - 1) * R.f[i] * U.f[i]);
  }
  s.l1 = num / vol / mean;
  return s;
}

double mesh_peak(const Field2D& f) {
  double peak = 0;
  for (int j = 0; j < f.n; ++j)
    for (int i = 0; i < f.n; ++i)
      if (std::hypot((i + 0.5) / f.n - 0.5, (j + 0.5) / f.n - 0.5) < 0.02) peak = std::max(peak, f.P[j * f.n + i]);
  return peak;
}

}  // namespace

// The 128^2 mesh is within 0.029 in L1(rho) of the 512^2 one at eta = 1e-3, a third of vp's
// error at 64^2, and its centre peak (0.185) within 3 % of the 512^2 one (0.190): a fair judge.
// Measured: L1(rho) 0.152 (32^2), 0.083 (64^2), order 0.87; peak 0.146, 0.168 against 0.185
// (docs/vp.md's 0.144 at 32^2 is the run that also writes a snapshot at t = 0.5, which moves its
// steps). The bounds: L1 below 0.1 at 64^2 is the measured error with 20 % room, less than the
// ideal run's 0.106 there; an order above 0.6 leaves 0.27 to the order's spread over resolutions
// (0.74-0.89 from 32^2 to 256^2 against the 512^2 mesh). The same 64^2 vp run without the
// resistivity has a knot of 0.348 there (+88 %): the bound on the peak separates the two.
TEST_CASE("with a resolved resistivity vp converges to the mesh solution of Orszag-Tang and to its centre",
          "[validation][vp][resistive]") {
  const Field2D mesh = mesh_orszag_tang(128, kEta);
  const double pm = mesh_peak(mesh);
  const Score a = vp_orszag_tang(32, kEta, mesh), b = vp_orszag_tang(64, kEta, mesh);
  const Score ideal = vp_orszag_tang(64, 0, mesh);
  const double order = std::log2(a.l1 / b.l1);
  WARN("resistive OT (eta " << kEta << ") t = 1 against the 128^2 mesh: L1(rho) " << a.l1 << " (32^2), " << b.l1
                            << " (64^2), order " << order << "; centre peak " << a.peak << ", " << b.peak << " against "
                            << pm << "; ideal vp 64^2: L1 " << ideal.l1 << ", peak " << ideal.peak);
  CHECK(b.l1 < 0.1);
  CHECK(order > 0.6);
  CHECK(std::fabs(b.peak / pm - 1) < 0.15);
  CHECK(ideal.peak / pm - 1 > 0.5);
}
