#include "tasks/thread_executor.hpp"

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

namespace vpmhd::tasks {

void run_on_threads(int n, const std::vector<std::pair<int, int>>& edges, int threads,
                    const std::function<void(int task, int thread)>& run_one) {
  std::vector<std::vector<int>> succ(n);
  std::unique_ptr<std::atomic<int>[]> preds(new std::atomic<int>[n]);
  for (int k = 0; k < n; ++k) preds[k].store(0, std::memory_order_relaxed);
  for (auto [a, b] : edges) {
    succ[a].push_back(b);
    preds[b].fetch_add(1, std::memory_order_relaxed);
  }
  std::mutex m;
  std::condition_variable cv;
  std::deque<int> ready;
  int done = 0;
  for (int k = 0; k < n; ++k)
    if (preds[k].load(std::memory_order_relaxed) == 0) ready.push_back(k);

  auto worker = [&](int thread) {
    for (;;) {
      int k;
      {
        std::unique_lock<std::mutex> lock(m);
        cv.wait(lock, [&] { return !ready.empty() || done == n; });
        if (ready.empty()) return;
        k = ready.front();
        ready.pop_front();
      }
      run_one(k, thread);
      std::vector<int> now_ready;
      for (int s : succ[k])
        if (preds[s].fetch_sub(1, std::memory_order_acq_rel) == 1) now_ready.push_back(s);
      {
        std::lock_guard<std::mutex> lock(m);
        ready.insert(ready.end(), now_ready.begin(), now_ready.end());
        ++done;
      }
      cv.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& th : pool) th.join();
}

}  // namespace vpmhd::tasks
