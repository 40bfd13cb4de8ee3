// Floors as a diagnostic: the count of particles on Hydro.u_floor per step, the same count a
// snapshot shows, and Hydro.floor_policy=stop.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <iterator>

#include "harness.hpp"

using namespace vpmhd;

namespace {
// With the paper's total energy and without the dual-energy switch, the strong-field blast puts
// vp's particles on the floor (docs/vp.md): the case that exercises the diagnostics.
const std::vector<std::string> blast{"Scene.resolution=32", "Scene.B0=30", "MHD.scheme=vp", "MHD.vp_energy=total",
                                     "TimeIntegration.time_end=0.1", "Snapshots.times=[]", "Hydro.dual_energy=0"};

long on_floor_in_snapshot(const Simulation& sim, double floor) {
  const auto ds = sim.export_datasets();
  const auto& U = test::field(ds, "InternalEnergy");
  long n = 0;
  for (double u : U.f) n += u <= floor;
  return n;
}
}  // namespace

TEST_CASE("the floored count of a step is what the snapshot shows", "[regression][floors]") {
  auto sim = test::quiet_sim("mhd_blast_2d", blast);
  while (sim->step()) {
  }
  const long counted = sim->totals().floored, shown = on_floor_in_snapshot(*sim, 1e-12);
  WARN("mhd_blast_2d 32^2, B0 = 30, vp, t = 0.1: " << counted << " of " << sim->particles().n
                                                    << " particles on Hydro.u_floor");
  // The strong-field blast is where vp loses positivity (docs/vp.md): the count must be there,
  // and it must be the snapshot's.
  CHECK(counted > 0);
  CHECK(counted == shown);
}

TEST_CASE("Hydro.floor_policy=stop ends the run at the first floored particle", "[regression][floors]") {
  auto sets = blast;
  sets.push_back("Hydro.floor_policy=stop");
  auto sim = test::quiet_sim("mhd_blast_2d", sets);
  bool stopped = false;
  std::string what;
  try {
    while (sim->step()) {
    }
  } catch (const std::runtime_error& e) {
    stopped = true;
    what = e.what();
  }
  CHECK(stopped);
  CHECK_THAT(what, Catch::Contains("Hydro.u_floor") && Catch::Contains("Hydro.floor_policy=stop"));
  CHECK(sim->totals().floored > 0);
  CHECK(sim->time() < 0.1);
}

TEST_CASE("statistics.csv carries the floored and fallback counts and a floored run warns", "[regression][floors]") {
  test::TempDir dir;
  std::string cmd = std::string(VPMHD_BINARY) + " run --scene mhd_blast_2d --quiet";
  for (const auto& s : blast) cmd += " --set '" + s + "'";
  cmd += " --set Snapshots.directory=" + (dir.path / "run").string() + " 2> " + (dir.path / "err.txt").string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream errs(dir.path / "err.txt");
  const std::string err((std::istreambuf_iterator<char>(errs)), std::istreambuf_iterator<char>());
  std::ifstream stats(dir.path / "run" / "statistics.csv");
  std::string header, line, last;
  std::getline(stats, header);
  while (std::getline(stats, line)) last = line;
  CHECK_THAT(header, Catch::EndsWith("floored,fallbacks_total,dual_energy,divb_own_max,divb_own_mean"));
  auto column = [](const std::string& row, int k) {
    std::size_t at = 0;
    for (int c = 0; c < k; ++c) at = row.find(',', at) + 1;
    return row.substr(at, row.find(',', at) - at);
  };
  const long floored = std::stol(column(last, 16));  // step,...,active_per_bin,floored
  CHECK(floored > 0);
  CHECK_THAT(err, Catch::Contains("warning: " + std::to_string(floored) + " of 1536 particles"));
}
