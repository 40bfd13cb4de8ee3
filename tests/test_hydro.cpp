// Godunov hydro on the task graph: conservation, Sod against the exact solution with its
// convergence order, thread-count independence, and rejection of bad parameters.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <sstream>

#include "config/params.hpp"
#include "harness.hpp"
#include "hydro/config.hpp"
#include "hydro/face.hpp"
#include "reference/exact_euler.hpp"
#include "time/simulation.hpp"

using namespace vpmhd;

namespace {

struct Drift {
  double mass, mom, energy;
};

Drift conservation_run(int dim, const std::string& scheme, int res, int steps) {
  auto sim =
      test::quiet_sim("uniform", {"Scene.dimension=" + std::to_string(dim), "Scene.resolution=" + std::to_string(res),
                                  "Hydro.scheme=" + scheme, "Scene.perturbation=0.3",
                                  "TimeIntegration.max_steps=" + std::to_string(steps)});
  sim->initialise();
  const Totals t0 = sim->totals();
  double pscale = 0;  // momentum scale: sum of |m v|
  {
    const auto& p = sim->particles();
    for (std::size_t i = 0; i < p.n; ++i)
      for (int d = 0; d < 3; ++d) pscale += std::fabs(p.cons[i * p.n_cons + C_MOMX + d]);
  }
  while (sim->step()) {}
  REQUIRE(sim->steps_done() == steps);
  const Totals t1 = sim->totals();
  double dp = 0;
  for (int d = 0; d < 3; ++d) dp = std::max(dp, std::fabs(t1.momentum[d] - t0.momentum[d]));
  return {std::fabs(t1.mass - t0.mass) / t0.mass, dp / pscale, std::fabs(t1.e_total() - t0.e_total()) / t0.e_total()};
}

double sod_l1(int res) {
  auto sim = test::quiet_sim("sod_1d", {"Scene.resolution=" + std::to_string(res)});
  while (sim->step()) {}
  REQUIRE(sim->time() == Approx(0.2).epsilon(1e-15));
  const reference::ExactRiemann ex(1.0, 0.0, 1.0, 0.125, 0.0, 0.1, 1.4);
  const auto ds = sim->export_datasets();
  const auto& X = ds[0];  // Coordinates
  const auto& R = ds[3];  // Density
  REQUIRE(X.name == "Coordinates");
  REQUIRE(R.name == "Density");
  double l1 = 0;
  int n = 0;
  for (std::size_t i = 0; i < X.rows; ++i) {
    const double x = X.f[3 * i];
    if (x < 0.5 || x > 1.5) continue;
    l1 += std::fabs(R.f[i] - ex.rho((x - 1.0) / 0.2));
    ++n;
  }
  return l1 / n;
}

}  // namespace

TEST_CASE("mass momentum and energy are conserved to round-off over 50 steps", "[regression][hydro]") {
  for (int dim : {2, 3})
    for (const char* scheme : {"mfm", "mfv"}) {
      const Drift d = conservation_run(dim, scheme, dim == 2 ? 24 : 10, 50);
      INFO(dim << "D " << scheme << ": mass " << d.mass << ", momentum " << d.mom << ", energy " << d.energy);
      // Pairwise antisymmetric fluxes: only summation round-off, ~N * 1e-16 relative.
      CHECK(d.mass < 1e-13);
      CHECK(d.mom < 1e-13);
      CHECK(d.energy < 1e-13);
    }
}

TEST_CASE("sod_1d: L1(rho) against the exact solution and its convergence", "[validation][hydro]") {
  const double e1 = sod_l1(100), e2 = sod_l1(200), e3 = sod_l1(400);
  const double order = std::log2(e1 / e3) / 2.0;
  INFO("L1(rho) at 100/200/400: " << e1 << " " << e2 << " " << e3 << ", order " << order);
  WARN("sod_1d L1(rho) at 100/200/400 particles per unit length: " << e1 << " " << e2 << " " << e3
                                                                   << ", measured order " << order);
  // Shock-capturing schemes converge at first order in L1 on discontinuous solutions; the
  // bounds leave ~30% room over the measured errors (see docs/accuracy.md).
  CHECK(e3 < 0.008);
  CHECK(e2 < e1);
  CHECK(e3 < e2);
  CHECK(order > 0.6);
}

