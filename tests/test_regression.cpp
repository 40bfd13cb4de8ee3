// The checksum regression set: short runs across dimensions, MHD schemes, MFM/MFV, global and
// individual time steps and thread counts, each reduced to one 64-bit hash of its final state.
// A change that is meant to keep results must leave every hash as recorded in
// tests/regression/checksums.txt; one that is meant to alter them re-records the file
// (VPMHD_RECORD_CHECKSUMS=1 vpmhd_tests "[checksum]") and says why in its commit.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "harness.hpp"

using namespace vpmhd;

namespace {

struct Case {
  const char* name;
  const char* scene;
  std::vector<std::string> sets;
};

std::string checksum_file() { return std::string(VPMHD_SOURCE_DIR) + "/tests/regression/checksums.txt"; }

std::map<std::string, std::string> recorded() {
  std::map<std::string, std::string> m;
  std::ifstream in(checksum_file());
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    std::string name, hash;
    if (row >> name >> hash) m[name] = hash;
  }
  return m;
}

void record(const std::string& name, const std::string& hash) {
  auto m = recorded();
  m[name] = hash;
  std::ofstream out(checksum_file());
  out << "# case checksum (tests/test_regression.cpp; re-record only for changes meant to alter results)\n";
  for (const auto& [k, v] : m) out << k << ' ' << v << '\n';
}

void check_cases(const std::vector<Case>& cases) {
  const bool rec = std::getenv("VPMHD_RECORD_CHECKSUMS") != nullptr;
  for (const Case& c : cases) {
    auto sim = test::quiet_sim(c.scene, c.sets);
    while (sim->step()) {}
    char buf[32];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(test::state_hash(*sim)));
    INFO("case " << c.name << " (" << c.scene << ", " << sim->steps_done() << " steps)");
    if (rec) {
      record(c.name, buf);
      WARN("recorded " << c.name << " " << buf);
      continue;
    }
    const auto m = recorded();
    REQUIRE(m.count(c.name) == 1);
    CHECK(m.at(c.name) == std::string(buf));
  }
}

}  // namespace

TEST_CASE("checksum regression set: 1D", "[regression][checksum]") {
  check_cases({
      {"sod_1d-none-mfm-global-t1",
       "sod_1d",
       {"Scene.resolution=100", "TimeIntegration.max_steps=60", "TimeIntegration.global_step=true"}},
      {"sod_1d-none-mfv-bins-t2",
       "sod_1d",
       {"Scene.resolution=100", "Hydro.scheme=mfv", "TimeIntegration.global_step=false", "TimeIntegration.max_steps=60",
        "Runtime.threads=2"}},
      {"brio_wu_1d-direct-mfv-bins-t1",
       "brio_wu_1d",
       {"Scene.resolution=64", "Hydro.scheme=mfv", "TimeIntegration.global_step=false",
        "TimeIntegration.max_steps=60"}},
      {"brio_wu_1d-vp-mfm-global-t2",
       "brio_wu_1d",
       {"Scene.resolution=64", "MHD.scheme=vp", "TimeIntegration.max_steps=60", "Runtime.threads=2",
        "TimeIntegration.global_step=true"}},
  });
}

TEST_CASE("checksum regression set: 2D", "[regression][checksum]") {
  const std::vector<std::string> ot{"Scene.resolution=32", "TimeIntegration.max_steps=30", "Runtime.task_size=64"};
  auto with = [&](std::vector<std::string> extra) {
    auto s = ot;
    s.insert(s.end(), extra.begin(), extra.end());
    return s;
  };
  check_cases({
      {"orszag_tang_2d-direct-mfm-global-t2", "orszag_tang_2d",
       with({"MHD.scheme=direct", "Runtime.threads=2", "TimeIntegration.global_step=true"})},
      {"orszag_tang_2d-cg-mfv-global-t1", "orszag_tang_2d",
       with({"MHD.scheme=cg", "Hydro.scheme=mfv", "TimeIntegration.global_step=true"})},
      {"orszag_tang_2d-vp-mfm-bins-t2", "orszag_tang_2d",
       with({"MHD.scheme=vp", "TimeIntegration.global_step=false", "Runtime.threads=2"})},
      {"orszag_tang_2d-vp-mfv-global-t1", "orszag_tang_2d",
       with({"MHD.scheme=vp", "Hydro.scheme=mfv", "TimeIntegration.global_step=true"})},
      {"orszag_tang_2d-ep-mfm-bins-t1", "orszag_tang_2d", with({"MHD.scheme=ep", "TimeIntegration.global_step=false"})},
      {"sedov_2d-none-mfm-bins-t2",
       "sedov_2d",
       {"Scene.resolution=32", "TimeIntegration.max_steps=30", "Runtime.threads=2", "Runtime.task_size=64"}},
      {"mhd_blast_2d-vp-mfv-bins-t1",
       "mhd_blast_2d",
       {"Scene.resolution=24", "MHD.scheme=vp", "Hydro.scheme=mfv", "TimeIntegration.max_steps=20",
        "Runtime.task_size=64"}},
      {"gresho_2d-none-mfv-global-t2",
       "gresho_2d",
       {"Scene.resolution=24", "Hydro.scheme=mfv", "TimeIntegration.max_steps=15", "Runtime.threads=2",
        "TimeIntegration.global_step=true"}},
  });
}

