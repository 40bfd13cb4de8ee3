#include "parallel/comm.hpp"

#include <mpi.h>

#include "parallel/mpi_comms.hpp"

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace vpmhd::parallel {

namespace {
Comm g_world;
bool g_initialised = false;
MPI_Comm g_step = MPI_COMM_NULL;
long long g_tag_ub = 32767;

bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI error in ") + what);
}

// Where each rank's part starts in a concatenation of parts of `counts` bytes; the last entry
// is the total.
std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> displ(counts.size() + 1, 0);
  for (std::size_t r = 0; r < counts.size(); ++r) displ[r + 1] = displ[r] + counts[r];
  return displ;
}
}  // namespace

const Comm& world() { return g_world; }

void init(int* argc, char*** argv) {
  if (!launched_by_mpirun()) return;
  int provided = 0;
  check(MPI_Init_thread(argc, argv, MPI_THREAD_MULTIPLE, &provided), "MPI_Init_thread");
  g_initialised = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_world.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_world.size);
  MPI_Comm_dup(MPI_COMM_WORLD, &g_step);
  int* ub = nullptr;
  int flag = 0;
  MPI_Comm_get_attr(MPI_COMM_WORLD, MPI_TAG_UB, &ub, &flag);
  if (flag && ub) g_tag_ub = *ub;
  if (provided < MPI_THREAD_MULTIPLE && g_world.size > 1) {
    if (g_world.rank == 0)
      std::fprintf(stderr, "error: the MPI library does not provide MPI_THREAD_MULTIPLE (got level %d)\n", provided);
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
}

MPI_Comm step_comm() { return g_step; }
long long tag_ub() { return g_tag_ub; }

void finalize() {
  if (g_initialised) {
    if (g_step != MPI_COMM_NULL) MPI_Comm_free(&g_step);
    MPI_Finalize();
  }
  g_initialised = false;
}

void abort(int code) {
  if (g_initialised) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

void barrier() {
  if (g_world.on()) MPI_Barrier(MPI_COMM_WORLD);
}

namespace {
Combine g_combine = nullptr;  // the combine and size of the reduction in progress (one at a time)
std::size_t g_size = 0;
// MPI's buffers need not be aligned for the record's type: the combine works on aligned copies.
void combine_op(void* in, void* inout, int* len, MPI_Datatype*) {
  std::vector<std::max_align_t> a((g_size + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t)), b(a.size());
  for (int k = 0; k < *len; ++k) {
    std::memcpy(a.data(), static_cast<const char*>(in) + k * g_size, g_size);
    std::memcpy(b.data(), static_cast<char*>(inout) + k * g_size, g_size);
    g_combine(a.data(), b.data());
    std::memcpy(static_cast<char*>(inout) + k * g_size, b.data(), g_size);
  }
}
}  // namespace

void allreduce_combine(void* data, std::size_t size, Combine combine) {
  if (!g_world.on()) return;
  MPI_Datatype type;
  check(MPI_Type_contiguous(static_cast<int>(size), MPI_BYTE, &type), "MPI_Type_contiguous");
  MPI_Type_commit(&type);
  MPI_Op op;
  check(MPI_Op_create(combine_op, 1, &op), "MPI_Op_create");
  g_combine = combine;
  g_size = size;
  const int rc = MPI_Allreduce(MPI_IN_PLACE, data, 1, type, op, MPI_COMM_WORLD);
  g_combine = nullptr;
  MPI_Op_free(&op);
  MPI_Type_free(&type);
  check(rc, "MPI_Allreduce");
}

void allreduce_max(double* v, int n) {
  if (g_world.on()) check(MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
}
void allreduce_sum(double* v, int n) {
  if (g_world.on()) check(MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce");
}
void allreduce_min_i64(std::int64_t* v, int n) {
  if (g_world.on()) check(MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_INT64_T, MPI_MIN, MPI_COMM_WORLD), "MPI_Allreduce");
}
void allreduce_sum_i64(std::int64_t* v, int n) {
  if (g_world.on()) check(MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce");
}
void allreduce_max_i64(std::int64_t* v, int n) {
  if (g_world.on()) check(MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_INT64_T, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
}

void broadcast(std::vector<int>& v, int root) {
  if (!g_world.on()) return;
  int n = static_cast<int>(v.size());
  MPI_Bcast(&n, 1, MPI_INT, root, MPI_COMM_WORLD);
  v.resize(n);
  MPI_Bcast(v.data(), n, MPI_INT, root, MPI_COMM_WORLD);
}

void broadcast(std::string& s, int root) {
  if (!g_world.on()) return;
  std::vector<int> v(s.begin(), s.end());
  broadcast(v, root);
  s.assign(v.begin(), v.end());
}

long long exclusive_sum(long long v) {
  if (!g_world.on()) return 0;
  long long before = 0;
  check(MPI_Exscan(&v, &before, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD), "MPI_Exscan");
  return g_world.rank == 0 ? 0 : before;
}

std::vector<char> allgather_bytes(const std::vector<char>& mine, std::vector<int>* counts_out) {
  if (!g_world.on()) {
    if (counts_out) *counts_out = {static_cast<int>(mine.size())};
    return mine;
  }
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(g_world.size);
  check(MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Allgather");
  const std::vector<int> displ = displacements(counts);
  std::vector<char> all(static_cast<std::size_t>(displ.back()));
  check(MPI_Allgatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), displ.data(), MPI_BYTE, MPI_COMM_WORLD),
        "MPI_Allgatherv");
  if (counts_out) *counts_out = counts;
  return all;
}

std::vector<char> gather_bytes(const std::vector<char>& mine, int root, std::vector<int>* counts_out) {
  if (!g_world.on()) {
    if (counts_out) *counts_out = {static_cast<int>(mine.size())};
    return mine;
  }
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(g_world.size);
  check(MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, root, MPI_COMM_WORLD), "MPI_Gather");
  const std::vector<int> displ = displacements(counts);  // read on the root only
  std::vector<char> all;
  if (g_world.rank == root) all.resize(static_cast<std::size_t>(displ.back()));
  check(MPI_Gatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), displ.data(), MPI_BYTE, root,
                    MPI_COMM_WORLD),
        "MPI_Gatherv");
  if (counts_out) *counts_out = counts;
  return all;
}

