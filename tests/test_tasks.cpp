// The task runtime as the dumps see it: the Chrome trace is well-formed and lists every task once,
// every task ran once and after all of its predecessors, the VP smoothing and the flux pass
// really overlap (no barrier between them), results do not depend on the thread count or the
// scheduler for any MHD scheme, and nothing is recorded when no step is dumped. The owner
// queues on their own: dependencies, asynchronous completions, a failing task, and the per-cell
// sweeps between graphs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <tbb/global_control.h>

#include "harness.hpp"
#include "tasks/graph.hpp"
#include "tasks/owner_queues.hpp"
#include "time/simulation.hpp"

using namespace vpmhd;

namespace {

// A Simulation keeps a reference to its parameters: keep them alive, at a fixed address, beside it.
struct Run {
  std::unique_ptr<config::Params> prm;
  std::unique_ptr<Simulation> sim;
};

Run make_run(const std::string& scene, std::vector<std::string> sets, const RunOptions& o) {
  sets.push_back("Statistics.progress=false");
  Run r;
  r.prm = std::make_unique<config::Params>(test::scene_params(scene, std::move(sets)));
  r.sim = make_simulation(*r.prm, o);
  return r;
}

RunOptions quiet_options() {
  RunOptions o;
  o.quiet = true;
  o.write_output = false;
  return o;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Braces and brackets outside strings nest properly and close; strings close.
bool balanced_json(const std::string& s) {
  std::vector<char> stack;
  bool in_str = false;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const char c = s[k];
    if (in_str) {
      if (c == '\\')
        ++k;
      else if (c == '"')
        in_str = false;
      continue;
    }
    if (c == '"')
      in_str = true;
    else if (c == '{' || c == '[')
      stack.push_back(c);
    else if (c == '}' || c == ']') {
      if (stack.empty() || stack.back() != (c == '}' ? '{' : '[')) return false;
      stack.pop_back();
    }
  }
  return !in_str && stack.empty();
}

std::size_t count_of(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t k = s.find(what); k != std::string::npos; k = s.find(what, k + what.size())) ++n;
  return n;
}

bool is_type(const tasks::Task& t, const char* a, const char* b) {
  const std::string n = tasks::name(t.type);
  return n == a || n == b;
}

// Total time during which at least one interval of A and at least one of B are open (sweep line).
std::int64_t both_running(const std::vector<std::pair<std::int64_t, std::int64_t>>& a,
                          const std::vector<std::pair<std::int64_t, std::int64_t>>& b) {
  struct Ev {
    std::int64_t t;
    int da, db;
  };
  std::vector<Ev> ev;
  for (auto [s, e] : a) ev.push_back({s, 1, 0}), ev.push_back({e, -1, 0});
  for (auto [s, e] : b) ev.push_back({s, 0, 1}), ev.push_back({e, 0, -1});
  std::sort(ev.begin(), ev.end(), [](const Ev& x, const Ev& y) { return x.t < y.t; });
  std::int64_t total = 0;
  int ca = 0, cb = 0;
  for (std::size_t k = 0; k < ev.size(); ++k) {
    if (k > 0 && ca > 0 && cb > 0) total += ev[k].t - ev[k - 1].t;
    ca += ev[k].da;
    cb += ev[k].db;
  }
  return total;
}

}  // namespace

