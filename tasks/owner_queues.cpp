#include "tasks/owner_queues.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include <tbb/global_control.h>

namespace vpmhd::tasks {

OwnedGraph owned_graph(int n, const std::vector<std::pair<int, int>>& edges, std::vector<int> owner,
                       std::vector<char> urgent) {
  OwnedGraph g;
  g.n = n;
  g.npred.assign(n, 0);
  g.succ_first.assign(n + 1, 0);
  for (auto [a, b] : edges) {
    ++g.succ_first[a + 1];
    ++g.npred[b];
  }
  for (int k = 0; k < n; ++k) g.succ_first[k + 1] += g.succ_first[k];
  g.succ.resize(edges.size());
  std::vector<int> fill(g.succ_first.begin(), g.succ_first.end() - 1);
  for (auto [a, b] : edges) g.succ[fill[a]++] = b;
  g.owner = std::move(owner);
  g.urgent = std::move(urgent);
  return g;
}

namespace {

// A spinning core's hint (no system call: a yield is one, and costs microseconds on a virtual
// machine).
void cpu_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// One run of one graph: the ready queues and the predecessor counts left.
class Job {
 public:
  Job(const OwnedGraph& g, int threads, const RunOne& run_one)
      : g_(g), threads_(threads), run_one_(run_one), queues_(threads), preds_(new std::atomic<int>[g.n]) {
    left_.store(g.n, std::memory_order_relaxed);
    for (int k = 0; k < g.n; ++k) {
      preds_[k].store(g.npred[k], std::memory_order_relaxed);
      if (g.npred[k] == 0) push(k);
    }
    done_ = [this](int k) { complete(k); };
  }

  void work(int thread) {
    while (left_.load(std::memory_order_acquire) > 0 && !failed_.load(std::memory_order_acquire)) {
      const int k = pop(thread);
      if (k < 0) {
        std::this_thread::yield();
        continue;
      }
      bool finished;
      try {
        finished = run_one_(k, thread, done_);
      } catch (...) {
        fail(std::current_exception());
        return;
      }
      if (finished) complete(k);
    }
  }

