// Checkpoints and restarts (docs/user_guide.md, "Restarts"): a run continued from a checkpoint in
// a new Simulation, with another thread count, ends bitwise where the uninterrupted run ends —
// every exported dataset, every snapshot and every statistics row (but the wall-clock column).
#include <catch2/catch.hpp>

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "harness.hpp"
#include "io/checkpoint.hpp"
#include "io/run_directory.hpp"

using namespace vpmhd;
namespace fs = std::filesystem;

namespace {

// A run with output into dir, to its end; the parameters live as long as the test.
std::uint64_t run_into(const fs::path& dir, const std::string& scene, std::vector<std::string> sets, int threads) {
  sets.push_back("Snapshots.directory=" + dir.string());
  sets.push_back("Statistics.progress=false");
  const config::Params prm = test::scene_params(scene, sets);
  RunOptions o;
  o.quiet = true;
  o.threads = threads;
  auto sim = make_simulation(prm, o);
  REQUIRE(sim->run() == 0);
  return test::state_hash(*sim);
}

// statistics.csv or timesteps.txt without the wall-clock column (and the finish line's timing).
std::vector<std::string> rows(const fs::path& file, int wall_column, char sep) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# finished", 0) == 0) continue;
    std::istringstream cols(line);
    std::string col, kept;
    for (int k = 0; std::getline(cols, col, sep); ++k)
      if (k != wall_column) kept += col + sep;
    out.push_back(kept);
  }
  return out;
}

std::vector<std::string> snapshots(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".hdf5") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

double run_state_attr(const std::string& file, const char* name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t g = H5Gopen2(f, "RunState", H5P_DEFAULT);
  const hid_t a = H5Aopen(g, name, H5P_DEFAULT);
  double v = -1;
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  H5Gclose(g);
  H5Fclose(f);
  return v;
}

struct Case {
  const char* name;
  const char* scene;
  std::vector<std::string> sets;
  int steps, at;  // the run's length and the step of the checkpoint it restarts from
};

// N steps uninterrupted (1 thread) against: N steps with a checkpoint at step k (as if the run
// were killed after it wrote beyond the checkpoint), then a restart from step k with 2 threads.
void check_restart(const Case& c) {
  INFO("case " << c.name);
  test::TempDir a, b;
  auto sets = c.sets;
  sets.push_back("TimeIntegration.max_steps=" + std::to_string(c.steps));
  const std::uint64_t full = run_into(a.path / "out", c.scene, sets, 1);
  auto with_ckpt = sets;
  with_ckpt.insert(with_ckpt.end(), {"Restarts.enabled=true", "Restarts.delta_steps=" + std::to_string(c.at)});
  run_into(b.path / "out", c.scene, with_ckpt, 1);
  const std::string first = io::checkpoint_path((b.path / "out").string(), 1);
  REQUIRE(io::read_checkpoint_info(first).steps == c.at);
  std::ofstream(b.path / "out/restart/latest") << "checkpoint_0001.h5\n";
  CHECK(run_state_attr(first, "drift_since_rebuild") > 0);  // mid-way between two cell rebuilds

  RunOptions o;
  o.quiet = true;
  o.threads = 2;
  auto sim = make_restarted_simulation(io::find_checkpoint((b.path / "out").string()), o);
  REQUIRE(sim->steps_done() == c.at);
  REQUIRE(sim->run() == 0);
  CHECK(sim->steps_done() == c.steps);
  CHECK(test::state_hash(*sim) == full);
  CHECK(rows(a.path / "out/statistics.csv", 14, ',') == rows(b.path / "out/statistics.csv", 14, ','));
  CHECK(rows(a.path / "out/timesteps.txt", 6, ' ') == rows(b.path / "out/timesteps.txt", 6, ' '));
  const auto names = snapshots(a.path / "out");
  REQUIRE(names == snapshots(b.path / "out"));
  for (const auto& n : names) {
    INFO("snapshot " << n);
    const auto x = io::read_snapshot((a.path / "out" / n).string()),
               y = io::read_snapshot((b.path / "out" / n).string());
    CHECK(x.header.time == y.header.time);
    for (const auto& [name, d] : x.data) {
      INFO("dataset " << name);
      REQUIRE(y.data.count(name) == 1);
      CHECK(d.f == y.data.at(name).f);
      CHECK(d.i == y.data.at(name).i);
    }
  }
}

}  // namespace