TEST_CASE("a dumped VP step is a well-formed trace in dependency order with smoothing and fluxes overlapping",
          "[regression][tasks]") {
  const std::string scheduler = GENERATE(as<std::string>{}, "owner_queues", "flow_graph");
  INFO("Runtime.scheduler=" << scheduler);
  test::TempDir dir;
  RunOptions o;
  o.quiet = true;
  o.write_output = true;
  o.dump_steps = {3};
  auto r = make_run("orszag_tang_2d",
                    {"Scene.resolution=64", "MHD.scheme=vp", "Runtime.threads=2", "TimeIntegration.max_steps=3",
                     "Runtime.scheduler=" + scheduler, "Snapshots.directory=" + dir.path.string(),
                     "Snapshots.write_initial=false", "Snapshots.write_final=false"},
                    o);
  REQUIRE(r.sim->run() == 0);
  REQUIRE(r.sim->steps_done() == 3);  // the dumped step is the last one run: records are step 3's
  const auto& gt = r.sim->graph_tasks();
  const auto& edges = r.sim->graph_edges();
  const auto& recs = r.sim->task_records();
  const std::size_t n = gt.size();
  REQUIRE(n > 0);

  SECTION("the Chrome trace JSON is well-formed and lists every task once") {
    const std::string json = slurp((dir.path / "tasks_step_000003.json").string());
    REQUIRE(!json.empty());
    CHECK(json.rfind("{\"displayTimeUnit\"", 0) == 0);
    CHECK(balanced_json(json));
    CHECK(count_of(json, "\"ph\":\"X\"") == n);
    std::vector<int> seen(n, 0);
    std::size_t bad = 0;
    const std::string key = "\"task_id\":";
    for (std::size_t k = json.find(key); k != std::string::npos; k = json.find(key, k + key.size())) {
      const long id = std::strtol(json.c_str() + k + key.size(), nullptr, 10);
      if (id < 0 || id >= static_cast<long>(n))
        ++bad;
      else
        ++seen[id];
    }
    CHECK(bad == 0);
    CHECK(std::count(seen.begin(), seen.end(), 1) == static_cast<long>(n));
    // the other three files are there too
    for (const char* f : {"tasks_step_000003.csv", "tasks_step_000003.dot", "tasks_step_000003_deps.csv"})
      CHECK(std::filesystem::file_size(dir.path / f) > 0);
    const std::string deps = slurp((dir.path / "tasks_step_000003_deps.csv").string());
    CHECK(count_of(deps, "\n") == edges.size() + 1);  // header + one line per edge
  }

  SECTION("every task ran once and after all of its predecessors ended") {
    REQUIRE(recs.size() == n);
    std::vector<int> runs(n, 0);
    std::vector<std::int64_t> start(n, 0), end(n, 0);
    long bad_id = 0, negative = 0;
    for (const auto& rc : recs) {
      if (rc.task < 0 || rc.task >= static_cast<int>(n)) {
        ++bad_id;
        continue;
      }
      ++runs[rc.task];
      start[rc.task] = rc.start_ns;
      end[rc.task] = rc.end_ns;
      negative += rc.end_ns < rc.start_ns;
    }
    REQUIRE(bad_id == 0);
    CHECK(negative == 0);
    CHECK(std::count(runs.begin(), runs.end(), 1) == static_cast<long>(n));
    long violations = 0;
    std::int64_t worst = 0;
    for (auto [a, b] : edges)
      if (start[b] < end[a]) ++violations, worst = std::max(worst, end[a] - start[b]);
    INFO(edges.size() << " edges, " << violations << " violations, worst " << worst << " ns early");
    CHECK(violations == 0);
  }

  SECTION("flux tasks start while VP smoothing tasks are still running elsewhere") {
    std::vector<std::pair<std::int64_t, std::int64_t>> smooth, flux;
    std::int64_t last_smooth_end = std::numeric_limits<std::int64_t>::min();
    for (const auto& rc : recs) {
      const auto& t = gt[rc.task];
      if (is_type(t, "vp_smooth_self", "vp_smooth_pair")) {
        smooth.push_back({rc.start_ns, rc.end_ns});
        last_smooth_end = std::max(last_smooth_end, rc.end_ns);
      } else if (is_type(t, "flux_self", "flux_pair")) {
        flux.push_back({rc.start_ns, rc.end_ns});
      }
    }
    REQUIRE(!smooth.empty());
    REQUIRE(!flux.empty());
    long early = 0;
    for (auto [s, e] : flux) early += s < last_smooth_end;
    const std::int64_t overlap = both_running(smooth, flux);
    WARN(early << " of " << flux.size() << " flux tasks started before the last of " << smooth.size()
               << " vp_smooth tasks ended; vp_smooth and flux ran at the same time for " << overlap * 1e-3 << " us");
    // Both schedulers run a flux task as soon as its cells' smoothing is done.
    CHECK(early > 0);
  }
}

