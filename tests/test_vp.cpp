// The vector-potential scheme (the paper's Sec. 2.1, 3.2): discrete div curl A, smoothing of a
// uniform field, mean-field boxes, Brio-Wu Bx, field-loop energy, long runs, 2D vs 3D slab.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>
#include <sstream>

#include "app/cli.hpp"
#include "harness.hpp"
#include "io/snapshot.hpp"
#include "mhd/vp/scheme.hpp"
#include "time/simulation.hpp"

using namespace vpmhd;

namespace {

// Eq. 9 gradients of n_fields fields stored in prim slots 0..n_fields-1 (limiter off).
template <int Dim>
void eq9_gradients(test::MeshlessSetup<Dim>& s) {
  Particles& p = s.p;
  s.cfg.beta = s.cfg.beta_B = 0;
  auto P = s.passes();
  std::fill(p.T.begin(), p.T.end(), 0.0);
  std::fill(p.grad.begin(), p.grad.end(), 0.0);
  std::fill(p.rmax.begin(), p.rmax.end(), 0.0);
  s.all_tasks([&](int c) { P.gradient_self(c); }, [&](const CellPair& pr) { P.gradient_pair(pr); });
  for (std::size_t i = 0; i < p.n; ++i) P.finish_gradients(static_cast<int>(i));
}

// max over particles of h |div curl A| / |curl A|, both operators by Eq. 9, for a periodic A.
template <int Dim>
double div_curl(double jitter) {
  auto parts = test::disordered_set<Dim>(Dim == 2 ? 32 : 14, jitter, 5, default_neighbours<Dim>());
  test::MeshlessSetup<Dim> s(std::move(parts));
  s.density_and_h();
  Particles& p = s.p;
  p.n_prim = N_PRIM_HYDRO;
  p.n_grad = N_PRIM_HYDRO;
  p.prim.assign(p.n * p.n_prim, 0.0);
  p.grad.assign(p.n * p.n_grad * 3, 0.0);
  p.gmin.assign(p.n * p.n_grad, 0.0);
  p.gmax.assign(p.n * p.n_grad, 0.0);
  constexpr double tp = 2 * std::numbers::pi;
  for (std::size_t i = 0; i < p.n; ++i) {
    const double x = p.x[0][i], y = p.x[1][i], z = Dim > 2 ? p.x[2][i] : 0.0;
    p.prim[i * p.n_prim + 0] = Dim > 2 ? std::sin(tp * y) * std::cos(tp * z) : 0.0;        // A_x
    p.prim[i * p.n_prim + 1] = Dim > 2 ? std::cos(tp * x + 0.3) * std::sin(tp * z) : 0.0;  // A_y
    p.prim[i * p.n_prim + 2] = std::cos(tp * y) + 0.5 * std::sin(2 * tp * x);              // A_z
  }
  eq9_gradients<Dim>(s);
  std::vector<double> B(3 * p.n);
  auto g = [&](std::size_t i, int f, int d) { return p.grad[(i * p.n_grad + f) * 3 + d]; };
  for (std::size_t i = 0; i < p.n; ++i) {
    B[3 * i + 0] = g(i, 2, 1) - (Dim > 2 ? g(i, 1, 2) : 0.0);
    B[3 * i + 1] = (Dim > 2 ? g(i, 0, 2) : 0.0) - g(i, 2, 0);
    B[3 * i + 2] = g(i, 1, 0) - g(i, 0, 1);
  }
  for (std::size_t i = 0; i < p.n; ++i)
    for (int d = 0; d < 3; ++d) p.prim[i * p.n_prim + d] = B[3 * i + d];
  eq9_gradients<Dim>(s);
  double worst = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    double div = 0;
    for (int d = 0; d < Dim; ++d) div += g(i, d, d);
    const double b = std::sqrt(B[3 * i] * B[3 * i] + B[3 * i + 1] * B[3 * i + 1] + B[3 * i + 2] * B[3 * i + 2]);
    worst = std::max(worst, p.h[i] * std::fabs(div) / std::max(b, 1e-12));
  }
  return worst;
}

double max_dbx(const std::string& scene, const std::string& scheme, int res) {
  auto sim = test::quiet_sim(scene, {"MHD.scheme=" + scheme, "Scene.resolution=" + std::to_string(res)});
  while (sim->step()) {}
  const auto ds = sim->export_datasets();
  const auto& B = test::field(ds, "MagneticField");
  double m = 0;
  for (std::size_t i = 0; i < B.rows; ++i) m = std::max(m, std::fabs(B.f[3 * i] - 0.75));
  return m;
}

