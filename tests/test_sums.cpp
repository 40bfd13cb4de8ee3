// Runtime.order_independent_sums (src/core/compensated.hpp): compensated sums round to the same
// double in any order of their terms, and with them every scheme keeps a point-symmetric scene
// symmetric bit for bit, where plain sums, taken in an order the reflection does not preserve,
// seed an asymmetry that the flow then amplifies (docs/vp.md, "Where the symmetry goes").
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "core/compensated.hpp"
#include "core/exact_sum.hpp"
#include "harness.hpp"

using namespace vpmhd;

TEST_CASE("compensated sums give the same bits in any order of their terms", "[unit]") {
  // Terms like a gradient's: both signs, six decades of magnitude, a sum that cancels.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> e(-3.0, 3.0);
  int orders_plain_differ = 0, mismatches = 0, sets = 0;
  for (int set = 0; set < 200; ++set, ++sets) {
    std::vector<double> t(48);
    for (double& x : t) x = g(rng) * std::pow(10.0, e(rng));
    ExactSum exact;
    for (double x : t) exact.add(x);
    const double want = exact.value();
    std::set<double> plain;
    for (int perm = 0; perm < 50; ++perm) {
      std::shuffle(t.begin(), t.end(), rng);
      double s = 0, c[1] = {0}, p = 0;
      for (double x : t) {
        CompensatedSum{}(s, c, 0, x);
        p += x;
      }
      fold_sum(s, c[0]);
      plain.insert(p);
      mismatches += s != want;
    }
    orders_plain_differ += plain.size() > 1;
  }
  INFO(orders_plain_differ << " of " << sets << " term sets have plain sums that depend on the order");
  // Plain sums depend on the order for nearly every set, so the test can tell the two apart.
  CHECK(orders_plain_differ > sets / 2);
  // The compensated sum is within about 2^-100 of the terms' magnitudes of the exact one, so its
  // one rounding gives the correctly rounded sum unless that exact sum lies this close to a
  // rounding boundary: never, over these 10000 sums.
  CHECK(mismatches == 0);
}

namespace {

// The largest departure from rho(x) = rho(-x), v(x) = -v(x), B(x) = -B(x) about the box centre,
// pairing Orszag-Tang's lattice particles with their mirror images by ID (as tests/test_mhd.cpp).
double ot_asymmetry(const std::vector<std::string>& sets, int n) {
  auto s = sets;
  s.insert(s.end(), {"Scene.resolution=" + std::to_string(n), "Snapshots.times=[]"});
  auto sim = test::quiet_sim("orszag_tang_2d", s);
  sim->initialise();
  while (sim->step()) {}
  const auto ds = sim->export_datasets();
  const auto& ID = test::field(ds, "ParticleIDs");
  const auto& rho = test::field(ds, "Density").f;
  const auto& v = test::field(ds, "Velocities").f;
  const auto& B = test::field(ds, "MagneticField").f;
  std::vector<std::size_t> at(ID.rows);
  for (std::size_t i = 0; i < ID.rows; ++i) at[static_cast<std::size_t>(ID.i[i] - 1)] = i;
  double worst = 0;
  for (std::size_t k = 0; k < ID.rows; ++k) {
    const int ix = static_cast<int>(k % n), iy = static_cast<int>(k / n);
    const std::size_t a = at[k], b = at[static_cast<std::size_t>((n - 1 - ix) + (n - 1 - iy) * n)];
    worst = std::max(worst, std::fabs(rho[a] - rho[b]));
    for (int d = 0; d < 3; ++d) {
      worst = std::max(worst, std::fabs(v[3 * a + d] + v[3 * b + d]));
      worst = std::max(worst, std::fabs(B[3 * a + d] + B[3 * b + d]));
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("with order-independent sums Orszag-Tang stays point-symmetric bit for bit", "[regression][symmetry]") {
  const std::vector<std::string> on{"Runtime.order_independent_sums=true", "TimeIntegration.time_end=0.1"};
  auto with = [](std::vector<std::string> s, std::vector<std::string> extra) {
    s.insert(s.end(), extra.begin(), extra.end());
    return s;
  };
  // Plain sums: the asymmetry is there after the first steps (measured 3.7e-15 and 4.0e-15).
  const double plain_vp = ot_asymmetry({"MHD.scheme=vp", "TimeIntegration.time_end=0.1"}, 32);
  const double plain_mfv = ot_asymmetry({"MHD.scheme=direct", "Hydro.scheme=mfv", "TimeIntegration.time_end=0.1"}, 32);
  WARN("OT 32^2 t = 0.1 with plain sums: asymmetry vp-MFM " << plain_vp << ", direct-MFV " << plain_mfv);
  CHECK(plain_vp > 0);
  CHECK(plain_mfv > 0);
  // Compensated: every scheme, MFM and MFV, with individual steps (the default) and MFV's mass
  // fluxes, whose faces between mirror-image particles exchange no mass (tests/test_riemann.cpp).
  for (const char* scheme : {"none", "direct", "cg", "vp", "ep"})
    for (const char* hydro : {"mfm", "mfv"}) {
      INFO("MHD.scheme=" << scheme << ", Hydro.scheme=" << hydro);
      CHECK(ot_asymmetry(with(on, {std::string("MHD.scheme=") + scheme, std::string("Hydro.scheme=") + hydro}), 32) ==
            0.0);
    }
  // and with vp's sheet resistivity, whose Laplacian and Ohmic heat are sums of their own
  CHECK(ot_asymmetry(with(on, {"MHD.scheme=vp", "MHD.vp_resistivity=0.1"}), 32) == 0.0);
}

TEST_CASE("order-independent sums change a run by rounding only", "[regression][symmetry]") {
  // The same scheme, summed differently: the two runs part at the last bits and the flow has had
  // little time to amplify that by t = 0.1 (measured 1.1e-15 of the density's maximum).
  auto density = [](bool compensated) {
    auto sim = test::quiet_sim(
        "orszag_tang_2d", {"Scene.resolution=32", "MHD.scheme=vp", "TimeIntegration.time_end=0.1", "Snapshots.times=[]",
                           std::string("Runtime.order_independent_sums=") + (compensated ? "true" : "false")});
    sim->initialise();
    while (sim->step()) {}
    const auto ds = sim->export_datasets();
    const auto& ID = test::field(ds, "ParticleIDs");
    const auto& rho = test::field(ds, "Density").f;
    std::vector<double> by_id(ID.rows);
    for (std::size_t i = 0; i < ID.rows; ++i) by_id[static_cast<std::size_t>(ID.i[i] - 1)] = rho[i];
    return by_id;
  };
  const auto a = density(false), b = density(true);
  double diff = 0, top = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    diff = std::max(diff, std::fabs(a[k] - b[k]));
    top = std::max(top, a[k]);
  }
  WARN("OT 32^2 vp t = 0.1: plain against compensated sums, max density difference " << diff / top);
  CHECK(diff > 0);
  CHECK(diff / top < 1e-10);
}