TEST_CASE("1 and 2 threads give identical results for every MHD scheme and either scheduler", "[regression][tasks]") {
  auto run = [](const std::string& scheme, int threads, const char* scheduler) {
    auto r = make_run("orszag_tang_2d",
                      {"Scene.resolution=32", "MHD.scheme=" + scheme, "TimeIntegration.max_steps=20",
                       "Runtime.threads=" + std::to_string(threads), "Runtime.task_size=64",
                       std::string("Runtime.scheduler=") + scheduler},
                      quiet_options());
    while (r.sim->step()) {}
    REQUIRE(r.sim->steps_done() == 20);
    return r.sim->export_datasets();
  };
  const char* scheduler = GENERATE("owner_queues", "flow_graph");
  for (const char* scheme : {"direct", "cg", "vp", "ep"}) {
    INFO("two threads on " << scheduler << " against one on owner_queues");
    const auto a = run(scheme, 1, "owner_queues"), b = run(scheme, 2, scheduler);
    REQUIRE(a.size() == b.size());
    double worst = 0;
    std::string worst_name = "-";
    long long int_diffs = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      INFO(scheme << " dataset " << a[k].name);
      REQUIRE((a[k].name == b[k].name && a[k].f.size() == b[k].f.size() && a[k].i.size() == b[k].i.size()));
      for (std::size_t i = 0; i < a[k].f.size(); ++i) {
        const double x = a[k].f[i], y = b[k].f[i];
        const double scale = std::max(std::fabs(x), std::fabs(y));
        const double rel = scale > 0 ? std::fabs(x - y) / scale : 0.0;  // NaN on either side counts as a difference
        if (!(rel <= worst))
          worst = std::isnan(rel) ? std::numeric_limits<double>::infinity() : rel, worst_name = a[k].name;
      }
      for (std::size_t i = 0; i < a[k].i.size(); ++i) int_diffs += a[k].i[i] != b[k].i[i];
    }
    WARN(scheme << ": largest relative difference 1 vs 2 threads " << worst << " (in " << worst_name << "), "
                << (worst == 0.0 && int_diffs == 0 ? "bitwise identical" : "NOT bitwise identical"));
    CHECK(worst <= 1e-10);
    CHECK(int_diffs == 0);
    // The graph chains tasks that write the same cell in a fixed order, so every sum is taken in
    // the same order whatever thread runs it: the runs must be bitwise identical, not merely close.
    CHECK(worst == 0.0);
  }
}

TEST_CASE("nothing is recorded when no step is dumped", "[unit][tasks]") {
  // Not a timing test: with no dump steps the runtime takes no timestamps and stores no records.
  SECTION("no dump steps at all") {
    auto r = make_run("orszag_tang_2d",
                      {"Scene.resolution=16", "MHD.scheme=vp", "Runtime.threads=2", "TimeIntegration.max_steps=3"},
                      quiet_options());
    r.sim->initialise();
    CHECK(r.sim->task_records().empty());
    while (r.sim->step()) CHECK(r.sim->task_records().empty());
    CHECK(r.sim->steps_done() == 3);
    CHECK(r.sim->task_records().empty());
    CHECK(!r.sim->graph_tasks().empty());
  }
  SECTION("TaskDump.steps without TaskDump.enabled") {
    auto r = make_run("orszag_tang_2d",
                      {"Scene.resolution=16", "Runtime.threads=2", "TimeIntegration.max_steps=3",
                       "TaskDump.enabled=false", "TaskDump.steps=[1, 2, 3]"},
                      quiet_options());
    while (r.sim->step()) CHECK(r.sim->task_records().empty());
    CHECK(r.sim->task_records().empty());
  }
  SECTION("only the dumped step keeps records") {
    RunOptions o = quiet_options();
    o.dump_steps = {2};
    auto r = make_run("orszag_tang_2d", {"Scene.resolution=16", "Runtime.threads=2", "TimeIntegration.max_steps=3"}, o);
    REQUIRE(r.sim->step());
    CHECK(r.sim->task_records().empty());
    REQUIRE(r.sim->step());
    CHECK(r.sim->task_records().size() == r.sim->graph_tasks().size());
    r.sim->step();
    CHECK(r.sim->task_records().empty());
  }
}

namespace {

// A layered random graph: task k depends on up to three earlier tasks; owners alternate in blocks.
tasks::OwnedGraph random_graph(int n, unsigned seed, std::vector<std::pair<int, int>>& edges) {
  unsigned x = seed;
  auto next = [&x] { return x = x * 1664525u + 1013904223u; };
  for (int k = 1; k < n; ++k)
    for (int e = 0; e < 3; ++e)
      if (next() % 4) edges.push_back({static_cast<int>(next() % k), k});
  std::vector<int> owner(n);
  for (int k = 0; k < n; ++k) owner[k] = (k / 37) % 2;
  std::vector<char> urgent(n, 0);
  for (int k = 0; k < n; k += 11) urgent[k] = 1;
  return tasks::owned_graph(n, edges, owner, urgent);
}

}  // namespace

