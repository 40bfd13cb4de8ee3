// The axisymmetric shearing box (docs/shearing_box.md): its equilibrium, the epicycle of a
// uniform radial flow with particles wrapped across x, what it conserves, and the growth rate of
// the magnetorotational instability against linear ideal-MRI theory.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "harness.hpp"
#include "scenes/mri.hpp"

using namespace vpmhd;

namespace {

// Every particle's velocity, relative to the shear flow, and pressure.
struct Relative {
  std::vector<double> vx, vy, dvz, P;
};
Relative relative_state(const Simulation& sim) {
  const Particles& p = sim.particles();
  const ShearingBox& sb = sim.box().shear;
  Relative r;
  for (std::size_t i = 0; i < p.n; ++i) {
    r.vx.push_back(p.v[0][i]);
    r.vy.push_back(p.v[1][i]);
    r.dvz.push_back(p.v[2][i] + sb.shear_rate() * sb.x_of(p.x[0][i]));
    r.P.push_back(p.prim[i * p.n_prim + W_P]);
  }
  return r;
}
double spread(const std::vector<double>& a) {
  const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
  return *hi - *lo;
}
double mean(const std::vector<double>& a) {
  double s = 0;
  for (double x : a) s += x;
  return s / static_cast<double>(a.size());
}

std::vector<std::string> hydro_box(double U) {
  return {"MHD.scheme=none",
          "Scene.B0=0",
          "Scene.perturbation=0",
          "Scene.resolution=32",
          "Runtime.task_size=16",
          "Runtime.threads=1",
          "Scene.velocity=[" + std::to_string(U) + ", 0, 0]",
          "Snapshots.times=[]"};
}

}  // namespace

TEST_CASE("the shearing box holds its equilibrium to round-off", "[regression][shearing_box]") {
  auto sim = test::quiet_sim("mri_2d_netflux", hydro_box(0.0));
  const Relative r0 = relative_state(*sim);
  for (int s = 0; s < 100; ++s) sim->step();
  const Relative r = relative_state(*sim);
  WARN("shearing box equilibrium, 32^2, 100 steps: spread of v_x " << spread(r.vx) << ", v_y " << spread(r.vy)
                                                                   << ", v_z + q Omega x " << spread(r.dvz) << ", P "
                                                                   << spread(r.P) - spread(r0.P));
  // v = -q Omega x z^ on a uniform lattice at rho = P = 1: every change is round-off of O(1) terms.
  for (const auto* a : {&r.vx, &r.vy, &r.dvz}) CHECK(std::fabs(*std::max_element(a->begin(), a->end())) < 1e-13);
  CHECK(spread(r.P) < 1e-13);
}

TEST_CASE("a uniform radial flow in the shearing box is one epicycle, across the x boundary",
          "[regression][shearing_box]") {
  const double U = 0.2;
  auto sim = test::quiet_sim("mri_2d_netflux", hydro_box(U));
  std::vector<double> x0(sim->particles().n);
  sim->initialise();
  for (std::size_t i = 0; i < x0.size(); ++i) x0[sim->particles().id[i] - 1] = sim->particles().x[0][i];
  for (int s = 0; s < 100; ++s) sim->step();
  const Particles& p = sim->particles();
  long wrapped = 0;
  for (std::size_t i = 0; i < p.n; ++i) wrapped += p.x[0][i] < x0[p.id[i] - 1] - 0.5;
  const Relative r = relative_state(*sim);
  const double t = sim->time(), dt = sim->dt_last();
  // kappa^2 = 2 (2 - q) Omega^2 = 1: v_x = U cos t, v_z + q Omega x = -U sin(t) / 2.
  const double ex = mean(r.vx) - U * std::cos(t), ez = mean(r.dvz) + 0.5 * U * std::sin(t);
  WARN("epicycle, 32^2, 100 steps to t = " << t << ": " << wrapped << " particles wrapped; spread of v_x "
                                           << spread(r.vx) << ", v_z + q Omega x " << spread(r.dvz) << ", P "
                                           << spread(r.P) << "; mean against the epicycle " << ex << ", " << ez);
  CHECK(wrapped >= 32);  // at least a column of the lattice crossed x = L_x
  // A uniform flow stays uniform: every particle, wrapped or not, on the same state to round-off.
  CHECK(spread(r.vx) < 1e-13);
  CHECK(spread(r.dvz) < 1e-13);
  CHECK(spread(r.vy) < 1e-13);
  CHECK(spread(r.P) < 1e-13);
  // The KDK leapfrog with the velocity-dependent Coriolis term is second order: its error after
  // time t is bounded by U (kappa dt)^2 kappa t, twice that for the start-up half step.
  const double bound = 2 * U * dt * dt * t;
  CHECK(std::fabs(ex) < bound);
  CHECK(std::fabs(ez) < bound);
}

