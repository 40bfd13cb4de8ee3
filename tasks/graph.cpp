#include "tasks/graph.hpp"

#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <mutex>

#include "tasks/owner_queues.hpp"

namespace vpmhd::tasks {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

namespace {

// Appends a task that started at t0 and ends now; several threads may append at once.
void append_record(std::mutex& m, std::vector<TaskRecord>* records, int task, int thread, std::int64_t t0) {
  const std::int64_t t1 = now_ns();
  std::lock_guard<std::mutex> lock(m);
  records->push_back({task, thread, t0, t1});
}

}  // namespace

struct TaskGraph::Flow {
  using msg = tbb::flow::continue_msg;
  using node_t = tbb::flow::continue_node<msg>;
  tbb::flow::graph g;
  tbb::flow::broadcast_node<msg> start{g};
  std::vector<std::unique_ptr<node_t>> nodes;
  // An asynchronous task is two nodes: the one its predecessors count down starts it, and
  // whoever completes it puts a message into the second, which has no predecessors of its own
  // (so it fires on that message) and carries the successors. The graph's wait is reserved in
  // between, so wait_for_all() returns only after every completion.
  std::vector<std::unique_ptr<node_t>> done_nodes;
  std::vector<node_t*> out;  // what a task's successors hang on
  const std::function<void(const Task&)>* body = nullptr;
  const AsyncBody* async = nullptr;
  bool record = false;
  std::vector<TaskRecord>* records = nullptr;
  std::mutex mutex;
};

TaskGraph::TaskGraph() = default;
TaskGraph::~TaskGraph() = default;

int TaskGraph::add(const Task& t) {
  tasks_.push_back(t);
  return static_cast<int>(tasks_.size()) - 1;
}

void TaskGraph::finalise() {
  // A pair's entry edge may repeat its chain edge.
  std::sort(edges_.begin(), edges_.end());
  edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
}

void TaskGraph::run(const std::function<void(const Task&)>& body, Executor exec, bool record,
                    std::vector<TaskRecord>* records, const AsyncBody* async) {
  // Grown inside the graph, the records reallocate under their mutex while the other threads
  // wait for it: 0.15 ms of idle at the start of the first dumped step, which is not the step's.
  if (record) records->reserve(records->size() + tasks_.size());
  if (exec == Executor::serial) {
    for (std::size_t k = 0; k < tasks_.size(); ++k) {
      const std::int64_t t0 = record ? now_ns() : 0;
      body(tasks_[k]);
      if (record) records->push_back({static_cast<int>(k), 0, t0, now_ns()});
    }
    return;
  }
#ifdef VPMHD_THREAD_SANITIZER
  exec = Executor::owner_queues;  // the flow graph's hand-offs are invisible to the sanitizer
#endif
  if (exec == Executor::owner_queues) return run_owned(body, record, records, async);
  if (!flow_) {
    flow_ = std::make_unique<Flow>();
    Flow* f = flow_.get();
    f->nodes.reserve(tasks_.size());
    f->done_nodes.resize(tasks_.size());
    f->out.resize(tasks_.size());
    for (std::size_t k = 0; k < tasks_.size(); ++k) {
      const int id = static_cast<int>(k);
      const bool is_async = async && tasks_[k].type.shape == Shape::recv;
      const tbb::flow::node_priority_t prio = tasks_[k].urgent ? 1 : tbb::flow::no_priority;
      f->nodes.push_back(std::make_unique<Flow::node_t>(f->g, [this, f, id, is_async](const Flow::msg&) {
        if (is_async) return start_async(f, id);
        if (!f->record) {
          (*f->body)(tasks_[id]);
          return;
        }
        const std::int64_t t0 = now_ns();
        (*f->body)(tasks_[id]);
        append_record(f->mutex, f->records, id, tbb::this_task_arena::current_thread_index(), t0);
      }, prio));
      f->out[k] = f->nodes.back().get();
      if (!is_async) continue;
      f->done_nodes[k] = std::make_unique<Flow::node_t>(f->g, [](const Flow::msg&) {});
      f->out[k] = f->done_nodes[k].get();
    }
    std::vector<char> has_pred(tasks_.size(), 0);
    for (auto [a, b] : edges_) {
      tbb::flow::make_edge(*f->out[a], *f->nodes[b]);
      has_pred[b] = 1;
    }
    for (std::size_t k = 0; k < tasks_.size(); ++k)
      if (!has_pred[k]) tbb::flow::make_edge(f->start, *f->nodes[k]);
  }
  flow_->body = &body;
  flow_->async = async;
  flow_->record = record;
  flow_->records = records;
  flow_->start.try_put(tbb::flow::continue_msg());
  flow_->g.wait_for_all();
}

void TaskGraph::run_owned(const std::function<void(const Task&)>& body, bool record, std::vector<TaskRecord>* records,
                          const AsyncBody* async) {
  const int threads = static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  if (!owned_) {
    const int n = static_cast<int>(tasks_.size());
    std::vector<int> owner(n, 0);
    std::vector<char> urgent(n, 0);
    for (int k = 0; k < n; ++k) {
      const Task& t = tasks_[k];
      if (t.ci >= 0 && t.ci < static_cast<int>(domains_.size())) owner[k] = domains_[t.ci];
      urgent[k] = t.urgent;
    }
    owned_ = std::make_unique<OwnedGraph>(owned_graph(n, edges_, std::move(owner), std::move(urgent)));
  }
  std::mutex mutex;
  tasks::run_owned(*owned_, threads, [&](int k, int thread, const std::function<void(int)>& done) {
    const std::int64_t t0 = record ? now_ns() : 0;
    if (async && tasks_[k].type.shape == Shape::recv) {
      (*async)(tasks_[k], [&done, &mutex, record, records, k, thread, t0] {
        if (record) append_record(mutex, records, k, thread, t0);
        done(k);
      });
      return false;
    }
    body(tasks_[k]);
    if (record) append_record(mutex, records, k, thread, t0);
    return true;
  });
}

void TaskGraph::start_async(Flow* f, int id) {
  f->g.reserve_wait();
  const std::int64_t t0 = f->record ? now_ns() : 0;
  const int thread = tbb::this_task_arena::current_thread_index();
  (*f->async)(tasks_[id], [f, id, t0, thread] {
    if (f->record) append_record(f->mutex, f->records, id, thread, t0);
    f->done_nodes[id]->try_put(Flow::msg());
    f->g.release_wait();
  });
}

GraphBuilder::GraphBuilder(TaskGraph& g, const Cells& cs, std::vector<char> active, std::vector<char> local,
                           const std::vector<std::vector<int>>* dests)
    : g_(g), cs_(cs), dests_(dests) {
  const int ntop = cs.n_top;
  has_active_ = std::move(active);
  if (has_active_.empty()) has_active_.assign(ntop, 1);
  for (int c = 0; c < ntop; ++c)
    if (cs.cells[c].count == 0) has_active_[c] = 0;
  local_ = std::move(local);
  if (local_.empty()) local_.assign(ntop, 1);
  active_.assign(ntop, 0);
  for (int c = 0; c < ntop; ++c) active_[c] = has_active_[c] && local_[c];
  needed_ = active_;
  for (const auto& pr : cs.pairs)
    if (runs(pr)) needed_[pr.ci] = needed_[pr.cj] = 1;

  // Pairs ordered by offset class then by the parity of ci along the offset's leading axis:
  // pairs of one colour share no cell, so the conflict chains stay short.
  order_.resize(cs.pairs.size());
  for (std::size_t k = 0; k < order_.size(); ++k) order_[k] = static_cast<int>(k);
  auto colour = [&](const CellPair& pr) {
    const int c = pr.ci;
    const int ijk[3] = {c % cs.n[0], (c / cs.n[0]) % cs.n[1], c / (cs.n[0] * cs.n[1])};
    const int cj = pr.cj;
    const int jk[3] = {cj % cs.n[0], (cj / cs.n[0]) % cs.n[1], cj / (cs.n[0] * cs.n[1])};
    for (int d = 0; d < 3; ++d)
      if (ijk[d] != jk[d] || pr.image.dx[d] != 0) return ijk[d] % 2;
    return 0;
  };
  std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) {
    const auto& pa = cs.pairs[a];
    const auto& pb = cs.pairs[b];
    if (pa.offset_class != pb.offset_class) return pa.offset_class < pb.offset_class;
    return colour(pa) < colour(pb);
  });
}

