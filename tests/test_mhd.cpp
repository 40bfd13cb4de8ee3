// Ideal MHD baselines (direct: HLLD + Powell + Dedner): Brio-Wu against the independent FV
// reference, and the Orszag-Tang vortex's conservation and point symmetry.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>

#include "harness.hpp"
#include "reference/fv_mhd_1d.hpp"
#include "time/simulation.hpp"

using namespace vpmhd;

namespace {

struct BrioWuErrors {
  double l1_rho, l1_by, max_dbx;
};

const reference::FVResult& brio_wu_reference() {
  static const reference::FVResult ref = reference::brio_wu_reference(2048);
  return ref;
}

double interp(const std::vector<double>& x, const std::vector<double>& y, double xq) {
  auto it = std::lower_bound(x.begin(), x.end(), xq);
  if (it == x.begin()) return y.front();
  if (it == x.end()) return y.back();
  const std::size_t k = static_cast<std::size_t>(it - x.begin());
  const double t = (xq - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + t * (y[k] - y[k - 1]);
}

BrioWuErrors brio_wu_errors(const std::string& hydro, const std::string& scheme, bool global_step = true,
                            std::vector<std::string> extra = {}, const reference::FVResult& ref = brio_wu_reference(),
                            const std::string& scene = "brio_wu_1d") {
  std::vector<std::string> sets{"Hydro.scheme=" + hydro, "MHD.scheme=" + scheme,
                                std::string("TimeIntegration.global_step=") + (global_step ? "true" : "false")};
  sets.insert(sets.end(), extra.begin(), extra.end());
  auto sim = test::quiet_sim(scene, sets);
  while (sim->step()) {}
  REQUIRE(sim->time() == Approx(0.2).epsilon(1e-15));
  std::vector<double> rr, rb;
  for (const auto& q : ref.q) {
    rr.push_back(q.rho);
    rb.push_back(q.By);
  }
  const auto ds = sim->export_datasets();
  const auto& X = test::field(ds, "Coordinates");
  const auto& R = test::field(ds, "Density");
  const auto& B = test::field(ds, "MagneticField");
  BrioWuErrors e{0, 0, 0};
  int n = 0;
  for (std::size_t i = 0; i < X.rows; ++i) {
    e.max_dbx = std::max(e.max_dbx, std::fabs(B.f[3 * i] - 0.75));
    const double x = X.f[3 * i];
    if (x < 1.5 || x > 2.5) continue;
    e.l1_rho += std::fabs(R.f[i] - interp(ref.x, rr, x));
    e.l1_by += std::fabs(B.f[3 * i + 1] - interp(ref.x, rb, x));
    ++n;
  }
  e.l1_rho /= n;
  e.l1_by /= n;
  return e;
}

}  // namespace

TEST_CASE("Brio-Wu 1D with direct MHD against the FV reference", "[validation][mhd]") {
  // Bounds: the errors measured at resolution 224 (docs/accuracy.md) plus ~30%; the FV
  // reference at 2048 cells is itself within 1.7e-3 of its 8192-cell solution in L1(rho).
  const BrioWuErrors mfm = brio_wu_errors("mfm", "direct");
  const BrioWuErrors mfv = brio_wu_errors("mfv", "direct");
  WARN("Brio-Wu 1D direct-MFM: L1(rho) " << mfm.l1_rho << ", L1(By) " << mfm.l1_by << ", max|Bx-0.75| " << mfm.max_dbx);
  WARN("Brio-Wu 1D direct-MFV: L1(rho) " << mfv.l1_rho << ", L1(By) " << mfv.l1_by << ", max|Bx-0.75| " << mfv.max_dbx);
  CHECK(mfm.l1_rho < 0.0135);
  CHECK(mfm.l1_by < 0.018);
  CHECK(mfm.max_dbx < 0.17);
  CHECK(mfv.l1_rho < 0.011);
  CHECK(mfv.l1_by < 0.018);
  CHECK(mfv.max_dbx < 0.125);
}

TEST_CASE("Brio-Wu 1D with individual time steps as accurate as with global steps", "[validation][mhd][timestep]") {
  // The consistency issue's bounds for individual steps, and individual no worse than global to
  // within 1 %, a quarter of the +-2.5 % by which the individual-step error of direct-MFV moves
  // with the Courant factor alone (0.0075-0.0079 over 0.1-0.4, docs/method.md).
  // Without the exchange weight of docs/method.md, direct-MFV measured 0.0094 and direct-MFM 0.0113.
  for (const char* scheme : {"direct", "cg"})
    for (const char* hydro : {"mfm", "mfv"}) {
      const BrioWuErrors g = brio_wu_errors(hydro, scheme, true), s = brio_wu_errors(hydro, scheme, false);
      WARN("Brio-Wu 1D " << scheme << "-" << hydro << ": L1(rho) individual " << s.l1_rho << ", global " << g.l1_rho
                         << "; L1(By) " << s.l1_by << ", " << g.l1_by);
      CHECK(s.l1_rho < 1.01 * g.l1_rho);
      if (std::string(scheme) == "direct") CHECK(s.l1_rho < (std::string(hydro) == "mfv" ? 0.0080 : 0.0105));
    }
  // vp-MFM met it only once its thermal energy followed the induced field (MHD.vp_energy,
  // docs/vp.md): with the total energy it measured 0.0144 individual against 0.0128 global,
  // now 0.01034 against 0.01038.
  for (const char* hydro : {"mfm", "mfv"}) {
    const BrioWuErrors g = brio_wu_errors(hydro, "vp", true), s = brio_wu_errors(hydro, "vp", false);
    WARN("Brio-Wu 1D vp-" << hydro << ": L1(rho) individual " << s.l1_rho << ", global " << g.l1_rho);
    CHECK(s.l1_rho < 1.01 * g.l1_rho);
  }
}

TEST_CASE("2D Brio-Wu at 448x28: cg-MFM and vp at or below GIZMO's L1 errors", "[validation][mhd]") {
  // The bounds are GIZMO's own figures on this test (MFM, Powell + Dedner, 20 neighbours, its
  // defaults; the consistency issue's shared ground): L1(rho) 0.0170, L1(By) 0.0246 on [1.5, 2.5]
  // at t = 0.2 against a far finer 1D solution. Measured cg-MFM 0.0165 / 0.0209, vp-MFM 0.0167 /
  // 0.0242, vp-MFV 0.0130 / 0.0234 (docs/accuracy.md, "The slope limiters against GIZMO's
  // figures"; docs/vp.md, "Dedner's damping and the smoothing's support"); the run is deterministic.
  static const reference::FVResult fine = reference::brio_wu_reference(8192);
  for (const auto& [hydro, scheme] : {std::pair<const char*, const char*>{"mfm", "cg"}, {"mfm", "vp"}, {"mfv", "vp"}}) {
    const BrioWuErrors e = brio_wu_errors(hydro, scheme, false, {"Scene.resolution=112"}, fine, "brio_wu");
    WARN("Brio-Wu 2D " << scheme << "-" << hydro << ": L1(rho) " << e.l1_rho << ", L1(By) " << e.l1_by);
    CHECK(e.l1_rho <= 0.0170);
    CHECK(e.l1_by <= 0.0246);
  }
}

TEST_CASE("Brio-Wu 1D: vp converges from 224 to 448 with the induction energy", "[validation][mhd][vp]") {
  // Against the 8192-cell FV solution: at 448 the 2048-cell one is off by a third of the error.
  static const reference::FVResult fine = reference::brio_wu_reference(8192);
  for (const char* hydro : {"mfm", "mfv"}) {
    const double e224 = brio_wu_errors(hydro, "vp", true, {}, fine).l1_rho;
    const double e448 = brio_wu_errors(hydro, "vp", true, {"Scene.resolution=448"}, fine).l1_rho;
    const double t448 = brio_wu_errors(hydro, "vp", true, {"Scene.resolution=448", "MHD.vp_energy=total"}, fine).l1_rho;
    const double order = std::log2(e224 / e448);
    WARN("Brio-Wu 1D vp-" << hydro << ": L1(rho) 224 " << e224 << ", 448 " << e448 << " (order " << order
                          << "); with the total energy at 448 " << t448);
    // Measured orders 0.73 (MFM) and 0.78 (MFV); direct's are 0.56 and 0.83. With the total
    // energy the pressure's checkerboard stalls it (0.01280 -> 0.01247 for MFM: order 0.04).
    CHECK(order > 0.5);
    CHECK(e448 < 0.8 * t448);  // measured 0.52 and 0.44
  }
}

TEST_CASE("Orszag-Tang 2D at 64x64 to t=0.5: conservation and point symmetry", "[regression][mhd][long]") {
  auto run = [](bool powell) {
    auto sim =
        test::quiet_sim("orszag_tang_2d", {"Scene.resolution=64", "TimeIntegration.time_end=0.5", "Snapshots.times=[]",
                                           std::string("MHD.powell=") + (powell ? "true" : "false")});
    sim->initialise();
    const Totals t0 = sim->totals();
    while (sim->step()) {}
    return std::make_pair(t0, std::move(sim));
  };
  SECTION("Powell + Dedner") {
    auto [t0, sim] = run(true);
    const Totals t1 = sim->totals();
    const double dm = std::fabs(t1.mass - t0.mass) / t0.mass;
    const double de = std::fabs(t1.e_total() - t0.e_total()) / t0.e_total();
    double dp = 0;
    for (int d = 0; d < 3; ++d) dp = std::max(dp, std::fabs(t1.momentum[d] - t0.momentum[d]));
    WARN("OT 64^2 t=0.5 direct: mass " << dm << ", |dp| " << dp << ", energy " << de << ", mean h|divB|/|B| "
                                       << t1.divb_mean);
    CHECK(dm < 1e-13);  // MFM: no mass flux at all
    CHECK(dp < 1e-12);  // the Powell force is small here; measured ~1e-17, bound for safety
    CHECK(de < 0.04);   // Powell and Dedner energy terms are not conservative: 2.7% measured
    // Point symmetry rho(x,y) = rho(1-x,1-y): pair each lattice particle with its mirror image.
    const auto ds = sim->export_datasets();
    const auto& X = test::field(ds, "Coordinates");
    const auto& R = test::field(ds, "Density");
    const auto& ID = test::field(ds, "ParticleIDs");
    const int n = 64;
    std::vector<std::size_t> at(X.rows);
    for (std::size_t i = 0; i < X.rows; ++i) at[static_cast<std::size_t>(ID.i[i] - 1)] = i;
    double worst_rho = 0, worst_pos = 0;
    for (std::size_t k = 0; k < X.rows; ++k) {
      const int ix = static_cast<int>(k % n), iy = static_cast<int>(k / n);
      const std::size_t mk = static_cast<std::size_t>((n - 1 - ix) + (n - 1 - iy) * n);
      const std::size_t a = at[k], b = at[mk];
      worst_rho = std::max(worst_rho, std::fabs(R.f[a] - R.f[b]) / R.f[a]);
      for (int d = 0; d < 2; ++d) {
        double s = X.f[3 * a + d] + X.f[3 * b + d] - 1.0;
        s -= std::round(s);
        worst_pos = std::max(worst_pos, std::fabs(s));
      }
    }
    WARN("OT point symmetry at t=0.5: density " << worst_rho << ", position " << worst_pos);
    // Round-off seeds the asymmetry (the scheme is symmetric, its summation order is not);
    // measured ~1e-11 at t=0.5.
    CHECK(worst_rho < 1e-8);
    CHECK(worst_pos < 1e-8);
  }
  SECTION("without the Powell source momentum is conserved to round-off") {
    auto [t0, sim] = run(false);
    const Totals t1 = sim->totals();
    double dp = 0;
    for (int d = 0; d < 3; ++d) dp = std::max(dp, std::fabs(t1.momentum[d] - t0.momentum[d]));
    CHECK(dp < 1e-14);
  }
}

TEST_CASE("constrained gradients lower the divergence error of direct on Orszag-Tang", "[regression][mhd][long]") {
  auto mean_divb = [](const std::string& scheme) {
    auto sim = test::quiet_sim("orszag_tang_2d", {"Scene.resolution=64", "TimeIntegration.time_end=0.5",
                                                  "Snapshots.times=[]", "MHD.scheme=" + scheme});
    while (sim->step()) {}
    return sim->totals().divb_mean;
  };
  const double direct = mean_divb("direct"), cg = mean_divb("cg");
  WARN("OT 64^2 t=0.5 mean h|divB|/|B|: direct " << direct << ", cg " << cg << ", factor " << direct / cg);
  // Measured factor 2.0 with MHD.cg_iterations = 3; the bound leaves 20% room.
  CHECK(direct / cg > 1.6);
}
