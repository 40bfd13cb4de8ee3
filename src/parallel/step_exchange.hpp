#pragma once
// The halo exchange inside a step's task graph: a send task packs an own cell's state after a
// ghost and posts it to every rank holding a copy; a recv task unpacks the owner's message into
// the copy once this rank's tasks of that pass on the cell are done. Receives are posted when
// the step starts and completed by a progress thread that tests them (and the sends) and
// releases each recv task's successors, so no worker thread ever blocks on a message and
// interior cells compute while messages travel. Serially, recv tasks wait in MPI_Wait (the
// recipe puts every receive of a pass after all its sends, so index order cannot deadlock).
#include <atomic>
#include <memory>
#include <vector>

#include "core/particles.hpp"
#include "geometry/cells.hpp"
#include "parallel/domain.hpp"
#include "tasks/graph.hpp"

namespace vpmhd::parallel {

class StepExchange {
 public:
  StepExchange(const Domain& dom, Particles& p, Cells& cs, const std::vector<tasks::Task>& tasks, bool async);
  ~StepExchange();
  StepExchange(const StepExchange&) = delete;
  StepExchange& operator=(const StepExchange&) = delete;

  void send(const tasks::Task& t);
  void recv_wait(const tasks::Task& t);
  void recv_async(const tasks::Task& t, tasks::TaskGraph::Done done);
  // Every send completed and the progress thread joined (call after the graph has run).
  void finish();
  // Bytes sent and messages posted by this rank in the step (the dumps' communication volume).
  long long bytes_sent() const { return bytes_sent_; }
  long messages_sent() const { return messages_sent_; }
  // Seconds spent packing and unpacking (the communication tasks' own work).
  double busy_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long long bytes_sent_ = 0;
  long messages_sent_ = 0;
};

}  // namespace vpmhd::parallel
