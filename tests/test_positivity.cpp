// Positivity (docs/vp.md, "Positivity" and "The thermal energy"): where vp lost it — the
// strong-field blast and Orszag–Tang's rarefactions — no particle ends on Hydro.u_floor, the
// blast keeps its point symmetry, and the energy the induction formulation or the dual-energy
// switch (src/hydro/dual_energy.hpp) moves is bounded.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "harness.hpp"

using namespace vpmhd;

namespace {

struct Outcome {
  long floored_max = 0, switched_max = 0;
  double energy_change = 0, symmetry = 0, p_min = 0;
};

// max_i |rho_i - rho_j(i)| / max rho, j(i) the particle nearest the mirror image of x_i about c.
double point_symmetry(const std::vector<io::Dataset>& ds, double cx, double cy) {
  const auto& X = test::field(ds, "Coordinates").f;
  const auto& rho = test::field(ds, "Density").f;
  const std::size_t n = rho.size();
  double worst = 0, top = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double mx = 2 * cx - X[3 * i], my = 2 * cy - X[3 * i + 1];
    std::size_t best = 0;
    double d2 = 1e300;
    for (std::size_t j = 0; j < n; ++j) {
      const double d = std::pow(X[3 * j] - mx, 2) + std::pow(X[3 * j + 1] - my, 2);
      if (d < d2) d2 = d, best = j;
    }
    worst = std::max(worst, std::fabs(rho[i] - rho[best]));
    top = std::max(top, rho[i]);
  }
  return worst / top;
}

Outcome run(const std::string& scene, const std::vector<std::string>& sets, double cx, double cy) {
  auto sim = test::quiet_sim(scene, sets);
  Outcome o;
  sim->initialise();
  const double e0 = sim->totals().e_total();
  while (sim->step()) {
    o.floored_max = std::max(o.floored_max, sim->totals().floored);
    o.switched_max = std::max(o.switched_max, sim->totals().dual_energy);
  }
  o.energy_change = std::fabs(sim->totals().e_total() - e0) / e0;
  const auto ds = sim->export_datasets();
  o.symmetry = point_symmetry(ds, cx, cy);
  const auto& rho = test::field(ds, "Density").f;
  const auto& u = test::field(ds, "InternalEnergy").f;
  o.p_min = 1e300;
  for (std::size_t i = 0; i < rho.size(); ++i) o.p_min = std::min(o.p_min, (5.0 / 3.0 - 1.0) * rho[i] * u[i]);
  return o;
}

}  // namespace

TEST_CASE("vp's strong-field blast stays off the floor and point-symmetric", "[regression][floors]") {
  const std::vector<std::string> blast{"Scene.resolution=32", "Scene.B0=30", "TimeIntegration.time_end=0.1",
                                       "Snapshots.times=[]"};
  auto with = [&](std::vector<std::string> extra) {
    auto s = blast;
    s.insert(s.end(), extra.begin(), extra.end());
    return s;
  };
  const Outcome vp = run("mhd_blast_2d", with({"MHD.scheme=vp"}), 0.5, 0.75);
  const Outcome direct = run("mhd_blast_2d", with({"MHD.scheme=direct"}), 0.5, 0.75);
  const Outcome vp_bare = run("mhd_blast_2d", with({"MHD.scheme=vp", "Hydro.dual_energy=0"}), 0.5, 0.75);
  const Outcome total = run("mhd_blast_2d", with({"MHD.scheme=vp", "MHD.vp_energy=total"}), 0.5, 0.75);
  const Outcome total_bare =
      run("mhd_blast_2d", with({"MHD.scheme=vp", "MHD.vp_energy=total", "Hydro.dual_energy=0"}), 0.5, 0.75);
  const Outcome vp_exact =
      run("mhd_blast_2d", with({"MHD.scheme=vp", "Runtime.order_independent_sums=true"}), 0.5, 0.75);
  WARN("blast 32^2 B0=30 t=0.1: floored max vp "
       << vp.floored_max << " (switch off " << vp_bare.floored_max << "; total energy " << total.floored_max
       << ", switch off " << total_bare.floored_max << "), direct " << direct.floored_max << "; switched vp "
       << vp.switched_max << " (total energy " << total.switched_max << "); symmetry vp " << vp.symmetry
       << " (switch off " << vp_bare.symmetry << "; total energy " << total.symmetry << ", switch off "
       << total_bare.symmetry << "), direct " << direct.symmetry << "; energy change vp " << vp.energy_change
       << " (total energy " << total.energy_change << ")");
  // With the paper's total energy and no switch vp ends with hundreds of particles on the floor
  // here (826 before the switch existed) and direct with 34; the switch keeps them off.
  CHECK(total_bare.floored_max > 100);
  CHECK(total.floored_max == 0);
  CHECK(total.switched_max > 0);
  CHECK(total_bare.symmetry > 1e-5);  // the floor breaks the symmetry to 1e-3
  // With the induction energy the pressure no longer takes up the field's mismatch, and far
  // fewer particles reach the floor without the switch (measured 124 against 838); with it none.
  CHECK(vp_bare.floored_max < total_bare.floored_max / 4);
  CHECK(vp.floored_max == 0);
  CHECK(vp.switched_max > 0);  // and it is the switch that keeps them off
  CHECK(vp.floored_max <= direct.floored_max);
  // Symmetric to round-off (measured 4.8e-13, direct 3.2e-13; with the total energy 5.2e-11);
  // stored from the box's corner the positions gave 4.2e-12 and 9.7e-13. How far the flow
  // amplifies the summation order's rounding is chaotic (vp's over direct's moved from 0.7 to
  // 5.4 with Kernel.h_tolerance alone), so that the scheme itself is symmetric is tested with
  // order-independent sums, where nothing is left to amplify.
  CHECK(vp.symmetry < 1e-11);
  CHECK(total.symmetry < 1e-9);
  CHECK(vp_exact.symmetry == 0.0);
  CHECK(vp_exact.floored_max == 0);
  // The energy moved at the kicks stays below a percent (measured 8.9e-5; the total energy with
  // the switch 2.0e-3, where E is left as the fluxes made it).
  CHECK(vp.energy_change < 0.01);
  CHECK(total.energy_change < 0.01);
}

TEST_CASE("Orszag-Tang at 64x64, vp-MFM, to t=1.2 never touches the floor", "[regression][floors][long]") {
  const Outcome vp = run("orszag_tang_2d",
                         {"Scene.resolution=64", "MHD.scheme=vp", "TimeIntegration.time_end=1.2", "Snapshots.times=[]"},
                         0.5, 0.5);
  WARN("OT 64^2 vp-MFM t=1.2: floored max " << vp.floored_max << ", switched max " << vp.switched_max
                                            << ", min P " << vp.p_min << ", energy change " << vp.energy_change);
  CHECK(vp.floored_max == 0);
  // The 512^2 mesh solution's lowest pressure at t = 1 is 8.9e-3 (1.05e-2 at 256^2); a 64^2
  // run smears the rarefaction, so its minimum may not sit ten times below the mesh's.
  CHECK(vp.p_min > 8.9e-4);
}
