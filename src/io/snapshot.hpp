#pragma once
// HDF5 snapshots in the GIZMO/GADGET layout (DESIGN.md, "Interfaces"), readable by h5py,
// yt's gadget_hdf5 frontend and GIZMO scripts:
//   /Header      Time, BoxSize[3], Dimension, NumPart_ThisFile[6], NumPart_Total[6],
//                NumPart_Total_HighWord[6], MassTable[6], NumFilesPerSnapshot, Redshift,
//                Omega0, OmegaLambda, HubbleParam, Flag_*, and provenance Code ("vpmhd"),
//                CodeVersion, GitRevision, Compiler (fixed-length ASCII strings)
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
    bool is_int() const { return !i.empty() || (f.empty() && rows == 0); }
};

struct SnapshotHeader {
    double time = 0;
    double box[3] = {1, 1, 1};
    int dimension = 3;
    long long npart = 0;
    std::string code_version, git_revision, compiler;
};

// Writes path (via temporary_name(path) + rename). Every dataset must have rows == h.npart
// and hold rows*cols values; names must be unique and non-empty, without '/'.
// params: ("Section:key", value text), written as /Parameters attributes.
void write_snapshot(const std::string& path, const SnapshotHeader& h,
                    const std::vector<Dataset>& particle_data,
                    const std::vector<std::pair<std::string, std::string>>& params);

struct Snapshot {
    SnapshotHeader header;
    std::map<std::string, Dataset> data;            // every /PartType0 dataset, by name
    std::map<std::string, std::string> params;      // /Parameters (empty when absent)
};

// Reads a snapshot or initial-conditions file in the same layout. Floating-point datasets
// of any precision are returned in Dataset::f, integer ones (signed or unsigned, any width)
// in Dataset::i. /Header and /PartType0 are required; /Parameters and the provenance
// strings are optional; a scalar BoxSize (GADGET style) applies to all three axes; a missing
// Dimension means 3. Throws std::runtime_error("FILE: reason") on a missing or unreadable
// file, a missing group, or a bad layout (rank > 2, row counts differing from NumPart).
Snapshot read_snapshot(const std::string& path);

// The name a snapshot is written under before it is renamed to path.
std::string temporary_name(const std::string& path);

}  // namespace vpmhd::io
