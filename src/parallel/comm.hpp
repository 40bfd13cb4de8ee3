#pragma once
// The ranks of a run. MPI is initialised only when the process was started by a launcher
// (mpirun sets OMPI_COMM_WORLD_SIZE, PMIx and PMI set their own variables); a plain `vpmhd run`
// and the unit tests are one rank and never touch MPI.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vpmhd::parallel {

struct Comm {
  int rank = 0, size = 1;
  bool on() const { return size > 1; }
  bool root() const { return rank == 0; }
};

// The run's communicator (rank 0 of 1 before init or without a launcher).
const Comm& world();
// From main: MPI_Init_thread (MPI_THREAD_MULTIPLE: the communication thread of the task graph
// and the step loop both call MPI) when started by a launcher; finalize() is a no-op otherwise.
void init(int* argc, char*** argv);
void finalize();
[[noreturn]] void abort(int code);

// Collectives of the step loop (all no-ops on one rank).
void barrier();
void allreduce_max(double* v, int n);
void allreduce_sum(double* v, int n);
void allreduce_min_i64(std::int64_t* v, int n);
void allreduce_sum_i64(std::int64_t* v, int n);
void allreduce_max_i64(std::int64_t* v, int n);
// A reduction of `size` bytes of plain data with a user combine (from, into) that must be
// commutative and associative, e.g. the end-of-step record's element-wise min, max and exact
// sums; one MPI_Allreduce. Called from the step loop's thread only.
using Combine = void (*)(const void* from, void* into);
void allreduce_combine(void* data, std::size_t size, Combine combine);
void broadcast(std::vector<int>& v, int root);
void broadcast(std::string& s, int root);
// The sum of `v` over the ranks before this one.
long long exclusive_sum(long long v);
// Every rank's bytes, concatenated in rank order, on every rank; `counts` returns each rank's size.
std::vector<char> allgather_bytes(const std::vector<char>& mine, std::vector<int>* counts = nullptr);
// Every rank's bytes on rank `root` (empty elsewhere), concatenated in rank order.
std::vector<char> gather_bytes(const std::vector<char>& mine, int root, std::vector<int>* counts = nullptr);

// Every rank sends out[r] to rank r and receives in[r] from it (all-to-all, between steps).
std::vector<std::vector<char>> alltoall_bytes(const std::vector<std::vector<char>>& out);

// Point-to-point exchange of byte buffers with a set of peers, one message each way per peer
// (a peer may be sent an empty buffer). Blocks until all have arrived; used between steps.
std::vector<std::vector<char>> exchange_bytes(const std::vector<int>& peers, const std::vector<std::vector<char>>& out,
                                              int tag);

}  // namespace vpmhd::parallel