TEST_CASE("1 and 2 threads agree after 20 steps", "[regression][tasks]") {
  auto run = [](int threads) {
    auto sim = test::quiet_sim("gresho_2d", {"Scene.resolution=48", "TimeIntegration.max_steps=20",
                                             "Runtime.threads=" + std::to_string(threads), "Runtime.task_size=64"});
    while (sim->step()) {}
    return sim->export_datasets();
  };
  const auto a = run(1), b = run(2);
  double worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    for (std::size_t i = 0; i < a[k].f.size(); ++i)
      worst = std::max(worst, std::fabs(a[k].f[i] - b[k].f[i]) / std::max(1.0, std::fabs(a[k].f[i])));
  INFO("largest relative difference " << worst);
  // Conflict chains fix the summation order, so the runs are bitwise identical; 1e-10 is the
  // issue's bound.
  CHECK(worst <= 1e-10);
  CHECK(worst == 0.0);
}

TEST_CASE("bad parameters exit with status 2 and name the key", "[unit][cli]") {
  test::TempDir dir;
  auto run = [&](const std::string& yaml, std::string& err_text) {
    const std::string f = dir.write("p.yml", yaml);
    std::ostringstream out, err;
    const int rc = app::main_with_args({"check", f}, out, err);
    err_text = err.str();
    return rc;
  };
  std::string e;
  CHECK(run("Scene:\n  name: sod_1d\nHydro:\n  shceme: mfm\n", e) == 2);
  CHECK_THAT(e, Catch::Contains("Hydro.shceme") && Catch::Contains("p.yml:4"));
  CHECK(run("Scene:\n  name: sod_1d\nTimeIntegration:\n  cfl: fast\n", e) == 2);
  CHECK_THAT(e, Catch::Contains("TimeIntegration.cfl"));
  CHECK(run("Scene:\n  name: sod_1d\nTimeIntegration:\n  cfl: 7\n", e) == 2);
  CHECK_THAT(e, Catch::Contains("TimeIntegration.cfl") && Catch::Contains("range"));
  CHECK(run("Scene:\n  name: sod_1d\nHydro:\n  scheme: sph\n", e) == 2);
  CHECK_THAT(e, Catch::Contains("mfm, mfv"));
  // Values only the scheme setup can judge are named by `check` too.
  CHECK(run("Scene:\n  name: sod_1d\nMHD:\n  dedner_cr: -0.5\n", e) == 2);
  CHECK_THAT(e, Catch::Contains("MHD.dedner_cr"));
  CHECK(run("Scene:\n  name: sod_1d\nHydro:\n  slope_limiter_beta: -0.5\n", e) == 2);
  CHECK_THAT(e, Catch::Contains("Hydro.slope_limiter_beta"));
  CHECK(run("Scene:\n  name: sod_1d\n", e) == 0);
  std::ostringstream out, err;
  CHECK(app::main_with_args({"run", (dir.path / "missing.yml").string()}, out, err) == 2);
  CHECK_THAT(err.str(), Catch::Contains("missing.yml"));
}