// The density of a lattice scene by lattice index (IDs are 1 + ix + n iy).
std::vector<double> density_by_lattice_index(const Simulation& sim) {
  const auto ds = sim.export_datasets();
  const auto& R = test::field(ds, "Density");
  const auto& ID = test::field(ds, "ParticleIDs");
  std::vector<double> rho(R.rows);
  for (std::size_t i = 0; i < R.rows; ++i) rho[static_cast<std::size_t>(ID.i[i] - 1)] = R.f[i];
  return rho;
}

// max |rho(x) - rho(1 - x)| / rho(x) on an n x n lattice: Orszag-Tang's point symmetry.
double point_asymmetry(const std::vector<double>& rho, int n) {
  double sym = 0;
  for (int k = 0; k < n * n; ++k) {
    const int ix = k % n, iy = k / n, mk = (n - 1 - ix) + (n - 1 - iy) * n;
    sym = std::max(sym, std::fabs(rho[k] - rho[mk]) / rho[k]);
  }
  return sym;
}

}  // namespace

TEST_CASE("discrete div of the discrete curl of A", "[unit][vp]") {
  const double lat2 = div_curl<2>(0.0), dis2 = div_curl<2>(0.4);
  const double lat3 = div_curl<3>(0.0), dis3 = div_curl<3>(0.4);
  WARN("max h|div curl A|/|curl A|: 2D lattice " << lat2 << ", 2D disordered " << dis2 << ", 3D lattice " << lat3
                                                 << ", 3D disordered " << dis3);
  // On a lattice every particle has the same T, the two Eq. 9 operators commute, and div curl
  // vanishes to round-off (measured ~3e-10 after two gradients of O(10) values over h ~ 0.08).
  CHECK(lat2 < 1e-9);
  CHECK(lat3 < 1e-9);
  // On a disordered set T varies from particle to particle and the operators do not commute:
  // div curl A is O(1) there (measured 0.86 in 2D, 3.1 in 3D at jitter 0.4), so the paper's
  // "discrete div B = 0" holds for lattices only (docs/vp.md). The bounds pin that it is O(1)
  // there and stays so: a factor 3 either side of the measured values.
  CHECK(dis2 > 0.86 / 3);
  CHECK(dis2 < 0.86 * 3);
  CHECK(dis3 > 3.1 / 3);
  CHECK(dis3 < 3.1 * 3);
}

TEST_CASE("smoothing reproduces a uniform field and a mean field stays uniform with moving particles",
          "[regression][vp]") {
  const double B0[3] = {0.3, -0.2, 0.1};
  auto worst = [&](const Simulation& sim) {
    const auto ds = sim.export_datasets();
    const auto& B = test::field(ds, "MagneticField");
    double w = 0;
    for (std::size_t i = 0; i < B.rows; ++i)
      for (int d = 0; d < 3; ++d) w = std::max(w, std::fabs(B.f[3 * i + d] - B0[d]));
    return w;
  };
  for (const char* scheme : {"vp", "ep"})
    for (int dim : {2, 3}) {
      const std::string res = "Scene.resolution=" + std::to_string(dim == 2 ? 24 : 10);
      const std::string common[] = {"MHD.scheme=" + std::string(scheme), "Scene.dimension=" + std::to_string(dim), res,
                                    "MHD.B0=[0.3, -0.2, 0.1]"};
      // (a) a disordered set: the normalised convolution of Eq. 20 returns a uniform B_d exactly,
      // with either weighting of MHD.vp_smoothing_weights.
      auto a = test::quiet_sim("uniform", {common[0], common[1], common[2], common[3], "Scene.perturbation=0.3"});
      a->initialise();
      auto k = test::quiet_sim("uniform", {common[0], common[1], common[2], common[3], "Scene.perturbation=0.3",
                                           "MHD.vp_smoothing_weights=kernel"});
      k->initialise();
      // (b) a lattice moving through the periodic boundaries: A' changes by the same v x B0 dt on
      // every particle, so B stays B0 with no artefact where particles wrap around.
      auto b = test::quiet_sim("uniform", {common[0], common[1], common[2], common[3], "Scene.perturbation=0",
                                           "Scene.velocity=[0.7, -0.4, 0.25]", "TimeIntegration.max_steps=40"});
      b->initialise();
      while (b->step()) {}
      const double wa = worst(*a), wk = worst(*k), wb = worst(*b);
      INFO(scheme << " " << dim << "D: max |B - B0| disordered at t=0 " << wa << " (kernel weights " << wk
                  << "), moving lattice after 40 steps " << wb << " (t=" << b->time() << ")");
      CHECK(wa < 1e-14);  // a few ulps of |B0|
      CHECK(wk < 1e-14);
      CHECK(wb < 1e-12);  // round-off accumulated over 40 steps
    }
}

