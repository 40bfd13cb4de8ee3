// The roofs of one core, measured with the compiler and flags of the build it is part of
// (docs/performance.md, "Roofline"): the double-precision arithmetic rate of independent
// multiply-add chains, the rate of scalar divisions and square roots, and the memory bandwidth of the STREAM triad
// (McCalpin 1995) on arrays far larger than the last-level cache. Prints one JSON object.
//
//   vpmhd_machine [--mib N] [--threads T]
//
// N: MiB per triad array (default 256). T: the triad runs on T threads at once, each on its own
// arrays, and triad_gbs is their sum (default 1): whether the cores of a node share its
// bandwidth, the question a thread-scaling figure asks of a memory-bound pass. With T >= 2 it
// also times a dependent walk through 2 MiB of cache lines just written by the first CPU, walked
// by that CPU and by the second (latency_own_ns, latency_other_ns): what a task pays for a cell
// whose lines another core touched last.
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <barrier>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

// 32 independent chains a = a * x + y: enough to cover the latency of the multiply and the add
// on every pipe at the build's vector width; 2 flops per element per iteration.
double arithmetic_rate(double& sink) {
  constexpr int kChains = 32;
  alignas(64) double a[kChains];
  for (int k = 0; k < kChains; ++k) a[k] = 1.0 + 1e-3 * k;
  const double x = 0.999999999, y = 1e-9;
  double best = 0;
  for (int rep = 0; rep < 5; ++rep) {
    const long iters = 20'000'000;
    const auto t0 = clock_type::now();
    for (long it = 0; it < iters; ++it)
      for (int k = 0; k < kChains; ++k) a[k] = a[k] * x + y;
    const double dt = seconds_since(t0);
    best = std::max(best, 2.0 * kChains * static_cast<double>(iters) / dt);
  }
  for (int k = 0; k < kChains; ++k) sink += a[k];
  return best;
}

// Independent scalar divisions and square roots, one chain each: the rate of the unit that
// serves both, which the face solves lean on (the scalar form, as the solver code compiles to).
[[gnu::optimize("no-tree-vectorize")]] double divide_sqrt_rate(double& sink) {
  constexpr int kChains = 16;
  double a[kChains], b[kChains];
  for (int k = 0; k < kChains; ++k) {
    a[k] = 1.0 + 1e-3 * k;
    b[k] = 2.0 + 1e-3 * k;
  }
  double best = 0;
  for (int rep = 0; rep < 5; ++rep) {
    const long iters = 2'000'000;
    const auto t0 = clock_type::now();
    for (long it = 0; it < iters; ++it)
      for (int k = 0; k < kChains; ++k) {
        a[k] = 1.5 / a[k];
        b[k] = std::sqrt(b[k]) + 1.0;
      }
    const double dt = seconds_since(t0);
    best = std::max(best, 2.0 * kChains * static_cast<double>(iters) / dt);
  }
  for (int k = 0; k < kChains; ++k) sink += a[k] + b[k];
  return best;
}

// STREAM's triad a = b + s c, counted as STREAM counts it: 24 bytes per element (the write
// allocation of a is not counted), best of 5. With several threads each repetition starts on a
// barrier and lasts until the slowest thread ends, so the sum is what the threads got together.
double triad_bandwidth(std::size_t n, int threads, double& sink) {
  constexpr int kReps = 5;
  std::vector<std::vector<double>> seconds(threads, std::vector<double>(kReps, 0.0));
  std::vector<double> sinks(threads, 0.0);
  std::barrier sync(threads);
  auto body = [&](int t) {
    std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
    const double s = 3.0;
    for (int rep = 0; rep < kReps; ++rep) {
      sync.arrive_and_wait();
      const auto t0 = clock_type::now();
      for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
      seconds[t][rep] = seconds_since(t0);
      sinks[t] += a[n / 2];
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(body, t);
  body(0);
  for (auto& th : pool) th.join();
  double best = 0;
  for (int rep = 0; rep < kReps; ++rep) {
    double slowest = 0;
    for (int t = 0; t < threads; ++t) slowest = std::max(slowest, seconds[t][rep]);
    best = std::max(best, 24.0 * static_cast<double>(n) * threads / slowest);
  }
  for (double x : sinks) sink += x;
  return best;
}

// The n-th CPU this process may run on, or -1.
int allowed_cpu(int n) {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return -1;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set) && n-- == 0) return c;
  return -1;
}

void pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

// ns per step of a walk through one pointer per 64-byte line in random order (so no prefetcher
// hides the latency), the chain written by CPU `writer` just before CPU `reader` walks it; best
// of 5.
double line_latency_ns(std::size_t kib, int writer, int reader, double& sink) {
  struct alignas(64) Line {
    std::size_t next;
  };
  const std::size_t n = kib * 1024 / sizeof(Line);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), std::mt19937_64(12345));
  std::vector<Line> lines(n);
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    std::thread([&] {
      pin_to(writer);
      for (std::size_t k = 0; k < n; ++k) lines[order[k]].next = order[(k + 1) % n];
    }).join();
    std::thread([&] {
      pin_to(reader);
      std::size_t at = order[0];
      const auto t0 = clock_type::now();
      for (std::size_t k = 0; k < n; ++k) at = lines[at].next;
      best = std::min(best, seconds_since(t0) * 1e9 / static_cast<double>(n));
      sink += static_cast<double>(at);
    }).join();
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  long mib = 256, threads = 1;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--mib" && k + 1 < argc) {
      mib = std::strtol(argv[++k], nullptr, 10);
    } else if (a == "--threads" && k + 1 < argc) {
      threads = std::strtol(argv[++k], nullptr, 10);
    } else {
      std::fprintf(stderr, "vpmhd_machine: unknown option %s; usage: vpmhd_machine [--mib N] [--threads T]\n",
                   a.c_str());
      return 2;
    }
  }
  if (mib < 1) {
    std::fprintf(stderr, "vpmhd_machine: --mib must be at least 1\n");
    return 2;
  }
  if (threads < 1 || threads > 1024) {
    std::fprintf(stderr, "vpmhd_machine: --threads must be between 1 and 1024\n");
    return 2;
  }
  double sink = 0;
  const double flops = arithmetic_rate(sink);
  const double divs = divide_sqrt_rate(sink);
  const std::size_t n = static_cast<std::size_t>(mib) * 1024 * 1024 / sizeof(double);
  const double bw = triad_bandwidth(n, static_cast<int>(threads), sink);
  std::string latency;
  if (const int first = allowed_cpu(0), second = allowed_cpu(1); threads >= 2 && first >= 0 && second >= 0) {
    constexpr std::size_t kKib = 2048;
    const double own = line_latency_ns(kKib, first, first, sink);
    const double other = line_latency_ns(kKib, first, second, sink);
    char buf[160];
    std::snprintf(buf, sizeof buf, ", \"latency_kib\": %zu, \"latency_own_ns\": %.1f, \"latency_other_ns\": %.1f", kKib,
                  own, other);
    latency = buf;
  }
  std::printf(
      "{\"peak_gflops\": %.3f, \"div_sqrt_per_ns\": %.3f, \"triad_gbs\": %.3f, \"triad_mib_per_array\": %ld, "
      "\"triad_threads\": %ld%s, \"checksum\": %.6g}\n",
      flops * 1e-9, divs * 1e-9, bw * 1e-9, mib, threads, latency.c_str(), sink);
  return 0;
}
