// Hierarchical individual time steps: conservation with mixed bins, the limiter, and the
// Sedov-Taylor blast against its similarity solution in both stepping modes.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "harness.hpp"
#include "io/snapshot.hpp"
#include "time/simulation.hpp"
#include "time/timeline.hpp"

using namespace vpmhd;

namespace {

// Radius of the peak of the annulus-averaged density (200 bins to r = 0.5), refined by a
// parabola through the peak bin and its neighbours.
double shock_radius(const Simulation& sim) {
  const auto ds = sim.export_datasets();
  const auto& X = test::field(ds, "Coordinates");
  const auto& R = test::field(ds, "Density");
  const int nb = 200;
  std::vector<double> s(nb, 0.0), c(nb, 0.0);
  for (std::size_t i = 0; i < X.rows; ++i) {
    const double r = std::hypot(X.f[3 * i] - 0.5, X.f[3 * i + 1] - 0.5);
    const int k = static_cast<int>(r / 0.5 * nb);
    if (k < nb) {
      s[k] += R.f[i];
      c[k] += 1;
    }
  }
  int best = 1;
  for (int k = 1; k < nb - 1; ++k)
    if (c[k] > 0 && s[k] / c[k] > s[best] / std::max(c[best], 1.0)) best = k;
  const double y0 = s[best - 1] / std::max(c[best - 1], 1.0), y1 = s[best] / c[best],
               y2 = s[best + 1] / std::max(c[best + 1], 1.0);
  const double den = y0 - 2 * y1 + y2;
  const double off = den != 0 ? std::clamp(0.5 * (y0 - y2) / den, -0.5, 0.5) : 0.0;
  return (best + 0.5 + off) * 0.5 / nb;
}

}  // namespace

TEST_CASE("mixed time bins conserve mass momentum and energy to round-off", "[regression][timestep]") {
  struct Case {
    const char* scene;
    const char* hydro;
    const char* mhd;
    const char* vp_energy;
  };
  // The MHD runs are a magnetised blast; Powell and Dedner are off because their sources are
  // not conservative by design. vp and ep run with the paper's total energy, where every term
  // left conserves, and with the induction energy (the default), which moves E at each kick on
  // purpose: there mass and momentum are checked.
  std::vector<Case> cases{{"sedov_2d", "mfm", "none", "total"},
                          {"sedov_2d", "mfv", "none", "total"},
                          {"sedov_2d", "mfm", "direct", "total"},
                          {"sedov_2d", "mfv", "direct", "total"}};
  for (const char* mhd : {"vp", "ep"})
    for (const char* hydro : {"mfm", "mfv"})
      for (const char* energy : {"total", "induction"}) cases.push_back({"sedov_2d", hydro, mhd, energy});
  for (const Case& k : cases) {
    auto sim = test::quiet_sim(
        k.scene, {"Scene.resolution=48", std::string("Hydro.scheme=") + k.hydro, std::string("MHD.scheme=") + k.mhd,
                  "TimeIntegration.max_steps=100", "MHD.powell=false", "MHD.dedner=false", "MHD.B0=[0.02, 0.01, 0]",
                  std::string("MHD.vp_energy=") + k.vp_energy});
    sim->initialise();
    const Totals t0 = sim->totals();
    std::set<int> bins;
    while (sim->step()) {
      for (int b : sim->particles().bin) bins.insert(b);
    }
    const Totals t1 = sim->totals();
    double dp = 0, pscale = 0;
    for (int d = 0; d < 3; ++d) dp = std::max(dp, std::fabs(t1.momentum[d] - t0.momentum[d]));
    for (std::size_t i = 0; i < sim->particles().n; ++i)
      pscale += std::fabs(sim->particles().cons[i * sim->particles().n_cons + C_MOMX]);
    const double dm = std::fabs(t1.mass - t0.mass) / t0.mass,
                 de = std::fabs(t1.e_total() - t0.e_total()) / t0.e_total();
    INFO(k.scene << " " << k.hydro << " " << k.mhd << " " << k.vp_energy << ": " << bins.size()
                 << " bins occupied, mass " << dm << ", momentum " << dp / std::max(pscale, 1e-300) << ", energy "
                 << de);
    CHECK(sim->steps_done() == 100);
    CHECK(bins.size() >= 4);
    // Every exchange is added to one particle and banked by the other: only summation round-off.
    CHECK(dm < 1e-13);
    CHECK(dp < 1e-13 * std::max(pscale, 1.0));
    if (std::string(k.vp_energy) == "total") CHECK(de < 1e-13);
  }
}

