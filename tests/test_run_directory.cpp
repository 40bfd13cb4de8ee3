// What a run does to its output directory and to the machine before it starts: another run's
// outputs are refused unless --overwrite; a run that fails to start leaves them as they were; a
// full disk under statistics.csv is an error; a run too large for memory is refused up front;
// SIGTERM ends a run with a checkpoint from which the restart is bitwise the uninterrupted run.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "harness.hpp"

using namespace vpmhd;
namespace fs = std::filesystem;

namespace {

struct Result {
  int rc;
  std::string out, err;
};

Result cli(std::vector<std::string> args) {
  std::ostringstream o, e;
  const int rc = app::main_with_args(args, o, e);
  return {rc, o.str(), e.str()};
}

std::vector<std::string> sod(const fs::path& dir, long steps) {
  return {"run",       "--scene",
          "sod_1d",    "--quiet",
          "--threads", "1",
          "--set",     "Scene.resolution=60",
          "--set",     "TimeIntegration.max_steps=" + std::to_string(steps),
          "--set",     "Snapshots.directory=" + dir.string()};
}

std::string text(const fs::path& f) {
  std::ifstream in(f);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::pair<int, std::string> shell(const std::string& cmd) {
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  const int st = p ? ::pclose(p) : -1;
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

}  // namespace

TEST_CASE("a directory holding the outputs of another run is refused unless --overwrite", "[integration][io][rundir]") {
  test::TempDir d;
  const fs::path out = d.path / "out";
  REQUIRE(cli(sod(out, 4)).rc == 0);
  const std::string stats = text(out / "statistics.csv");
  fs::copy_file(out / "snapshot_0001.hdf5", out / "snapshot_0007.hdf5");  // a later snapshot of the old run

  const Result again = cli(sod(out, 2));
  CHECK(again.rc == 2);
  CHECK_THAT(again.err, Catch::Contains("Snapshots.directory=") && Catch::Contains("--overwrite"));
  CHECK(std::count(again.err.begin(), again.err.end(), '\n') == 1);
  CHECK(text(out / "statistics.csv") == stats);

  auto failing = sod(out, 2);  // starts, then fails in the first evaluation: the old files stay
  failing.insert(failing.end(),
                 {"--overwrite", "--set", "Kernel.h_max_iterations=1", "--set", "Kernel.h_tolerance=1e-12"});
  const Result failed = cli(failing);
  INFO(failed.err);
  CHECK(failed.rc == 1);
  CHECK(text(out / "statistics.csv") == stats);
  CHECK(fs::exists(out / "snapshot_0007.hdf5"));

  auto over = sod(out, 2);
  over.push_back("--overwrite");
  REQUIRE(cli(over).rc == 0);
  CHECK_FALSE(fs::exists(out / "snapshot_0007.hdf5"));  // no mix of the two runs
  const std::string fresh = text(out / "statistics.csv");
  CHECK(std::count(fresh.begin(), fresh.end(), '\n') == 3);  // header and two steps
}

TEST_CASE("a run too large for the memory is refused by check and run, naming the key", "[unit][memory]") {
  for (const char* cmd : {"check", "run"}) {
    const Result r = cli({cmd, "--scene", "gresho_2d", "--set", "Scene.resolution=100000"});
    INFO(r.err);
    CHECK(r.rc == 2);
    CHECK_THAT(r.err, Catch::Contains("Scene.resolution=100000") && Catch::Contains("GiB"));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  const Result limited = cli({"check", "--scene", "gresho_2d", "--set", "Runtime.max_memory=0.001"});
  CHECK(limited.rc == 2);
  CHECK_THAT(limited.err, Catch::Contains("Runtime.max_memory"));
  const Result ok = cli({"check", "--scene", "gresho_2d"});
  CHECK(ok.rc == 0);
  CHECK_THAT(ok.out, Catch::Contains("memory: about"));
}

TEST_CASE("a full disk under statistics.csv ends the run with exit 1 and one line", "[integration][io][rundir]") {
  test::TempDir d;
  // A file-size limit stands in for a full disk: writes beyond it fail with EFBIG.
  const auto [rc, out] =
      shell("trap '' XFSZ; ulimit -f 6; " + std::string(VPMHD_BINARY) +
            " run --scene sod_1d --quiet --threads 1 --set Scene.resolution=60 --set "
            "Snapshots.write_initial=false --set Snapshots.write_final=false --set Snapshots.times=[] --set "
            "TimeIntegration.max_steps=400 --set TimeIntegration.time_end=5 --set Snapshots.directory=" +
            (d.path / "out").string());
  INFO(out);
  CHECK(rc == 1);
  CHECK_THAT(out, Catch::Contains("write failed (disk full?)"));
}

TEST_CASE("SIGTERM ends a run with a checkpoint and status 143, and the restart is bitwise", "[integration][restart]") {
  test::TempDir d;
  const std::string bin = VPMHD_BINARY;
  const std::string common =
      " --quiet --threads 1 --set Scene.resolution=2000 --set TimeIntegration.max_steps=300"
      " --set TimeIntegration.time_end=5 --set Snapshots.write_initial=false --set Snapshots.directory=";
  REQUIRE(shell(bin + " run --scene sod_1d" + common + (d.path / "full").string()).first == 0);
  // SIGTERM once the run has written 20 statistics rows: mid-run, however slow the build (sanitizers).
  const std::string cut = (d.path / "cut").string();
  const auto [rc, out] = shell("(" + bin + " run --scene sod_1d" + common + cut + " & pid=$!; until [ \"$(wc -l 2>/dev/null < " +
                               cut + "/statistics.csv || echo 0)\" -ge 20 ] || ! kill -0 $pid 2>/dev/null; do "
                               "sleep 0.01; done; kill -TERM $pid; wait $pid)");
  INFO(out);
  REQUIRE(rc == 143);
  CHECK_THAT(out, Catch::Contains("SIGTERM") && Catch::Contains("vpmhd restart"));
  REQUIRE(fs::exists(d.path / "cut/restart/latest"));
  const auto [rc2, out2] = shell(bin + " restart " + (d.path / "cut").string() + " --threads 2 --quiet");
  INFO(out2);
  REQUIRE(rc2 == 0);
  auto body = [](const fs::path& f) {  // statistics without the wall-clock column
    std::ifstream in(f);
    std::string all;
    for (std::string line; std::getline(in, line);) {
      std::stringstream row(line);
      int k = 0;
      for (std::string col; std::getline(row, col, ','); ++k)
        if (k != 14) all += col + ',';  // 14: wall_ms
      all += "\n";
    }
    return all;
  };
  CHECK(body(d.path / "full/statistics.csv") == body(d.path / "cut/statistics.csv"));
  const auto a = io::read_snapshot((d.path / "full/snapshot_0000.hdf5").string());
  const auto b = io::read_snapshot((d.path / "cut/snapshot_0000.hdf5").string());
  for (const auto& [name, x] : a.data) {
    INFO(name);
    CHECK(x.f == b.data.at(name).f);
    CHECK(x.i == b.data.at(name).i);
  }
}
