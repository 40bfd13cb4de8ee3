#pragma once
// HDF5 snapshots in the GIZMO/GADGET layout (docs/user_guide.md, "Output"), readable by h5py,
// yt's gadget_hdf5 frontend and GIZMO scripts:
//   /Header      Time, BoxSize (a scalar, the longest side, as GADGET and GIZMO write it),
//                BoxSizeFull[3] (the full extent, for non-cubic boxes), Dimension,
//                NumPart_ThisFile[6], NumPart_Total[6], NumPart_Total_HighWord[6], MassTable[6],
//                NumFilesPerSnapshot, Redshift, Omega0, OmegaLambda, HubbleParam, Flag_*,
//                the code units (UnitLength_in_cm, UnitMass_in_g, UnitVelocity_in_cm_per_s,
//                UnitTime_in_s, UnitMagneticField_in_gauss, as GADGET/GIZMO name them), and
//                provenance Code ("vpmhd"), CodeVersion, GitRevision, Compiler (fixed-length
//                ASCII strings)
//   /PartType0   one dataset per particle field (gas is particle type 0)
//   /Parameters  one fixed-length string attribute per used parameter, named "Section:key"
//   /Units       SWIFT's cgs base-unit attributes (all 1: code units)
// Files are written under temporary_name(path) and renamed, so a crash never leaves a
// half-written snapshot under the real name. All failures throw std::runtime_error whose
// message starts with the file name.
//
// HDF5 calls are not made thread-safe here: call these functions from one thread at a time.
#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace vpmhd::io {

// One particle field: rows x cols, row-major. cols == 1 -> a 1-D dataset of length rows,
// else a 2-D dataset (rows, cols). Exactly one of f (floating point, written as double) and
// i (integer, written as int64; "ParticleIDs" as unsigned 64-bit) holds the values.
struct Dataset {
  std::string name;
  std::size_t rows = 0, cols = 1;
  std::vector<double> f;
  std::vector<long long> i;
  // Set by the reader (a file's part may hold no rows of a dataset whose type still counts);
  // deduced from the data otherwise.
  enum class Kind { deduce, real, integer } kind = Kind::deduce;
  bool is_int() const {
    return kind == Kind::integer || (kind == Kind::deduce && (!i.empty() || (f.empty() && rows == 0)));
  }
};

// Code units in cgs. The code's magnetic pressure is |B|^2/2 (docs/user_guide.md, "Output"), so a code
// field B is B sqrt(4 pi U_P) gauss with the Gaussian |B|^2/(8 pi): GIZMO's convention.
struct CodeUnits {
  static constexpr double length_cm = 1.0, mass_g = 1.0, velocity_cm_per_s = 1.0;
  static constexpr double time_s = length_cm / velocity_cm_per_s;
  static double magnetic_gauss();  // sqrt(4 pi mass / (length time^2))
};

struct SnapshotHeader {
  double time = 0;
  double box[3] = {1, 1, 1};
  int dimension = 3;
  bool dimension_given = true;  // false: the file had no Dimension (3 assumed)
  long long npart = 0;
  double mass_table0 = 0;  // MassTable[0]: the gas mass when there is no Masses dataset
  std::string code_version, git_revision, compiler;
};

// Writes path (via temporary_name(path) + rename). Every dataset must have rows == h.npart
// and hold rows*cols values; names must be unique and non-empty, without '/'.
// params: ("Section:key", value text), written as /Parameters attributes.
void write_snapshot(const std::string& path, const SnapshotHeader& h, const std::vector<Dataset>& particle_data,
                    const std::vector<std::pair<std::string, std::string>>& params);

// With ranks: every rank calls this with the same path, header (npart: all ranks' particles),
// dataset names and columns and parameters, and its own rows, which go to rows
// [offset, offset + rows) of each dataset; the file is written collectively with parallel HDF5
// (MPI-IO) under the temporary name, and rank 0 renames it once all have closed it.
struct Slab {
  long long offset = 0;
};
void write_snapshot_collective(const std::string& path, const SnapshotHeader& h, const std::vector<Dataset>& particle_data,
                               const std::vector<std::pair<std::string, std::string>>& params, const Slab& slab);

struct Snapshot {
  SnapshotHeader header;
  std::map<std::string, Dataset> data;        // every /PartType0 dataset, by name
  std::map<std::string, std::string> params;  // /Parameters (empty when absent)
};

// Reads a snapshot or initial-conditions file in the same layout. Floating-point datasets
// of any precision are returned in Dataset::f, integer ones (signed or unsigned, any width)
// in Dataset::i. /Header and /PartType0 are required; /Parameters and the provenance
// strings are optional; BoxSizeFull gives the extent when present, else BoxSize (a scalar,
// GADGET style, applies to all three axes; a 3-vector, as earlier vpmhd files have it); a
// missing Dimension means 3 with dimension_given false. Throws std::runtime_error("FILE: reason") on a missing or
// unreadable file, a missing group, or a bad layout (rank > 2, row counts differing from NumPart).
// `rows` reads only the particles [first, first + count) of every /PartType0 dataset (each rank
// its own share of an IC file, the others' rows never touched); the datasets' rows are then
// `count`, the header's npart stays the file's.
struct Rows {
  std::size_t first = 0;
  long long count = -1;  // -1: all
};
Snapshot read_snapshot(const std::string& path, Rows rows = {});

// Only /Header: the particle count and dimension without reading the particles.
SnapshotHeader read_snapshot_header(const std::string& path);

// The name a snapshot is written under before it is renamed to path.
std::string temporary_name(const std::string& path);

}  // namespace vpmhd::io
