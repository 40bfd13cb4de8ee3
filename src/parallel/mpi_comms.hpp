#pragma once
// The MPI handles behind parallel/comm.hpp, for the files that call MPI themselves.
#include <mpi.h>

namespace vpmhd::parallel {
// A duplicate of MPI_COMM_WORLD for the messages of the step's task graph, so that none of
// them can match a receive of the exchanges between steps.
MPI_Comm step_comm();
// The largest tag MPI allows.
long long tag_ub();
}  // namespace vpmhd::parallel