TEST_CASE("checksum regression set: 3D", "[regression][checksum]") {
  const std::vector<std::string> ot{"Scene.resolution=12", "TimeIntegration.max_steps=8", "Runtime.task_size=64"};
  auto with = [&](std::vector<std::string> extra) {
    auto s = ot;
    s.insert(s.end(), extra.begin(), extra.end());
    return s;
  };
  check_cases({
      {"orszag_tang_3d-vp-mfm-global-t2", "orszag_tang_3d",
       with({"MHD.scheme=vp", "Runtime.threads=2", "TimeIntegration.global_step=true"})},
      {"orszag_tang_3d-direct-mfv-bins-t1", "orszag_tang_3d",
       with({"MHD.scheme=direct", "Hydro.scheme=mfv", "TimeIntegration.global_step=false"})},
  });
}

// Box::lo: a run keeps positions about the box centre so that the point reflection x -> -x is
// exact in floating point; what it writes stays in the box's own [0, L).
TEST_CASE("positions are kept about the box centre and written from its corner: Orszag-Tang starts mirror-exact",
          "[regression][symmetry]") {
  auto sim = test::quiet_sim("orszag_tang_2d", {"Scene.resolution=16", "MHD.scheme=vp"});
  const Particles& p = sim->particles();
  const Box& box = sim->box();
  REQUIRE(box.lo[0] == -0.5);
  REQUIRE(box.lo[1] == -0.5);
  std::map<std::pair<double, double>, std::size_t> at;
  for (std::size_t i = 0; i < p.n; ++i) {
    CHECK((p.x[0][i] >= -0.5 && p.x[0][i] < 0.5 && p.x[1][i] >= -0.5 && p.x[1][i] < 0.5));
    at[{p.x[0][i], p.x[1][i]}] = i;
  }
  // The mirror of every particle is a particle, with the mirrored velocity and the same A_z to
  // the last bit (the scene's fields are odd and even in x - 1/2).
  long unmatched = 0, differ = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    const auto m = at.find({-p.x[0][i], -p.x[1][i]});
    if (m == at.end()) {
      ++unmatched;
      continue;
    }
    const std::size_t j = m->second;
    differ +=
        p.v[0][j] != -p.v[0][i] || p.v[1][j] != -p.v[1][i] || p.extra[j * p.n_extra + 2] != p.extra[i * p.n_extra + 2];
  }
  CHECK(unmatched == 0);
  CHECK(differ == 0);
  // The wrap maps mirrors onto mirrors, on both sides of each edge.
  for (double x : {0.3, 0.5, 0.5 + 1e-17, 0.75, 1.25, 0.4999999999999999, -0.2}) {
    double a = x, b = -x;
    wrap_position(a, 1.0, -0.5);
    wrap_position(b, 1.0, -0.5);
    INFO("x = " << x);
    CHECK((a >= -0.5 && a < 0.5));
    if (a != -0.5 && b != -0.5) CHECK(b == -a);  // -0.5 is in the box, +0.5 is not
  }
  // Snapshots add L/2 back: the lattice's cell centres, in [0, 1).
  const std::vector<io::Dataset> ds = sim->export_datasets();
  const io::Dataset& X = test::field(ds, "Coordinates");
  for (std::size_t i = 0; i < p.n; ++i) {
    CHECK(X.f[3 * i] == p.x[0][i] + 0.5);
    CHECK(X.f[3 * i + 1] == p.x[1][i] + 0.5);
  }
  CHECK(*std::min_element(X.f.begin(), X.f.end()) >= 0.0);
  CHECK(*std::max_element(X.f.begin(), X.f.end()) < 1.0);
}