// SWIFT's lesson: the work whose results other ranks wait for goes first.
int GraphBuilder::add(Task t) {
  if (dests_) {
    const bool a = t.ci >= 0 && local_[t.ci] && !(*dests_)[t.ci].empty();
    const bool b = t.cj >= 0 && local_[t.cj] && !(*dests_)[t.cj].empty();
    t.urgent = a || b;
  }
  return g_.add(t);
}

// A pair runs here when both cells hold particles, one of them is active and one is this rank's.
bool GraphBuilder::runs(const CellPair& pr) const {
  if (cs_.cells[pr.ci].count == 0 || cs_.cells[pr.cj].count == 0) return false;
  return (has_active_[pr.ci] || has_active_[pr.cj]) && (local_[pr.ci] || local_[pr.cj]);
}

std::vector<int> GraphBuilder::per_cell(std::initializer_list<Shape> shapes, const std::vector<char>& which,
                                        const std::vector<int>& after) {
  std::vector<int> last(cs_.n_top, -1);
  for (int c = 0; c < cs_.n_top; ++c) {
    if (!which[c]) continue;
    int prev = after.empty() ? -1 : after[c];
    for (Shape s : shapes) {
      const int t = add({{s, nullptr}, c, -1, -1, 0, cs_.cells[c].count});
      if (prev >= 0) g_.edge(prev, t);
      prev = t;
    }
    last[c] = prev;
  }
  return last;
}