TEST_CASE("Brio-Wu: vp keeps Bx = 0.75 far better than direct", "[validation][vp]") {
  const double d1 = max_dbx("brio_wu_1d", "direct", 224), v1 = max_dbx("brio_wu_1d", "vp", 224);
  const double d2 = max_dbx("brio_wu", "direct", 64), v2 = max_dbx("brio_wu", "vp", 64);
  WARN("max|Bx-0.75|: 1D direct " << d1 << ", vp " << v1 << "; 2D (res 64) direct " << d2 << ", vp " << v2
                                  << ", factor 2D " << d2 / std::max(v2, 1e-300));
  // In 1D B_x is the mean field itself under vp: round-off.
  CHECK(v1 < 1e-12);
  CHECK(d1 > 0.05);
  // In 2D B_x = 0.75 + dA'_z/dy, which the smoothing keeps near zero: measured factor 143
  // (docs/vp.md); the bound asks for half of it.
  CHECK(v2 < d2 / 70);
}

TEST_CASE("field_loop_2d at 128x64: vp keeps more magnetic energy than direct and cg", "[validation][vp]") {
  auto fraction = [](const std::string& scheme) {
    auto sim = test::quiet_sim("field_loop_2d", {"MHD.scheme=" + scheme, "Scene.resolution=64", "Snapshots.times=[]"});
    while (sim->step()) {}
    REQUIRE(sim->time() == Approx(2.0).epsilon(1e-15));
    const double analytic = 0.5 * 1e-6 * std::numbers::pi * 0.09;  // (1/2) A0^2 pi R^2
    return sim->totals().e_mag / analytic;
  };
  const double vp = fraction("vp"), direct = fraction("direct"), cg = fraction("cg");
  WARN("field loop E_mag(t=2)/E_mag,analytic(0): vp " << vp << ", direct " << direct << ", cg " << cg);
  CHECK(vp > direct);
  CHECK(vp > cg);
  CHECK(vp > 0.9);  // measured 0.925: the smoothing's loss at t=0; advection then loses nothing
}

TEST_CASE("vp runs: Orszag-Tang 2D to t=1 and 3D to t=0.5 with energy bounded", "[regression][vp][long]") {
  auto run = [](const std::string& scene, std::vector<std::string> sets) {
    auto sim = test::quiet_sim(scene, std::move(sets));
    sim->initialise();
    const double e0 = sim->totals().e_total();
    while (sim->step()) {}
    return std::fabs(sim->totals().e_total() - e0) / e0;
  };
  auto both = [&](const std::string& energy) {
    return std::make_pair(run("orszag_tang_2d", {"MHD.scheme=vp", "MHD.vp_energy=" + energy, "Scene.resolution=64",
                                                 "TimeIntegration.time_end=1.0", "Snapshots.times=[]"}),
                          run("orszag_tang_3d", {"MHD.scheme=vp", "MHD.vp_energy=" + energy, "Scene.resolution=16",
                                                 "TimeIntegration.time_end=0.5", "Snapshots.times=[]"}));
  };
  const auto [e2, e3] = both("total");
  const auto [i2, i3] = both("induction");
  WARN("vp energy change, total energy: OT 2D 64^2 t=1 " << e2 << ", OT 3D 16^3 t=0.5 " << e3
                                                         << "; induction energy: " << i2 << ", " << i3);
  // With the total energy Powell's term is the only non-conservative one; with the induction
  // energy the energy moved at the kicks adds to it (docs/vp.md, "The thermal energy"). Bounds
  // ~30% over the measured values (1.9 %, 0.84 %; 2.0 %, 1.6 %).
  CHECK(e2 < 0.025);
  CHECK(e3 < 0.011);
  CHECK(i2 < 0.026);
  CHECK(i3 < 0.021);
}