namespace {

// |sum_j V_j B_x,j exp(-i k y_j)|: the amplitude of the channel mode of vertical wavenumber k.
double channel_amplitude(const Simulation& sim, double k) {
  const auto ds = sim.export_datasets();
  const auto& x = test::field(ds, "Coordinates").f;
  const auto& B = test::field(ds, "MagneticField").f;
  const auto& V = test::field(ds, "Volume").f;
  std::complex<double> a = 0;
  for (std::size_t i = 0; i < V.size(); ++i)
    a += V[i] * B[3 * i] * std::exp(std::complex<double>(0, -k * x[3 * i + 1]));
  return std::abs(a);
}

// The least-squares slope of ln a against t.
double fitted_rate(const std::vector<double>& t, const std::vector<double>& a) {
  double st = 0, sl = 0, stt = 0, stl = 0;
  const double n = static_cast<double>(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double l = std::log(a[i]);
    st += t[i];
    sl += l;
    stt += t[i] * t[i];
    stl += t[i] * l;
  }
  return (n * stl - st * sl) / (n * stt - st * st);
}

}  // namespace

// The scene's numerics (Wendland C4, no per-particle slope limiter; docs/shearing_box.md) are
// what lets 16 particles per wavelength reach the linear rate: with the shock tests' cubic spline
// and limiter every scheme is more than 5 % short at 64 (vp -13 %, direct and cg -39 %). The fit
// stops at t = 1: on a perfect lattice a grid-scale mode (vertical wavenumber N/2 - 4) grows from
// round-off and reaches the channel mode's amplitude near t = 1.5, with or without the sources.
TEST_CASE("the MRI channel mode grows at the rate of linear ideal-MRI theory (vp, direct, cg at 64x64)",
          "[validation][shearing_box][mri]") {
  const double T = 1.0;
  for (const std::string scheme : {"vp", "direct", "cg"}) {
    auto sim = test::quiet_sim(
        "mri_2d_netflux", {"MHD.scheme=" + scheme, "Scene.resolution=64", "Scene.perturbation=0", "Scene.eps_p=1e-4",
                           "TimeIntegration.time_end=" + std::to_string(T), "Snapshots.times=[]", "Runtime.threads=2"});
    sim->initialise();
    const double B0 = mri_b0(4), k = 8 * std::numbers::pi;
    const double theory = mri_growth_rate(sim->box().shear, k, B0);
    const double py0 = sim->totals().momentum[1], m0 = sim->totals().mass;
    std::vector<double> t, a;
    double next = 0.25;
    for (bool more = true; more;) {
      more = sim->step();
      if (sim->time() >= next - 1e-12) {
        t.push_back(sim->time());
        a.push_back(channel_amplitude(*sim, k));
        next += 0.25;
      }
    }
    const double rate = fitted_rate(t, a);
    const double dpy = sim->totals().momentum[1] - py0, dm = sim->totals().mass - m0;
    WARN("mri_2d_netflux " << scheme << ", 64^2, m = 4 channel mode, t in [0.25, " << T << "]: fitted growth rate "
                           << rate << ", theory " << theory << " (" << 100 * (rate / theory - 1)
                           << " %); change of mass " << dm << ", vertical momentum " << dpy);
    CHECK(t.size() == 4);
    CHECK(theory == Approx(0.75).epsilon(1e-12));  // B0 = sqrt(15)/(8 pi m) makes m = 4 the fastest mode
    CHECK(rate == Approx(theory).epsilon(0.05));
    CHECK(std::fabs(dm) < 1e-14);
    CHECK(std::fabs(dpy) < 1e-14);
  }
}

namespace {

// The largest deviation of B_z from its mean over each lattice row, over the largest |B_z|: the
// channel mode does not depend on x, so every deviation is the boundary's error.
double row_deviation(const Simulation& sim, int n) {
  const Particles& p = sim.particles();
  std::vector<double> sum(n, 0.0), cnt(n, 0.0);
  auto row = [&](std::size_t i) { return static_cast<int>(std::lround((p.x[1][i] - sim.box().lo[1]) * n - 0.5)) % n; };
  double bmax = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    const double bz = p.prim[i * p.n_prim + W_BZ];
    sum[row(i)] += bz;
    cnt[row(i)] += 1;
    bmax = std::max(bmax, std::fabs(bz));
  }
  double dev = 0;
  for (std::size_t i = 0; i < p.n; ++i)
    dev = std::max(dev, std::fabs(p.prim[i * p.n_prim + W_BZ] - sum[row(i)] / cnt[row(i)]));
  return dev / bmax;
}

double channel_row_deviation(const std::string& gauge) {
  auto sim =
      test::quiet_sim("mri_2d_netflux", {"MHD.scheme=vp", "Scene.resolution=64", "Scene.slab_layers=16",
                                         "Scene.perturbation=0", "Scene.eps_p=1e-4", "ShearingBox.gauge=" + gauge,
                                         "TimeIntegration.time_end=0.5", "Snapshots.times=[]", "Runtime.threads=1"});
  while (sim->step()) {}
  return row_deviation(*sim, 64);
}

}  // namespace

TEST_CASE("the periodic gauge keeps A periodic: the channel mode's B_z stays x-independent",
          "[regression][shearing_box]") {
  const double periodic = channel_row_deviation("periodic"), paper = channel_row_deviation("paper");
  WARN("channel mode, vp 64 x 16 layers, t = 0.5: max |B_z - row mean| / max |B_z| = "
       << periodic << " (periodic gauge), " << paper << " (the paper's A1(x) = -A1(x + L))");
  // Periodic A': nothing distinguishes a particle at the boundary, so B_z is the same along every
  // row up to round-off of the O(1) shear terms. The paper's extension flips the x-independent part
  // of A'_x across the boundary, an O(1) error of B_z next to it.
  CHECK(periodic < 1e-9);
  CHECK(paper > 1e-2);
}
