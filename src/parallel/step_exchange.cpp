#include "parallel/step_exchange.hpp"

#include <mpi.h>

#include <chrono>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>

#include "geometry/walk.hpp"
#include "parallel/mpi_comms.hpp"

namespace vpmhd::parallel {

struct StepExchange::Impl {
  struct In {
    int cell = -1;
    std::vector<char> buf;
    MPI_Request req = MPI_REQUEST_NULL;
    bool arrived = false, ready = false, done = false;
    tasks::TaskGraph::Done cb;
  };
  Impl(const Domain& d, Particles& pp, Cells& c) : dom(d), p(pp), cs(c), comm(step_comm()) {}
  const Domain& dom;
  Particles& p;
  Cells& cs;
  MPI_Comm comm;
  std::vector<In> in;
  std::unordered_map<long long, int> in_of;  // slot * n_top + cell -> index into `in`
  std::vector<std::vector<char>> out;        // one buffer per send task, by (slot, cell)
  std::unordered_map<long long, int> out_of;
  std::mutex mutex;                          // guards In::ready/cb and `posted`
  std::vector<MPI_Request> posted;           // sends handed over by send tasks
  int sends_expected = 0, sends_posted = 0;
  std::thread progress;
  std::atomic<long long> busy_ns{0};

  long long key(const tasks::Task& t) const { return static_cast<long long>(t.slot) * cs.n_top + t.ci; }
  int tag(const tasks::Task& t) const {
    const long long k = key(t);
    if (k > tag_ub()) throw std::runtime_error("halo message tag " + std::to_string(k) + " exceeds MPI_TAG_UB");
    return static_cast<int>(k);
  }

  void unpack(In& r) {
    const std::int64_t t0 = tasks::now_ns();
    const Cell& C = cs.cells[r.cell];
    const char* at = r.buf.data();
    unpack_range(p, C.first, C.count, false, at);
    unpack_tree_hmax(cs, r.cell, at);
    if (at != r.buf.data() + r.buf.size())
      throw std::logic_error("halo message of cell " + std::to_string(r.cell) + " has the wrong size");
    busy_ns.fetch_add(tasks::now_ns() - t0, std::memory_order_relaxed);
  }