// A uniform periodic line whose field energy is eight times the thermal one (beta 0.13, the
// state between Brio-Wu's slow shock and its fast rarefaction), perturbed by 2 % in the lattice,
// the velocity and the pressure. The face solves exchange energy as if the particle's field
// followed the induction they compute; a field rebuilt from A's kernel gradients does not follow
// it at the particle scale, and with the total energy the difference becomes a checkerboard in
// the pressure that grows (docs/vp.md, "The thermal energy"). direct and vp with the induction
// energy damp it.
TEST_CASE("a low-beta line keeps its pressure smooth with vp's induction energy", "[regression][vp]") {
  // mean over neighbours |P_k - (P_k-1 + P_k+1)/2| / mean P, along the line
  auto checker = [](const Simulation& sim) {
    const auto ds = sim.export_datasets();
    const auto& X = test::field(ds, "Coordinates").f;
    const auto& P = test::field(ds, "Pressure").f;
    std::vector<std::size_t> o(P.size());
    std::iota(o.begin(), o.end(), 0);
    std::sort(o.begin(), o.end(), [&](std::size_t a, std::size_t b) { return X[3 * a] < X[3 * b]; });
    double s = 0, m = 0;
    for (std::size_t k = 1; k + 1 < o.size(); ++k) {
      s += std::fabs(P[o[k]] - 0.5 * (P[o[k - 1]] + P[o[k + 1]]));
      m += P[o[k]];
    }
    return s / m;
  };
  auto run = [&](std::vector<std::string> sets) {
    sets.insert(sets.end(), {"Scene.dimension=1", "Scene.resolution=256", "Scene.perturbation=0.02",
                             "MHD.B0=[2.55, -3.01, 0]", "TimeIntegration.time_end=0.1", "Snapshots.times=[]"});
    auto sim = test::quiet_sim("uniform", sets);
    sim->initialise();
    const double before = checker(*sim);
    while (sim->step()) {}
    return std::make_pair(before, checker(*sim));
  };
  const auto [n0, vp] = run({"MHD.scheme=vp"});
  const auto total = run({"MHD.scheme=vp", "MHD.vp_energy=total"}).second;
  const auto direct = run({"MHD.scheme=direct"}).second;
  WARN("low-beta line, pressure checkerboard at t = 0 " << n0 << ", t = 0.1: vp " << vp << ", vp with the total energy "
                                                        << total << ", direct " << direct);
  // Measured: 5.2e-3 at the start; 2.1e-4 (vp), 1.2e-4 (direct) and 1.55 (total energy) at t = 0.1.
  CHECK(vp < 0.1 * n0);
  CHECK(direct < 0.1 * n0);
  CHECK(total > 10 * n0);
}

TEST_CASE("2D and 3D vp agree on a thin periodic 3D slab", "[validation][vp]") {
  auto density = [](const std::string& scene, std::vector<std::string> sets) {
    auto sim = test::quiet_sim(scene, std::move(sets));
    while (sim->step()) {}
    return sim->export_datasets();
  };
  const auto a = density(
      "orszag_tang_2d", {"MHD.scheme=vp", "Scene.resolution=32", "TimeIntegration.time_end=0.2", "Snapshots.times=[]"});
  const auto b = density("orszag_tang_3d", {"MHD.scheme=vp", "Scene.resolution=32", "Scene.slab_layers=8",
                                            "Scene.eps_p=0", "TimeIntegration.time_end=0.2", "Snapshots.times=[]"});
  // Bin both densities on a 16^2 grid and compare (the particle sets differ).
  auto grid = [](const std::vector<io::Dataset>& ds) {
    const auto& X = test::field(ds, "Coordinates");
    const auto& R = test::field(ds, "Density");
    std::vector<double> s(256, 0.0), c(256, 0.0);
    for (std::size_t i = 0; i < X.rows; ++i) {
      const int gx = std::min(15, static_cast<int>(X.f[3 * i] * 16)),
                gy = std::min(15, static_cast<int>(X.f[3 * i + 1] * 16));
      s[gy * 16 + gx] += R.f[i];
      c[gy * 16 + gx] += 1;
    }
    for (int k = 0; k < 256; ++k) s[k] /= c[k];
    return s;
  };
  const auto ga = grid(a), gb = grid(b);
  double l1 = 0, mean = 0;
  for (int k = 0; k < 256; ++k) {
    l1 += std::fabs(ga[k] - gb[k]);
    mean += ga[k];
  }
  const double rel = l1 / mean;
  WARN("OT vp t=0.2, 32^2 2D vs 32x32x8 slab: relative L1 of binned density " << rel);
  // Different kernels' neighbour numbers (20 vs 32) make the two discretisations differ at
  // truncation level; measured 0.029, bound 30% above it.
  CHECK(rel < 0.038);
}

TEST_CASE("the own-field divergence leaves out the psi jump and equals the step field without Dedner",
          "[regression][vp]") {
  auto run = [](const char* scheme, bool dedner) {
    auto sim = test::quiet_sim("orszag_tang_2d", {"Scene.resolution=32", std::string("MHD.scheme=") + scheme,
                                                  std::string("MHD.dedner=") + (dedner ? "true" : "false"),
                                                  "TimeIntegration.max_steps=40"});
    sim->initialise();
    while (sim->step()) {}
    return sim->totals();
  };
  for (const char* scheme : {"direct", "vp"}) {
    const Totals off = run(scheme, false), on = run(scheme, true);
    INFO(scheme << ": Dedner off: step's field mean " << off.divb_mean << ", own " << off.divb_own_mean
                << "; Dedner on: step's " << on.divb_mean << " (max " << on.divb_max << "), own " << on.divb_own_mean
                << " (max " << on.divb_own_max << ")");
    // Without psi the two face fields are the same numbers, summed in the same order.
    CHECK(off.divb_own_mean == off.divb_mean);
    CHECK(off.divb_own_max == off.divb_max);
    // With it, psi's jump moves the face field by a visible part of the divergence it answers.
    CHECK(std::fabs(on.divb_own_mean - on.divb_mean) > 0.01 * on.divb_own_mean);
  }
}