TEST_CASE("the time-step limiter keeps neighbours within 2 bins on sedov_2d", "[regression][timestep]") {
  auto sim = test::quiet_sim("sedov_2d", {"Scene.resolution=64"});
  int worst = 0;
  while (sim->step()) worst = std::max(worst, sim->max_bin_gap());
  WARN("sedov_2d 64x64: largest neighbour bin gap at any evaluation " << worst << ", particles woken " << sim->woken());
  CHECK(worst <= 2);
  CHECK(sim->woken() > 0);  // the blast wave does wake particles on its way out
}

TEST_CASE("sedov_2d shock radius within 2 percent of Sedov-Taylor in both stepping modes", "[validation][timestep]") {
  // R = xi0 (E t^2 / rho)^(1/4) with xi0 = 1.15379 for nu = 2, gamma = 5/3 (examples/common/sedov.py,
  // which reproduces Kamm & Timmes' alpha = 0.5643).
  const double R_exact = 1.15379 * std::pow(0.1 * 0.1, 0.25);
  for (const char* global : {"false", "true"}) {
    auto sim = test::quiet_sim(
        "sedov_2d",
        {"Scene.resolution=256", std::string("TimeIntegration.global_step=") + global, "Snapshots.times=[]"});
    while (sim->step()) {}
    const double R = shock_radius(*sim);
    WARN("sedov_2d 256^2 global_step=" << global << ": R_shock " << R << ", exact " << R_exact << ", error "
                                       << (R - R_exact) / R_exact << ", updates " << sim->particle_updates()
                                       << ", wall " << sim->wall_seconds() << " s");
    CHECK(std::fabs(R - R_exact) / R_exact < 0.02);
  }
}

namespace {

// A circularly polarised Alfven wave (exact for any amplitude) along a periodic line sampled
// at uniform density with a spacing that varies smoothly by a factor 3, x = s + eps sin(2 pi s)
// / (2 pi) over a uniform s, so that the particles spread over 3 bins; after one crossing
// (t = 1, v_A = 1) the exact solution is the initial one. Returns the mean |B_y - B_y,exact|.
double alfven_error(int n, const char* hydro, bool global_step) {
  const double a = 0.1, k = 2 * M_PI, P = 1.0, gamma = 5.0 / 3.0, eps = 0.5;
  std::vector<double> xs, ms;
  for (int i = 0; i < n; ++i) {
    const double s = (i + 0.5) / n;
    xs.push_back(s + eps * std::sin(k * s) / k);
    ms.push_back((1 + eps * std::cos(k * s)) / n);  // rho dx/ds ds
  }
  io::SnapshotHeader h;
  h.dimension = 1;
  h.npart = static_cast<long long>(xs.size());
  const std::size_t N = xs.size();
  auto make = [&](const char* name, std::size_t cols) {
    return io::Dataset{name, N, cols, std::vector<double>(N * cols, 0.0), {}};
  };
  io::Dataset X = make("Coordinates", 3), V = make("Velocities", 3), M = make("Masses", 1), R = make("Density", 1),
              U = make("InternalEnergy", 1), B = make("MagneticField", 3);
  io::Dataset ID{"ParticleIDs", N, 1, {}, std::vector<long long>(N)};
  for (std::size_t i = 0; i < N; ++i) {
    const double x = xs[i];
    X.f[3 * i] = x;
    ID.i[i] = static_cast<long long>(i + 1);
    M.f[i] = ms[i];
    R.f[i] = 1;
    U.f[i] = P / (gamma - 1);
    B.f[3 * i] = 1;
    B.f[3 * i + 1] = a * std::sin(k * x);
    B.f[3 * i + 2] = a * std::cos(k * x);
    V.f[3 * i + 1] = -B.f[3 * i + 1];  // travelling along +B: dv = -dB / sqrt(rho)
    V.f[3 * i + 2] = -B.f[3 * i + 2];
  }
  const test::TempDir dir;
  const std::string path = (dir.path / "alfven.hdf5").string();
  io::write_snapshot(path, h, {X, V, M, R, U, B, ID}, {});
  auto sim = test::quiet_sim("ic_file", {"Scene.ic_file=" + path, "MHD.scheme=direct", std::string("Hydro.scheme=") + hydro,
                                         "Hydro.gamma=1.6666666666666667", "TimeIntegration.time_end=1",
                                         std::string("TimeIntegration.global_step=") + (global_step ? "true" : "false")});
  std::set<int> bins;
  sim->initialise();
  while (sim->step())
    for (int b : sim->particles().bin) bins.insert(b);
  if (!global_step) CHECK(bins.size() >= 3);
  const auto ds = sim->export_datasets();
  const auto& Xo = test::field(ds, "Coordinates");
  const auto& Bo = test::field(ds, "MagneticField");
  double e = 0;
  for (std::size_t i = 0; i < Xo.rows; ++i) e += std::fabs(Bo.f[3 * i + 1] - a * std::sin(k * Xo.f[3 * i]));
  return e / static_cast<double>(Xo.rows);
}

}  // namespace

