#pragma once
// Validation of initial conditions (and snapshots) read in the GADGET/GIZMO layout, shared by
// `Scene.name: ic_file` and `vpmhd info`. It accepts what users bring from other codes:
// float32 or float64 or integer arrays (converted to double, with a note), MassTable[0]
// instead of a Masses dataset, a missing Density (the mean density is the first guess of h),
// a missing Dimension (inferred from the Coordinates, with a note). Everything else that a
// run cannot use is refused with one line naming the file, the dataset and the first
// offending particle.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/snapshot.hpp"

namespace vpmhd::io {

// Bad input file: the message is "FILE: /GROUP/DATASET: what is wrong; what is allowed".
class InputError : public std::runtime_error {
  using runtime_error::runtime_error;
};

struct CheckedIC {
  int dim = 3;
  std::size_t n_total = 0, offset = 0;  // the file's particles; the global index of row 0 here
  double box[3] = {1, 1, 1};
  double time = 0;
  std::size_t n = 0;                // the rows held here
  bool has_B = false, has_A = false;
  std::vector<double> x, v;        // 3n, row-major
  std::vector<double> m, rho, u;   // n
  std::vector<double> B, A;        // 3n, or empty when the file has no MagneticField / VectorPotential
  std::vector<std::uint64_t> id;   // ParticleIDs (unique), or 1..n when the file has none
  std::vector<std::string> notes;  // conversions and inferences made, one line each
};

// Throws InputError for the first defect: fewer than 2 particles; a missing, wrongly shaped,
// non-finite Coordinates, Velocities or InternalEnergy; MagneticField or VectorPotential not
// N x 3 or not finite; masses or densities not > 0; internal energy < 0; a bad BoxSize or
// Time; particles outside [0, BoxSize] or sharing a position; z != 0 in a 2D file (y, z in
// 1D); an axis in use along which every particle has the same coordinate.
// With ranks each passes its part of the file (read_snapshot's Rows, `offset` the first row): a
// defect anywhere is reported on every rank with the line one rank would give.
CheckedIC check_initial_conditions(const Snapshot& s, const std::string& path, std::size_t offset = 0);

}  // namespace vpmhd::io