TEST_CASE("same-step slopes keep Orszag-Tang conservative and point-symmetric and move it a little",
          "[regression][vp]") {
  const int n = 32;
  auto run = [&](bool same) {
    auto sim = test::quiet_sim("orszag_tang_2d",
                               {"Scene.resolution=32", "MHD.scheme=vp", "TimeIntegration.time_end=0.2",
                                std::string("MHD.vp_same_step_slopes=") + (same ? "true" : "false")});
    sim->initialise();
    const Totals t0 = sim->totals();
    while (sim->step()) {}
    return std::make_tuple(std::fabs(sim->totals().mass - t0.mass) / t0.mass, density_by_lattice_index(*sim));
  };
  const auto [dm0, rho0] = run(false);
  const auto [dm1, rho1] = run(true);
  const double sym = point_asymmetry(rho1, n);
  double diff = 0, norm = 0;
  for (int k = 0; k < n * n; ++k) {
    diff += std::fabs(rho1[k] - rho0[k]);
    norm += rho0[k];
  }
  INFO("same-step slopes: mass change " << dm1 << ", point symmetry " << sym << ", mean |rho - default| / mean rho "
                                        << diff / norm);
  CHECK(dm1 < 1e-13);  // MFM: no mass flux
  CHECK(sym < 1e-9);   // the new pass is as symmetric as the others: round-off only
  CHECK(diff / norm > 1e-6);  // the slopes do change
  CHECK(diff / norm < 0.01);  // by less than the scheme's own error at this resolution
}

// MHD.vp_resistivity (docs/vp.md, "The Orszag-Tang centre"): A_z diffuses only where the sheet
// switch opens. The Brookshaw sum is antisymmetric in the pair and the switch is per particle,
// so mass and the point symmetry stay as the scheme keeps them; with the total energy
// (MHD.vp_energy=total) the field energy it removes stays in E as heat, so the total changes
// only through the changed flow. The induction energy moves E to A's field after each kick, so
// there the Ohmic heat V eta J_z^2 has to be put back explicitly: without it the total would fall
// by 5.8e-3 more than without the resistivity (measured).
TEST_CASE("the sheet-restricted resistivity removes field energy, conserves, keeps Orszag-Tang point-symmetric",
          "[regression][vp]") {
  const int n = 32;
  auto run = [&](const std::string& alpha, const std::string& energy) {
    auto sim = test::quiet_sim("orszag_tang_2d", {"Scene.resolution=32", "MHD.scheme=vp", "MHD.vp_energy=" + energy,
                                                  "TimeIntegration.time_end=0.5", "MHD.vp_resistivity=" + alpha});
    sim->initialise();
    const Totals t0 = sim->totals();
    while (sim->step()) {}
    return std::make_tuple(t0, sim->totals(), density_by_lattice_index(*sim));
  };
  const auto [a0, e0, rho0] = run("0", "total");
  const auto [a1, e1, rho1] = run("0.1", "total");
  const double sym = point_asymmetry(rho1, n);
  const double dmag = 1 - e1.e_mag / e0.e_mag, de = std::fabs(e1.e_total() - e0.e_total()) / e0.e_total();
  WARN("OT 32^2 t = 0.5, alpha 0.1: E_mag " << e1.e_mag << " against " << e0.e_mag << " without (" << 100 * dmag
                                           << " % less); total energy differs by " << de << "; point symmetry " << sym);
  CHECK(std::fabs(e1.mass - a1.mass) / a1.mass < 1e-13);  // MFM: no mass flux
  CHECK(sym < 1e-9);
  CHECK(dmag > 0.01);  // measured 2.9 %: the sheets of the vortex lose field
  CHECK(dmag < 0.1);   // and only they: the field elsewhere is kept
  CHECK(de < 1e-3);    // measured 1.0e-4: the field's loss is heat

  const auto [b0, f0, rhob0] = run("0", "induction");
  const auto [b1, f1, rhob1] = run("0.1", "induction");
  const double de_ind = std::fabs(f1.e_total() - f0.e_total()) / f0.e_total();
  const double dmag_ind = 1 - f1.e_mag / f0.e_mag;
  WARN("induction energy: E_mag " << 100 * dmag_ind << " % less; total energy differs by " << de_ind
                                  << "; point symmetry " << point_asymmetry(rhob1, n));
  CHECK(point_asymmetry(rhob1, n) < 1e-9);
  CHECK(dmag_ind > 0.01);  // measured 2.6 %
  CHECK(de_ind < 2e-3);    // measured 6e-4, against 5.8e-3 with no heat: the heat is the field's loss
}