  void rethrow() {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  struct Queue {
    std::mutex m;
    std::deque<int> urgent, normal;
  };

  int owner(int k) const { return g_.owner[k] % threads_; }

  void push(int k) {
    Queue& q = queues_[owner(k)];
    std::lock_guard<std::mutex> lock(q.m);
    (g_.urgent[k] ? q.urgent : q.normal).push_back(k);
  }

  // The newest of one's own (the cell just worked on is still in cache), else another's oldest.
  int pop(int thread) {
    for (int o = 0; o < threads_; ++o) {
      Queue& q = queues_[(thread + o) % threads_];
      std::lock_guard<std::mutex> lock(q.m);
      for (std::deque<int>* d : {&q.urgent, &q.normal}) {
        if (d->empty()) continue;
        int k;
        if (o == 0) {
          k = d->back();
          d->pop_back();
        } else {
          k = d->front();
          d->pop_front();
        }
        return k;
      }
    }
    return -1;
  }

  void complete(int k) {
    for (int e = g_.succ_first[k]; e < g_.succ_first[k + 1]; ++e) {
      const int s = g_.succ[e];
      if (preds_[s].fetch_sub(1, std::memory_order_acq_rel) == 1) push(s);
    }
    left_.fetch_sub(1, std::memory_order_acq_rel);
  }

  void fail(std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    if (!error_) error_ = e;
    failed_.store(true, std::memory_order_release);
  }

  const OwnedGraph& g_;
  const int threads_;
  const RunOne& run_one_;
  std::vector<Queue> queues_;
  std::unique_ptr<std::atomic<int>[]> preds_;
  std::atomic<int> left_{0};
  std::atomic<bool> failed_{false};
  std::mutex error_mutex_;
  std::exception_ptr error_;
  std::function<void(int)> done_;
};

std::atomic<std::int64_t> pool_spin_us{200};

// The process's threads beyond the caller's. They wait for a job between graphs: first spinning
// for a while (set_pool_spin), since the next job (the sweep after a graph, the next step's
// graph) comes within tens of microseconds, and waking a sleeping thread costs about as much on
// a virtual machine; then asleep on a condition variable.
class Pool {
 public:
  void run(Job& job, int threads) {
    std::lock_guard<std::mutex> one_at_a_time(run_mutex_);
    if (static_cast<int>(threads_.size()) != threads - 1) resize(threads - 1);
    {
      std::lock_guard<std::mutex> lock(m_);
      job_ = &job;
      busy_.store(static_cast<int>(threads_.size()), std::memory_order_relaxed);
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    job.work(0);
    if (!spin_until([&] { return busy_.load(std::memory_order_acquire) == 0; })) {
      std::unique_lock<std::mutex> lock(m_);
      idle_.wait(lock, [&] { return busy_.load(std::memory_order_acquire) == 0; });
    }
    std::lock_guard<std::mutex> lock(m_);
    job_ = nullptr;
  }

 private:
  template <class Ready>
  static bool spin_until(Ready ready) {
    const auto until =
        std::chrono::steady_clock::now() + std::chrono::microseconds(pool_spin_us.load(std::memory_order_relaxed));
    for (int k = 0;; ++k) {
      if (ready()) return true;
      if ((k & 63) == 63 && std::chrono::steady_clock::now() > until) return false;
      cpu_pause();
    }
  }

  void resize(int n) {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
    threads_.clear();
    stop_ = false;
    // A new thread must wait for the next job, not miss it: it starts from the current generation.
    const std::uint64_t now = generation_.load(std::memory_order_acquire);
    for (int t = 0; t < n; ++t) threads_.emplace_back([this, t, now] { loop(t + 1, now); });
  }

  void loop(int thread, std::uint64_t seen) {
    for (;;) {
      Job* job;
      spin_until([&] { return generation_.load(std::memory_order_acquire) != seen; });
      {
        std::unique_lock<std::mutex> lock(m_);
        wake_.wait(lock, [&] { return generation_.load(std::memory_order_acquire) != seen; });
        seen = generation_.load(std::memory_order_acquire);
        if (stop_) return;
        job = job_;
      }
      job->work(thread);
      std::lock_guard<std::mutex> lock(m_);
      if (busy_.fetch_sub(1, std::memory_order_acq_rel) == 1) idle_.notify_one();
    }
  }

  std::mutex run_mutex_, m_;
  std::condition_variable wake_, idle_;
  std::vector<std::thread> threads_;
  Job* job_ = nullptr;
  std::atomic<int> busy_{0};
  std::atomic<std::uint64_t> generation_{0};
  bool stop_ = false;
};

}  // namespace

void run_owned(const OwnedGraph& g, int threads, const RunOne& run_one) {
  // Never destroyed: a task may end the process (std::exit after an MPI abort, a fault
  // injection) while the other threads are still in its graph, and a destructor joining them
  // would wait for ever.
  static Pool& pool = *new Pool;
  threads = std::max(1, threads);
  Job job(g, threads, run_one);
  if (threads == 1) {
    job.work(0);
  } else {
    pool.run(job, threads);
  }
  job.rethrow();
}

void set_pool_spin(std::chrono::microseconds spin) { pool_spin_us.store(spin.count(), std::memory_order_relaxed); }

void for_each_owned(int n, const std::vector<int>& owner, const std::function<void(int)>& body) {
  const int threads = static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  if (owner.size() != static_cast<std::size_t>(n) || threads < 2) {
    for (int c = 0; c < n; ++c) body(c);
    return;
  }
  const OwnedGraph g = owned_graph(n, {}, owner, std::vector<char>(n, 0));
  run_owned(g, threads, [&](int c, int, const std::function<void(int)>&) {
    body(c);
    return true;
  });
}

}  // namespace vpmhd::tasks
