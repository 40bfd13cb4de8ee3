#include "tasks/graph.hpp"

#include <tbb/flow_graph.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <mutex>

namespace vpmhd::tasks {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct TaskGraph::Flow {
  tbb::flow::graph g;
  tbb::flow::broadcast_node<tbb::flow::continue_msg> start{g};
  std::vector<std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>>> nodes;
  const std::function<void(const Task&)>* body = nullptr;
  bool record = false;
  std::vector<TaskRecord>* records = nullptr;
  std::mutex mutex;
};

int TaskGraph::add(const Task& t) {
  tasks_.push_back(t);
  return static_cast<int>(tasks_.size()) - 1;
}

TaskGraph::TaskGraph(const Cells& cs, const std::vector<ExtraPass>& extra, const std::vector<char>& active_in) {
  const int ntop = cs.n_top;
  auto count_of = [&](int c) { return cs.cells[c].count; };
  std::vector<char> active(active_in);
  if (active.empty()) active.assign(ntop, 1);
  for (int c = 0; c < ntop; ++c)
    if (count_of(c) == 0) active[c] = 0;
  std::vector<char> needed(active);
  for (const auto& pr : cs.pairs)
    if (active[pr.ci] || active[pr.cj]) needed[pr.ci] = needed[pr.cj] = 1;
  std::vector<int> drift(ntop, -1), ghost(ntop, -1), gghost(ntop, -1), endflux(ntop, -1), kick(ntop, -1),
      step(ntop, -1);
  for (int c = 0; c < ntop; ++c)
    if (needed[c]) drift[c] = add({TaskType::drift, c, -1, -1, 0, count_of(c)});

  // Pairs ordered by offset class then by the parity of ci along the offset's leading axis:
  // pairs of one colour share no cell, so the conflict chains stay short.
  std::vector<int> order(cs.pairs.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  auto colour = [&](const CellPair& pr) {
    const int c = pr.ci;
    const int ijk[3] = {c % cs.n[0], (c / cs.n[0]) % cs.n[1], c / (cs.n[0] * cs.n[1])};
    const int cj = pr.cj;
    const int jk[3] = {cj % cs.n[0], (cj / cs.n[0]) % cs.n[1], cj / (cs.n[0] * cs.n[1])};
    for (int d = 0; d < 3; ++d)
      if (ijk[d] != jk[d] || pr.shift[d] != 0) return ijk[d] % 2;
    return 0;
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const auto& pa = cs.pairs[a];
    const auto& pb = cs.pairs[b];
    if (pa.offset_class != pb.offset_class) return pa.offset_class < pb.offset_class;
    return colour(pa) < colour(pb);
  });

  // One self/pair pass: tasks, their entry dependencies and per-cell conflict chains.
  // Returns, per cell, the last task of its chain.
  auto pass = [&](TaskType self_t, TaskType pair_t, const std::vector<int>& entry) {
    std::vector<int> last(ntop, -1);
    auto chain = [&](int c, int t) {
      edge(last[c] >= 0 ? last[c] : entry[c], t);
      last[c] = t;
    };
    for (int c = 0; c < ntop; ++c) {
      if (!active[c]) continue;
      const int t = add({self_t, c, -1, -1, 0, count_of(c)});
      chain(c, t);
    }
    for (int k : order) {
      const auto& pr = cs.pairs[k];
      if (count_of(pr.ci) == 0 || count_of(pr.cj) == 0) continue;
      if (!active[pr.ci] && !active[pr.cj]) continue;
      const int t = add({pair_t, pr.ci, pr.cj, k, 0, count_of(pr.ci) + count_of(pr.cj)});
      chain(pr.ci, t);
      if (pr.cj != pr.ci) chain(pr.cj, t);
      // The pair also needs the other cell's entry task; the chain start gives it only for
      // the first task of each chain, so add it explicitly.
      edge(entry[pr.ci], t);
      edge(entry[pr.cj], t);
    }
    for (int c = 0; c < ntop; ++c)
      if (last[c] < 0) last[c] = entry[c];
    return last;
  };
  // A drifted neighbour that is not active has no ghosts: its pass entries stay its drift.
  auto finish = [&](TaskType type, const std::vector<int>& last, std::vector<int>& out) {
    for (int c = 0; c < ntop; ++c) {
      if (!active[c]) {
        out[c] = drift[c];
        continue;
      }
      out[c] = add({type, c, -1, -1, 0, count_of(c)});
      edge(last[c], out[c]);
    }
  };

  finish(TaskType::ghost, pass(TaskType::density_self, TaskType::density_pair, drift), ghost);
  finish(TaskType::gradient_ghost, pass(TaskType::gradient_self, TaskType::gradient_pair, ghost), gghost);
  std::vector<int> flux_entry = gghost;
  for (const ExtraPass& x : extra) {
    std::vector<int> xghost(ntop, -1);
    finish(x.ghost, pass(x.self, x.pair, flux_entry), xghost);
    flux_entry = xghost;
  }
  auto flast = pass(TaskType::flux_self, TaskType::flux_pair, flux_entry);
  for (int c = 0; c < ntop; ++c) {
    if (!active[c]) continue;
    endflux[c] = add({TaskType::end_flux, c, -1, -1, 0, count_of(c)});
    edge(flast[c], endflux[c]);
    kick[c] = add({TaskType::kick, c, -1, -1, 0, count_of(c)});
    edge(endflux[c], kick[c]);
    step[c] = add({TaskType::timestep, c, -1, -1, 0, count_of(c)});
    edge(kick[c], step[c]);
  }
  // Remove duplicate edges (a pair's entry edge may repeat its chain edge).
  std::sort(edges_.begin(), edges_.end());
  edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
}

TaskGraph::~TaskGraph() = default;

void TaskGraph::run(const std::function<void(const Task&)>& body, bool serial, bool record,
                    std::vector<TaskRecord>* records) {
  if (serial) {
    for (std::size_t k = 0; k < tasks_.size(); ++k) {
      const std::int64_t t0 = record ? now_ns() : 0;
      body(tasks_[k]);
      if (record) records->push_back({static_cast<int>(k), 0, t0, now_ns()});
    }
    return;
  }
  if (!flow_) {
    flow_ = std::make_unique<Flow>();
    Flow* f = flow_.get();
    f->nodes.reserve(tasks_.size());
    for (std::size_t k = 0; k < tasks_.size(); ++k) {
      const int id = static_cast<int>(k);
      f->nodes.push_back(std::make_unique<tbb::flow::continue_node<tbb::flow::continue_msg>>(
          f->g, [this, f, id](const tbb::flow::continue_msg&) {
            if (!f->record) {
              (*f->body)(tasks_[id]);
              return;
            }
            const std::int64_t t0 = now_ns();
            (*f->body)(tasks_[id]);
            const std::int64_t t1 = now_ns();
            const int thread = tbb::this_task_arena::current_thread_index();
            std::lock_guard<std::mutex> lock(f->mutex);
            f->records->push_back({id, thread, t0, t1});
          }));
    }
    std::vector<char> has_pred(tasks_.size(), 0);
    for (auto [a, b] : edges_) {
      tbb::flow::make_edge(*f->nodes[a], *f->nodes[b]);
      has_pred[b] = 1;
    }
    for (std::size_t k = 0; k < tasks_.size(); ++k)
      if (!has_pred[k]) tbb::flow::make_edge(f->start, *f->nodes[k]);
  }
  flow_->body = &body;
  flow_->record = record;
  flow_->records = records;
  flow_->start.try_put(tbb::flow::continue_msg());
  flow_->g.wait_for_all();
}

}  // namespace vpmhd::tasks