TEST_CASE("an Alfven wave across a refined region converges at the same order with individual and global steps",
          "[validation][timestep]") {
  // Both modes run the same discretisation, so individual steps must give the global-step error
  // at every resolution, to the consistency issue's 2 % for Orszag-Tang (measured: 0.994-1.005
  // times the global-step error). The errors
  // approach a floor of about 5e-4 at 256 that neither the resolution, the slope limiters, Dedner
  // nor the Courant factor moves (measured, also on a uniform lattice), so the order over
  // 64 -> 256 is below 2 in both modes; it must be the same.
  for (const char* hydro : {"mfm", "mfv"}) {
    double eg[3], es[3];
    const int ns[3] = {64, 128, 256};
    for (int r = 0; r < 3; ++r) {
      eg[r] = alfven_error(ns[r], hydro, true);
      es[r] = alfven_error(ns[r], hydro, false);
      CHECK(es[r] < 1.02 * eg[r]);
    }
    const double pg = 0.5 * std::log2(eg[0] / eg[2]), ps = 0.5 * std::log2(es[0] / es[2]);
    WARN("Alfven wave, direct-" << hydro << ": L1(By) global " << eg[0] << " " << eg[1] << " " << eg[2] << " (order "
                                << pg << "), individual " << es[0] << " " << es[1] << " " << es[2] << " (order " << ps
                                << ")");
    CHECK(std::fabs(ps - pg) < 0.1);
  }
}

TEST_CASE("a particle's bin is the largest its wish and the current tick allow", "[unit][timestep]") {
  // The definition: lower the wished bin until its step length divides the tick (the steps of
  // bin b start on multiples of 2^b), checked against Timeline::bin_for over wishes spread over
  // all bins and ticks with every number of trailing zeros, and the bin a wish of exactly 2^k
  // ticks gets.
  const Timeline tl(0.0, 1.0, {});
  const double tick = tl.tick_size();
  std::mt19937_64 rng(7);
  long checked = 0, mismatches = 0;
  for (int k = 0; k <= Timeline::max_depth; ++k) {
    CHECK(tl.bin_for(std::ldexp(tick, k), 0) == k);
    for (int z = 0; z <= Timeline::max_depth; ++z) {
      // An odd multiple of 2^z inside the segment (z = max_depth: the segment's start).
      const std::uint64_t odd_below = std::uint64_t{1}
                                      << (Timeline::max_depth - 1 - std::min(z, Timeline::max_depth - 1));
      const std::int64_t at =
          z == Timeline::max_depth ? 0 : static_cast<std::int64_t>((2 * (rng() % odd_below) + 1) << z);
      const double dt = std::ldexp(tick, k) * (1.0 + 0.999 * std::uniform_real_distribution<double>()(rng));
      int want = std::min(Timeline::max_depth, k);
      while (want > 0 && at % (std::int64_t{1} << want) != 0) --want;
      mismatches += tl.bin_for(dt, at) != want;
      ++checked;
    }
  }
  INFO(checked << " wishes and ticks");
  CHECK(mismatches == 0);
  CHECK(tl.bin_for(0.5 * tick, 12) == 0);
  CHECK(tl.bin_for(0.0, 0) == 0);
}