// GIZMO's limiter constants (Hopkins 2015, Sec. 2.4; its MHD code's a_limiter = 0.25 and
// fac_meddev = 0.375) are the defaults in 2D and 3D, where 1D keeps beta = 1; vp and ep keep B's
// reach at 1 (docs/accuracy.md, "The slope limiters against GIZMO's figures"). The expected
// values are the limiter's formula evaluated by hand.
TEST_CASE("the slope limiters take GIZMO's constants by default and B's reach from the scheme", "[unit][hydro]") {
  auto cfg = [](std::vector<std::string> sets) { return physics_from_params(config::Params::load("", sets), 2); };
  const PhysicsConfig d = cfg({});
  CHECK(d.beta == 2.0);
  CHECK(physics_from_params(config::Params::load("", {}), 3).beta == 2.0);
  CHECK(physics_from_params(config::Params::load("", {}), 1).beta == 1.0);
  CHECK(physics_from_params(config::Params::load("", {"Hydro.slope_limiter_beta=2"}), 1).beta == 2.0);
  CHECK(d.pairwise_midpoint == 0.375);
  CHECK(cfg({"MHD.scheme=direct"}).beta_B == 2.0);
  CHECK(cfg({"MHD.scheme=cg"}).beta_B == 2.0);
  CHECK(cfg({"MHD.scheme=vp"}).beta_B == 1.0);
  CHECK(cfg({"MHD.scheme=ep"}).beta_B == 1.0);
  CHECK(cfg({"MHD.scheme=vp", "Hydro.slope_limiter_beta=0.5"}).beta_B == 0.5);
  CHECK(cfg({"MHD.scheme=vp", "Hydro.slope_limiter_beta=0"}).beta_B == 0.0);
  CHECK(cfg({"MHD.scheme=vp", "MHD.field_slope_limiter_beta=2"}).beta_B == 2.0);
  CHECK(cfg({"MHD.scheme=direct", "MHD.field_slope_limiter_beta=0.25"}).beta_B == 0.25);
  // Between -1 and 0 is neither the automatic choice nor a reach.
  CHECK_THROWS_AS(cfg({"Hydro.slope_limiter_beta=-0.5"}), config::ParamError);
  CHECK_THROWS_AS(cfg({"MHD.field_slope_limiter_beta=-0.5"}), config::ParamError);
  // Dedner's damping: the paper's 0.03 for direct and cg, 0.2 for vp and ep, whose psi corrects
  // only the face's normal field (docs/vp.md, "Dedner's damping and the smoothing's support").
  CHECK(cfg({"MHD.scheme=direct"}).cr == 0.03);
  CHECK(cfg({"MHD.scheme=cg"}).cr == 0.03);
  CHECK(cfg({"MHD.scheme=vp"}).cr == 0.2);
  CHECK(cfg({"MHD.scheme=ep"}).cr == 0.2);
  CHECK(cfg({"MHD.scheme=vp", "MHD.dedner_cr=0.03"}).cr == 0.03);
  CHECK(cfg({"MHD.scheme=vp"}).vp_smoothing_length == 0.95);
  CHECK_THROWS_AS(cfg({"MHD.dedner_cr=-0.5"}), config::ParamError);

  // qi = 1, qj = 2: i's face value may pass the mean 1.5 by 0.375 of the jump, and undershoot
  // qmin by at most half of it; j's side mirrors that.
  const double m = 0.375;
  CHECK(pairwise_limit(3.0, 1.0, 2.0, false, m) == Approx(1.875).epsilon(1e-15));
  CHECK(pairwise_limit(1.7, 1.0, 2.0, false, m) == 1.7);
  CHECK(pairwise_limit(-5.0, 1.0, 2.0, false, m) == Approx(0.5).epsilon(1e-15));
  CHECK(pairwise_limit(0.0, 2.0, 1.0, false, m) == Approx(1.125).epsilon(1e-15));
  CHECK(pairwise_limit(9.0, 2.0, 1.0, false, m) == Approx(2.5).epsilon(1e-15));
  CHECK(pairwise_limit(3.0, 1.0, 2.0, false, 0.25) == Approx(1.75).epsilon(1e-15));
  // A positive quantity keeps its sign: the floor becomes qmin^2 / (qmin + dq/2) = 0.01 / 0.55.
  CHECK(pairwise_limit(-1.0, 0.1, 1.0, true, m) == Approx(0.01 / 0.55).epsilon(1e-14));
  CHECK(pairwise_limit(-1.0, 0.1, 1.0, false, m) == Approx(0.1 - 0.45).epsilon(1e-14));
}