namespace {

// A static sine field B_y = b sin(k x) on an n x n lattice of the unit box, A_z = (b / k) cos(k x),
// at beta 2e4 (its pressure gradient drives no flow worth measuring), written as an IC file;
// with MHD.resistivity = eta its field energy decays as exp(-2 eta k^2 t). Returns the measured
// decay rate over [0, t_end] in units of eta k^2.
double resistive_decay_rate(int n, double eta, double t_end) {
  const double b = 1e-2, k = 2 * M_PI, P = 1.0, gamma = 5.0 / 3.0;
  const std::size_t N = static_cast<std::size_t>(n) * n;
  io::SnapshotHeader h;
  h.dimension = 2;
  h.npart = static_cast<long long>(N);
  auto make = [&](const char* name, std::size_t cols) {
    return io::Dataset{name, N, cols, std::vector<double>(N * cols, 0.0), {}};
  };
  io::Dataset X = make("Coordinates", 3), V = make("Velocities", 3), M = make("Masses", 1), R = make("Density", 1),
              U = make("InternalEnergy", 1), A = make("VectorPotential", 3);
  io::Dataset ID{"ParticleIDs", N, 1, {}, std::vector<long long>(N)};
  for (std::size_t i = 0; i < N; ++i) {
    const double x = (static_cast<double>(i % n) + 0.5) / n, y = (static_cast<double>(i / n) + 0.5) / n;
    X.f[3 * i] = x;
    X.f[3 * i + 1] = y;
    ID.i[i] = static_cast<long long>(i + 1);
    M.f[i] = 1.0 / static_cast<double>(N);
    R.f[i] = 1;
    U.f[i] = P / (gamma - 1);
    A.f[3 * i + 2] = b / k * std::cos(k * x);
  }
  const test::TempDir dir;
  const std::string path = (dir.path / "decay.hdf5").string();
  io::write_snapshot(path, h, {X, V, M, R, U, A, ID}, {});
  auto sim = test::quiet_sim(
      "ic_file", {"Scene.ic_file=" + path, "MHD.scheme=vp", "Hydro.gamma=1.6666666666666667",
                  "MHD.resistivity=" + std::to_string(eta), "TimeIntegration.time_end=" + std::to_string(t_end)});
  sim->initialise();
  const double e0 = sim->totals().e_mag;
  while (sim->step()) {}
  return -std::log(sim->totals().e_mag / e0) / (2 * t_end * eta * k * k);
}

}  // namespace

// MHD.resistivity: DA_z/Dt = eta lap A_z with Brookshaw's Laplacian. On a lattice its kernel
// sums miss the continuum's normalisation at a fixed neighbour number by a few per mille, an
// error that approaches 4e-3 from below as the resolution's own error falls (measured: 0.9999
// at 32^2, 1.0032 at 64^2, 1.0039 at 128^2); 1 % is two and a half times that. At eta = 1 the
// diffusion limit decides the step (0.25 L^2 / eta = 2.4e-4 at 32^2, against a Courant step of
// about 7e-3); the field energy falls by e^1.6 to t = 0.02 (at the Courant step alone the rate
// is 11 % high).
TEST_CASE("a uniform resistivity decays a sine field at the diffusion rate", "[regression][vp]") {
  for (int n : {32, 64}) {
    const double rate = resistive_decay_rate(n, 1e-2, 0.5);
    WARN(n << "^2: field energy decay rate over 2 eta k^2: " << rate);
    CHECK(std::fabs(rate - 1) < 0.01);
  }
  const double stiff = resistive_decay_rate(32, 1.0, 0.02);
  WARN("32^2, eta 1 to t = 0.02: " << stiff);
  CHECK(std::fabs(stiff - 1) < 0.01);
}