  // Tests receives and sends until every receive is unpacked and every send has left. One
  // MPI_Testsome per round over the receives still in flight, and a sleep that doubles (to half
  // a millisecond) while nothing moves, so that the thread takes little from the workers.
  void run_progress() {
    int remaining = static_cast<int>(in.size());
    std::vector<MPI_Request> flying;  // the receives not yet arrived, and which `in` they are
    std::vector<int> which;
    for (std::size_t k = 0; k < in.size(); ++k) {
      flying.push_back(in[k].req);
      which.push_back(static_cast<int>(k));
    }
    std::vector<int> done_idx(in.size());
    std::vector<MPI_Request> sends;
    std::vector<In*> todo;
    auto nap = std::chrono::microseconds(10);
    for (;;) {
      bool moved = false;
      if (!flying.empty()) {
        int n_done = 0;
        MPI_Testsome(static_cast<int>(flying.size()), flying.data(), &n_done, done_idx.data(), MPI_STATUSES_IGNORE);
        if (n_done > 0 && n_done != MPI_UNDEFINED) {
          for (int k = 0; k < n_done; ++k) in[which[done_idx[k]]].arrived = true;
          std::size_t keep = 0;
          for (std::size_t k = 0; k < flying.size(); ++k)
            if (!in[which[k]].arrived) {
              flying[keep] = flying[k];
              which[keep] = which[k];
              ++keep;
            }
          flying.resize(keep);
          which.resize(keep);
          moved = true;
        }
      }
      todo.clear();
      bool all_posted = false;
      {
        std::lock_guard<std::mutex> lock(mutex);
        for (In& r : in)
          if (r.arrived && r.ready && !r.done) {
            r.done = true;
            todo.push_back(&r);
          }
        sends.insert(sends.end(), posted.begin(), posted.end());
        posted.clear();
        all_posted = sends_posted == sends_expected;
      }
      for (In* r : todo) {
        unpack(*r);
        r->cb();
        --remaining;
        moved = true;
      }
      int sends_done = 0;
      if (!sends.empty()) MPI_Testall(static_cast<int>(sends.size()), sends.data(), &sends_done, MPI_STATUSES_IGNORE);
      if (sends_done) sends.clear();
      if (remaining == 0 && all_posted && sends.empty()) return;
      if (moved) {
        nap = std::chrono::microseconds(10);
      } else {
        std::this_thread::sleep_for(nap);
        nap = std::min(2 * nap, std::chrono::microseconds(500));
      }
    }
  }
};

StepExchange::StepExchange(const Domain& dom, Particles& p, Cells& cs, const std::vector<tasks::Task>& tasks,
                           bool async)
    : impl_(std::make_unique<Impl>(dom, p, cs)) {
  Impl& m = *impl_;
  const std::size_t per_particle = packed_bytes(p, false);
  for (const tasks::Task& t : tasks) {
    if (t.type.shape == tasks::Shape::send) {
      m.out_of[m.key(t)] = static_cast<int>(m.out.size());
      m.out.emplace_back();
      m.sends_expected++;
    }
    if (t.type.shape != tasks::Shape::recv) continue;
    Impl::In r;
    r.cell = t.ci;
    std::size_t tree = 0;
    visit_tree(cs, t.ci, [&](int) { ++tree; });
    r.buf.resize(per_particle * cs.cells[t.ci].count + sizeof(double) * tree);
    m.in_of[m.key(t)] = static_cast<int>(m.in.size());
    m.in.push_back(std::move(r));
  }
  // Posted in task order, before any task runs: every message finds its buffer waiting.
  for (const tasks::Task& t : tasks) {
    if (t.type.shape != tasks::Shape::recv) continue;
    Impl::In& r = m.in[m.in_of.at(m.key(t))];
    MPI_Irecv(r.buf.data(), static_cast<int>(r.buf.size()), MPI_BYTE, dom.owner[t.ci], m.tag(t), m.comm, &r.req);
  }
  if (async && (!m.in.empty() || m.sends_expected > 0)) m.progress = std::thread([&m] { m.run_progress(); });
}

StepExchange::~StepExchange() {
  if (impl_ && impl_->progress.joinable()) impl_->progress.join();
}

void StepExchange::send(const tasks::Task& t) {
  Impl& m = *impl_;
  const std::int64_t t0 = tasks::now_ns();
  std::vector<char>& buf = m.out[m.out_of.at(m.key(t))];
  const Cell& C = m.cs.cells[t.ci];
  buf.clear();
  pack_range(m.p, C.first, C.count, false, buf);
  pack_tree_hmax(m.cs, t.ci, buf);
  std::vector<MPI_Request> reqs;
  for (int r : m.dom.dests[t.ci]) {
    reqs.emplace_back();
    MPI_Isend(buf.data(), static_cast<int>(buf.size()), MPI_BYTE, r, m.tag(t), m.comm, &reqs.back());
  }
  m.busy_ns.fetch_add(tasks::now_ns() - t0, std::memory_order_relaxed);
  std::lock_guard<std::mutex> lock(m.mutex);
  m.posted.insert(m.posted.end(), reqs.begin(), reqs.end());
  m.sends_posted++;
  bytes_sent_ += static_cast<long long>(buf.size() * reqs.size());
  messages_sent_ += static_cast<long>(reqs.size());
}

void StepExchange::recv_wait(const tasks::Task& t) {
  Impl& m = *impl_;
  Impl::In& r = m.in[m.in_of.at(m.key(t))];
  MPI_Wait(&r.req, MPI_STATUS_IGNORE);
  r.arrived = r.ready = r.done = true;
  m.unpack(r);
}

void StepExchange::recv_async(const tasks::Task& t, tasks::TaskGraph::Done done) {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mutex);
  Impl::In& r = m.in[m.in_of.at(m.key(t))];
  r.cb = std::move(done);
  r.ready = true;
}

double StepExchange::busy_seconds() const { return 1e-9 * static_cast<double>(impl_->busy_ns.load()); }

void StepExchange::finish() {
  Impl& m = *impl_;
  if (m.progress.joinable()) {
    m.progress.join();
    return;
  }
  if (!m.posted.empty()) MPI_Waitall(static_cast<int>(m.posted.size()), m.posted.data(), MPI_STATUSES_IGNORE);
  m.posted.clear();
}

}  // namespace vpmhd::parallel