std::vector<int> GraphBuilder::neighbour_pass(const Pass& pass, const std::vector<int>& entry) {
  const int ntop = cs_.n_top;
  auto count_of = [&](int c) { return cs_.cells[c].count; };
  std::vector<int> last(ntop, -1);
  auto chain = [&](int c, int t) {
    g_.edge(last[c] >= 0 ? last[c] : entry[c], t);
    last[c] = t;
  };
  for (int c = 0; c < ntop; ++c) {
    if (!active_[c]) continue;
    chain(c, add({{Shape::self, &pass}, c, -1, -1, 0, count_of(c)}));
  }
  for (int k : order_) {
    const auto& pr = cs_.pairs[k];
    if (!runs(pr)) continue;
    const int t = add({{Shape::pair, &pass}, pr.ci, pr.cj, k, 0, count_of(pr.ci) + count_of(pr.cj)});
    chain(pr.ci, t);
    if (pr.cj != pr.ci) chain(pr.cj, t);
    // The pair also needs the other cell's entry task; the chain start gives it only for the
    // first task of each chain, so add it explicitly.
    g_.edge(entry[pr.ci], t);
    g_.edge(entry[pr.cj], t);
  }
  for (int c = 0; c < ntop; ++c)
    if (last[c] < 0) last[c] = entry[c];
  return last;
}

std::vector<int> GraphBuilder::ghost(const Pass& pass, const std::vector<int>& last, const std::vector<int>& idle,
                                     int slot) {
  std::vector<int> out(cs_.n_top, -1);
  for (int c = 0; c < cs_.n_top; ++c) {
    if (!active_[c]) {
      out[c] = idle[c];
      continue;
    }
    out[c] = add({{Shape::ghost, &pass}, c, -1, -1, 0, cs_.cells[c].count});
    g_.edge(last[c], out[c]);
    if (dests_ && !(*dests_)[c].empty()) {
      // The next pass of this cell starts after its send, so that whatever waits on this rank
      // for another's cells has already given them this one's.
      const int s = add({{Shape::send, &pass}, c, -1, -1, 0, cs_.cells[c].count, slot});
      g_.edge(out[c], s);
      out[c] = s;
    }
  }
  // Receives after every send of the pass: run in index order no rank waits before it has sent.
  for (int c = 0; c < cs_.n_top; ++c) {
    if (local_[c] || !has_active_[c] || !needed_[c]) continue;
    const int r = g_.add({{Shape::recv, &pass}, c, -1, -1, 0, cs_.cells[c].count, slot});
    g_.edge(last[c], r);
    out[c] = r;
  }
  return out;
}

}  // namespace vpmhd::tasks