TEST_CASE("the resistivities are refused where they are not defined", "[unit][vp]") {
  auto msg = [](const std::string& scene, std::vector<std::string> sets) {
    try {
      auto sim = test::quiet_sim(scene, std::move(sets));
    } catch (const config::ParamError& e) { return std::string(e.what()); }
    return std::string();
  };
  CHECK(msg("orszag_tang_3d", {"Scene.resolution=8", "MHD.vp_resistivity=0.1"}).find("MHD.vp_resistivity") !=
        std::string::npos);
  CHECK(msg("orszag_tang_2d", {"Scene.resolution=16", "MHD.scheme=direct", "MHD.vp_resistivity=0.1"})
            .find("MHD.scheme=vp in 2D") != std::string::npos);
  CHECK(msg("mri_2d", {"Scene.resolution=16", "MHD.vp_resistivity=0.1"}).find("shearing box") != std::string::npos);
  CHECK(msg("orszag_tang_2d", {"Scene.resolution=16", "MHD.scheme=vp", "MHD.vp_resistivity=0.1"}).empty());
  CHECK(msg("orszag_tang_2d", {"Scene.resolution=16", "MHD.scheme=cg", "MHD.resistivity=1e-3"})
            .find("MHD.resistivity: allowed only with MHD.scheme=vp in 2D") != std::string::npos);
  CHECK(msg("mri_2d", {"Scene.resolution=16", "MHD.resistivity=1e-3"}).find("shearing box") != std::string::npos);
  CHECK(msg("orszag_tang_3d", {"Scene.resolution=8", "MHD.resistivity=1e-3"})
            .find("MHD.resistivity: allowed only with MHD.scheme=vp in 2D") != std::string::npos);
  CHECK(msg("orszag_tang_2d", {"Scene.resolution=16", "MHD.scheme=vp", "MHD.resistivity=1e-3"}).empty());
  // `vpmhd check` refuses them as the run does, with the scene's dimension.
  for (const char* set : {"MHD.resistivity=1e-3", "MHD.vp_resistivity=0.1"}) {
    std::ostringstream out, err;
    CHECK(app::main_with_args({"check", "--scene", "orszag_tang_3d", "--set", set}, out, err) == 2);
    CHECK(err.str().find("allowed only with MHD.scheme=vp in 2D") != std::string::npos);
    std::ostringstream out2, err2;
    CHECK(app::main_with_args({"check", "--scene", "orszag_tang_2d", "--set", "MHD.scheme=vp", "--set", set}, out2,
                              err2) == 0);
  }
}

// vp's per-particle layout in 2D: its primitives, three potentials and their gradients.
static void vp_layout_2d(Particles& p) {
  p.n_prim = mhd::VP::n_prim;
  p.n_extra = mhd::VP::n_extra<2>();
  p.n_grad = p.n_prim + p.n_extra;
}

// A planar 2D flow (no v_z, B_z or shear) keeps A_x and A_y at zero, so vp sums the gradient of
// A_z alone there (S::planar_zero_extras). Left out, the zero potentials' gradients must come out
// as the sums of zeros would: every gradient bit for bit.
TEST_CASE("vp in a planar flow sums only A_z's gradient and gets every gradient bit for bit", "[unit][vp]") {
  auto parts = test::disordered_set<2>(24, 0.45, 9, default_neighbours<2>());
  test::MeshlessSetup<2> s(std::move(parts));
  s.density_and_h();
  Particles& p = s.p;
  vp_layout_2d(p);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  p.prim.resize(p.n * p.n_prim);
  for (double& q : p.prim) q = u(rng);
  p.extra.assign(p.n * p.n_extra, 0.0);
  for (std::size_t i = 0; i < p.n; ++i) p.extra[i * p.n_extra + 2] = u(rng);  // A_z; A_x = A_y = 0
  p.gmin.resize(p.n * p.n_prim);
  p.gmax.resize(p.n * p.n_prim);
  double w = 1e300;
  for (int d = 0; d < 2; ++d) w = std::min(w, s.cells.width[d]);
  auto gradients = [&](bool planar) {
    s.cfg.planar = planar;
    Passes<2, mhd::VP> P{p, s.cells, s.K, s.cfg, w, &s.capped, &s.counters};
    std::fill(p.T.begin(), p.T.end(), 0.0);
    p.grad.assign(p.n * p.n_grad * 3, 0.0);
    std::fill(p.rmax.begin(), p.rmax.end(), 0.0);
    p.gmin = p.gmax = p.prim;
    s.all_tasks([&](int c) { P.gradient_self(c); }, [&](const CellPair& pr) { P.gradient_pair(pr); });
    for (std::size_t i = 0; i < p.n; ++i) P.finish_gradients(static_cast<int>(i));
    return p.grad;
  };
  const std::vector<double> all = gradients(false), planar = gradients(true);
  REQUIRE(all.size() == planar.size());
  long differ = 0, az_nonzero = 0, axy_nonzero = 0;
  for (std::size_t k = 0; k < all.size(); ++k) differ += std::memcmp(&all[k], &planar[k], sizeof(double)) != 0;
  for (std::size_t i = 0; i < p.n; ++i)
    for (int d = 0; d < 2; ++d) {
      az_nonzero += planar[(i * p.n_grad + p.n_prim + 2) * 3 + d] != 0;
      for (int e = 0; e < 2; ++e) axy_nonzero += planar[(i * p.n_grad + p.n_prim + e) * 3 + d] != 0;
    }
  INFO(p.n << " particles, " << all.size() << " gradient components");
  CHECK(differ == 0);
  CHECK(az_nonzero == static_cast<long>(2 * p.n));
  CHECK(axy_nonzero == 0);
}