std::vector<std::vector<char>> alltoall_bytes(const std::vector<std::vector<char>>& out) {
  const int P = g_world.size;
  if (!g_world.on()) return out;
  std::vector<int> sc(P), rc(P);
  for (int r = 0; r < P; ++r) sc[r] = static_cast<int>(out[r].size());
  check(MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Alltoall");
  const std::vector<int> sd = displacements(sc), rd = displacements(rc);
  std::vector<char> sbuf(static_cast<std::size_t>(sd.back())), rbuf(static_cast<std::size_t>(rd.back()));
  for (int r = 0; r < P; ++r) std::copy(out[r].begin(), out[r].end(), sbuf.begin() + sd[r]);
  check(MPI_Alltoallv(sbuf.data(), sc.data(), sd.data(), MPI_BYTE, rbuf.data(), rc.data(), rd.data(), MPI_BYTE,
                      MPI_COMM_WORLD),
        "MPI_Alltoallv");
  std::vector<std::vector<char>> in(P);
  for (int r = 0; r < P; ++r) in[r].assign(rbuf.begin() + rd[r], rbuf.begin() + rd[r] + rc[r]);
  return in;
}

std::vector<std::vector<char>> exchange_bytes(const std::vector<int>& peers, const std::vector<std::vector<char>>& out,
                                              int tag) {
  const std::size_t k = peers.size();
  std::vector<std::vector<char>> in(k);
  if (k == 0) return in;
  // Sizes first, then the payloads: receivers size their buffers exactly.
  std::vector<long long> size_out(k), size_in(k);
  std::vector<MPI_Request> req(2 * k);
  for (std::size_t q = 0; q < k; ++q) {
    size_out[q] = static_cast<long long>(out[q].size());
    MPI_Irecv(&size_in[q], 1, MPI_LONG_LONG, peers[q], tag, MPI_COMM_WORLD, &req[q]);
    MPI_Isend(&size_out[q], 1, MPI_LONG_LONG, peers[q], tag, MPI_COMM_WORLD, &req[k + q]);
  }
  check(MPI_Waitall(static_cast<int>(2 * k), req.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
  for (std::size_t q = 0; q < k; ++q) {
    in[q].resize(static_cast<std::size_t>(size_in[q]));
    MPI_Irecv(in[q].data(), static_cast<int>(size_in[q]), MPI_BYTE, peers[q], tag + 1, MPI_COMM_WORLD, &req[q]);
    MPI_Isend(out[q].data(), static_cast<int>(size_out[q]), MPI_BYTE, peers[q], tag + 1, MPI_COMM_WORLD, &req[k + q]);
  }
  check(MPI_Waitall(static_cast<int>(2 * k), req.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
  return in;
}

}  // namespace vpmhd::parallel