TEST_CASE("owner queues run every task once, after its predecessors, whatever the thread count", "[unit][tasks]") {
  const int threads = GENERATE(1, 2, 3);
  INFO(threads << " threads");
  const int n = 3000;
  std::vector<std::pair<int, int>> edges;
  const tasks::OwnedGraph g = random_graph(n, 12345u, edges);
  std::atomic<long> clock{0};
  std::vector<long> start(n, -1), end(n, -1);
  std::vector<std::atomic<int>> runs(n);
  for (int rep = 0; rep < 3; ++rep) {  // the pool is reused from graph to graph
    for (auto& r : runs) r.store(0);
    tasks::run_owned(g, threads, [&](int k, int, const std::function<void(int)>&) {
      start[k] = clock.fetch_add(1);
      runs[k].fetch_add(1);
      end[k] = clock.fetch_add(1);
      return true;
    });
    long once = 0, early = 0;
    for (int k = 0; k < n; ++k) once += runs[k].load() == 1;
    for (auto [a, b] : edges) early += start[b] < end[a];
    CHECK(once == n);
    CHECK(early == 0);
  }
}

TEST_CASE("owner queues wait for asynchronous tasks completed on another thread and rethrow a task's exception",
          "[unit][tasks]") {
  const int n = 500;
  std::vector<char> async(n, 0);
  for (int k = 5; k < n; k += 50) async[k] = 1;
  std::vector<std::pair<int, int>> edges;
  const tasks::OwnedGraph g = random_graph(n, 777u, edges);

  SECTION("an asynchronous task's successors start only after its completion") {
    std::vector<std::thread> completers;
    std::mutex m;
    std::atomic<long> clock{0};
    std::vector<long> start(n, -1), end(n, -1);
    tasks::run_owned(g, 2, [&](int k, int, const std::function<void(int)>& done) {
      start[k] = clock.fetch_add(1);
      if (!async[k]) {
        end[k] = clock.fetch_add(1);
        return true;
      }
      std::lock_guard<std::mutex> lock(m);
      completers.emplace_back([&, k] {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        end[k] = clock.fetch_add(1);
        done(k);
      });
      return false;
    });
    for (auto& t : completers) t.join();
    long early = 0, missing = 0;
    for (int k = 0; k < n; ++k) missing += end[k] < 0;
    for (auto [a, b] : edges) early += start[b] < end[a];
    CHECK(missing == 0);
    CHECK(early == 0);
  }

  SECTION("a throwing task stops the run and its exception reaches the caller") {
    std::atomic<int> ran{0};
    REQUIRE(g.succ_first[101] > g.succ_first[100]);  // task 100 has successors that must not run
    auto body = [&](int k, int, const std::function<void(int)>&) {
      ran.fetch_add(1);
      if (k == 100) throw std::runtime_error("task 100 failed");
      return true;
    };
    CHECK_THROWS_WITH(tasks::run_owned(g, 2, body), "task 100 failed");
    CHECK(ran.load() < n);  // the tasks after 100 in its chain of successors never ran
    ran.store(0);
    tasks::run_owned(g, 2, [&](int, int, const std::function<void(int)>&) {
      ran.fetch_add(1);
      return true;
    });
    CHECK(ran.load() == n);  // and the pool is usable again
  }
}

TEST_CASE("per-cell sweeps run each cell once, back to back or after the pool has gone to sleep", "[unit][tasks]") {
  const int n = 64;
  std::vector<int> owner(n);
  for (int c = 0; c < n; ++c) owner[c] = c < n / 2 ? 0 : 1;
  std::vector<std::atomic<int>> runs(n);
  auto sweeps = [&](int count, std::chrono::microseconds pause_between) {
    long wrong = 0;
    for (int s = 0; s < count; ++s) {
      for (auto& r : runs) r.store(0);
      tasks::for_each_owned(n, owner, [&](int c) { runs[c].fetch_add(1); });
      for (auto& r : runs) wrong += r.load() != 1;
      std::this_thread::sleep_for(pause_between);
    }
    return wrong;
  };
  SECTION("on two threads") {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    CHECK(sweeps(200, std::chrono::microseconds(0)) == 0);    // the waiting threads still spin
    CHECK(sweeps(20, std::chrono::microseconds(2000)) == 0);  // they have gone to sleep
  }
  SECTION("without domains: one after another, in order, on the calling thread") {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    std::vector<int> order;
    const auto caller = std::this_thread::get_id();
    bool elsewhere = false;
    tasks::for_each_owned(n, {}, [&](int c) {
      order.push_back(c);
      elsewhere = elsewhere || std::this_thread::get_id() != caller;
    });
    CHECK(order.size() == static_cast<std::size_t>(n));
    CHECK(std::is_sorted(order.begin(), order.end()));
    CHECK_FALSE(elsewhere);
  }
}