// In a planar flow the drift leaves Eq. 24's in-plane components out: with v_z = B_z = 0 and A_x,
// A_y and their gradients zero, their increments are zeros, and A_z moves as it did.
TEST_CASE("vp's drift in a planar flow moves A as the full drift does, bit for bit", "[unit][vp]") {
  auto parts = test::disordered_set<2>(12, 0.45, 5, default_neighbours<2>());
  test::MeshlessSetup<2> s(std::move(parts));
  Particles& p = s.p;
  vp_layout_2d(p);
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  p.prim.assign(p.n * p.n_prim, 0.0);
  p.grad.assign(p.n * p.n_grad * 3, 0.0);
  p.extra.assign(p.n * p.n_extra, 0.0);
  for (std::size_t i = 0; i < p.n; ++i) {
    p.v[0][i] = u(rng), p.v[1][i] = u(rng), p.v[2][i] = 0.0;
    p.prim[i * p.n_prim + W_BX] = u(rng), p.prim[i * p.n_prim + W_BY] = u(rng);
    p.extra[i * p.n_extra + 2] = u(rng);
    for (int d = 0; d < 2; ++d) p.grad[(i * p.n_grad + p.n_prim + 2) * 3 + d] = u(rng);
  }
  s.cfg.B0[0] = 0.3, s.cfg.B0[1] = -0.2;
  auto drifted = [&](bool planar) {
    s.cfg.planar = planar;
    std::vector<double> A = p.extra;
    std::swap(A, p.extra);
    for (std::size_t i = 0; i < p.n; ++i) mhd::VP::drift<2>(p, s.cfg, i, 0.01 * (1 + i % 3));
    std::swap(A, p.extra);
    return A;
  };
  const std::vector<double> full = drifted(false), planar = drifted(true);
  long differ = 0, moved = 0, off_plane = 0;
  for (std::size_t k = 0; k < full.size(); ++k) differ += std::memcmp(&full[k], &planar[k], sizeof(double)) != 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    moved += planar[i * p.n_extra + 2] != p.extra[i * p.n_extra + 2];
    off_plane += full[i * p.n_extra] != 0 || full[i * p.n_extra + 1] != 0;
  }
  INFO(p.n << " particles");
  CHECK(differ == 0);
  CHECK(moved > static_cast<long>(p.n) / 2);  // B0's potential moves A'_z against the flow
  CHECK(off_plane == 0);
}

// The decision, and the invariant it rests on: in a planar flow v_z, A_x and A_y stay exactly
// zero step after step (HLLD's star states and Eq. 24 give them no source); a mean field out of
// the plane, or the shearing box, is not planar. (No scene has a 2D v_z of its own.)
TEST_CASE("a 2D flow is found planar only without v_z, B_z or shear, and stays planar", "[regression][vp]") {
  auto ot = test::quiet_sim("orszag_tang_2d", {"MHD.scheme=vp", "Scene.resolution=32", "TimeIntegration.max_steps=30"});
  ot->initialise();
  CHECK(ot->planar());
  while (ot->step()) {}
  const auto ds = ot->export_datasets();
  const auto& V = test::field(ds, "Velocities");
  const auto& A = test::field(ds, "VectorPotential");
  const auto& B = test::field(ds, "MagneticField");
  long off_plane = 0;
  double bxy = 0;
  for (std::size_t i = 0; i < V.rows; ++i) {
    off_plane += V.f[3 * i + 2] != 0 || A.f[3 * i] != 0 || A.f[3 * i + 1] != 0 || B.f[3 * i + 2] != 0;
    bxy = std::max(bxy, std::fabs(B.f[3 * i]) + std::fabs(B.f[3 * i + 1]));
  }
  INFO("Orszag-Tang 32^2 after " << ot->steps_done() << " steps: max |Bx| + |By| " << bxy);
  CHECK(off_plane == 0);
  CHECK(bxy > 0.1);
  auto found = [](std::vector<std::string> sets, const char* scene = "uniform") {
    sets.push_back("Scene.resolution=8");
    auto sim = test::quiet_sim(scene, sets);
    sim->initialise();
    return sim->planar();
  };
  CHECK(found({"MHD.scheme=vp", "Scene.dimension=2", "MHD.B0=[0.3, -0.2, 0]", "Scene.velocity=[0.7, -0.4]"}));
  CHECK_FALSE(found({"MHD.scheme=vp", "Scene.dimension=2", "MHD.B0=[0.3, -0.2, 0.1]"}));
  CHECK_FALSE(found({"MHD.scheme=vp"}, "mri_2d"));
  CHECK_FALSE(found({"MHD.scheme=vp", "Scene.dimension=3"}));
  CHECK_FALSE(found({"MHD.scheme=direct", "Scene.dimension=2"}));
}