TEST_CASE("a restarted run is bitwise the uninterrupted one", "[restart][integration]") {
  const std::vector<std::string> ot{"Scene.resolution=16", "Runtime.task_size=32"};
  auto with = [](std::vector<std::string> s, std::vector<std::string> extra) {
    s.insert(s.end(), extra.begin(), extra.end());
    return s;
  };
  check_restart({"2D vp, individual steps", "orszag_tang_2d",
                 with(ot, {"MHD.scheme=vp", "TimeIntegration.global_step=false"}), 12, 7});
  check_restart({"2D direct MFV", "orszag_tang_2d", with(ot, {"MHD.scheme=direct", "Hydro.scheme=mfv"}), 10, 6});
  // The compensation of what inactive particles bank outlives the step: the checkpoint keeps it.
  check_restart(
      {"2D vp, individual steps, order-independent sums", "orszag_tang_2d",
       with(ot, {"MHD.scheme=vp", "TimeIntegration.global_step=false", "Runtime.order_independent_sums=true"}), 12, 7});
  check_restart({"3D cg",
                 "orszag_tang_3d",
                 {"Scene.resolution=8", "Runtime.task_size=32", "MHD.scheme=cg", "TimeIntegration.global_step=false"},
                 6,
                 4});
  // The shearing box is the scene's, not the checkpoint's: its images and sources must come back.
  check_restart({"2D vp shearing box, paper gauge, radial flow, individual steps",
                 "mri_2d",
                 {"Scene.resolution=16", "Runtime.task_size=32", "ShearingBox.gauge=paper",
                  "Scene.velocity=[0.3, 0, 0]", "TimeIntegration.global_step=false"},
                 12,
                 7});
  // Output times on both sides of the checkpoint: the timeline's segments and snapshot numbers go on.
  check_restart({"1D none, output times",
                 "sod_1d",
                 {"Scene.resolution=100", "TimeIntegration.global_step=false", "Snapshots.times=[0.01, 0.06]"},
                 50,
                 27});
}

TEST_CASE("a checkpoint refuses to load when damaged, and vpmhd info says so", "[restart][integration]") {
  test::TempDir d;
  const fs::path out = d.path / "out";
  run_into(out, "sod_1d", {"Scene.resolution=50", "TimeIntegration.max_steps=3", "Restarts.enabled=true"}, 1);
  const std::string path = io::find_checkpoint(out.string());
  std::ostringstream o, e;
  CHECK(app::main_with_args({"info", path}, o, e) == 0);
  CHECK_THAT(o.str(), Catch::Contains("step        3") && Catch::Contains("checksum") && Catch::Contains("ok"));
  {  // flip one value of a particle array in place
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t ds = H5Dopen2(f, "Particles/h", H5P_DEFAULT);
    const hid_t space = H5Dget_space(ds);
    std::vector<double> h(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    H5Sclose(space);
    H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, h.data());
    h[7] *= 1.0000001;
    H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, h.data());
    H5Dclose(ds);
    H5Fclose(f);
  }
  std::ostringstream o2, e2;
  CHECK(app::main_with_args({"info", path}, o2, e2) == 2);
  CHECK_THAT(e2.str(), Catch::Contains("checksum mismatch"));
  std::ostringstream o3, e3;
  CHECK(app::main_with_args({"restart", out.string(), "--quiet"}, o3, e3) == 2);
  CHECK_THAT(e3.str(), Catch::Contains(path) && Catch::Contains("checksum"));
  std::ostringstream o4, e4;
  CHECK(app::main_with_args({"restart", (d.path / "nothing").string()}, o4, e4) == 2);
}
