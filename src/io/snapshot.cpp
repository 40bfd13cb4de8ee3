#include "io/snapshot.hpp"

#include <hdf5.h>
#include <mpi.h>

#include "core/failpoint.hpp"
#include "io/h5.hpp"

#include <cerrno>
#include <algorithm>
#include <climits>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <type_traits>
#include <string>
#include <utility>
#include <vector>

namespace vpmhd::io {
namespace {

using namespace h5;

[[noreturn]] void bad_layout(const std::string& file, const std::string& what) {
  H5Eclear2(H5E_DEFAULT);
  throw std::runtime_error(file + ": bad snapshot layout: " + what);
}

void write_double(hid_t loc, const std::string& name, double v, const std::string& file) {
  write_attr(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 0, &v, file);
}
void write_int(hid_t loc, const std::string& name, int v, const std::string& file) {
  write_attr(loc, name, H5T_STD_I32LE, H5T_NATIVE_INT, 0, &v, file);
}

void write_header(hid_t file_id, const SnapshotHeader& h, const std::string& file) {
  Hid g = check(H5Gcreate2(file_id, "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, file,
                "cannot create group /Header");
  const auto n = static_cast<unsigned long long>(h.npart);

  // GADGET/GIZMO/SWIFT conventions: this file's count as int64 (as SWIFT writes it), the
  // total split into 32-bit low and high words (NumPart_Total, NumPart_Total_HighWord).
  const long long this_file[6] = {h.npart, 0, 0, 0, 0, 0};
  const unsigned int total_low[6] = {static_cast<unsigned int>(n & 0xffffffffULL), 0, 0, 0, 0, 0};
  const unsigned int total_high[6] = {static_cast<unsigned int>(n >> 32), 0, 0, 0, 0, 0};
  const double mass_table[6] = {0, 0, 0, 0, 0, 0};

  write_attr(g, "NumPart_ThisFile", H5T_STD_I64LE, H5T_NATIVE_LLONG, 6, this_file, file);
  write_attr(g, "NumPart_Total", H5T_STD_U32LE, H5T_NATIVE_UINT, 6, total_low, file);
  write_attr(g, "NumPart_Total_HighWord", H5T_STD_U32LE, H5T_NATIVE_UINT, 6, total_high, file);
  write_attr(g, "MassTable", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 6, mass_table, file);
  write_double(g, "Time", h.time, file);
  write_double(g, "Redshift", 0.0, file);
  // GADGET, GIZMO and yt's gadget_hdf5 reader take BoxSize as one number: the longest side
  // of the axes in use, so the box [0, BoxSize)^3 holds every particle.
  double longest = 0;
  for (int k = 0; k < h.dimension; ++k) longest = std::max(longest, h.box[k]);
  write_double(g, "BoxSize", longest, file);
  write_attr(g, "BoxSizeFull", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 3, h.box, file);
  write_int(g, "Dimension", h.dimension, file);
  write_double(g, "UnitLength_in_cm", CodeUnits::length_cm, file);
  write_double(g, "UnitMass_in_g", CodeUnits::mass_g, file);
  write_double(g, "UnitVelocity_in_cm_per_s", CodeUnits::velocity_cm_per_s, file);
  write_double(g, "UnitTime_in_s", CodeUnits::time_s, file);
  write_double(g, "UnitMagneticField_in_gauss", CodeUnits::magnetic_gauss(), file);
  write_int(g, "NumFilesPerSnapshot", 1, file);
  write_double(g, "Omega0", 0.0, file);
  write_double(g, "OmegaLambda", 0.0, file);
  write_double(g, "HubbleParam", 1.0, file);
  // GIZMO's flags: no cosmology/galaxy physics; fields are double precision.
  write_int(g, "Flag_Sfr", 0, file);
  write_int(g, "Flag_Cooling", 0, file);
  write_int(g, "Flag_StellarAge", 0, file);
  write_int(g, "Flag_Metals", 0, file);
  write_int(g, "Flag_Feedback", 0, file);
  write_int(g, "Flag_DoublePrecision", 1, file);
  // Provenance (fixed-length strings: yt decodes Code as bytes).
  write_string_attr(g, "Code", "vpmhd", file);
  write_string_attr(g, "CodeVersion", h.code_version, file);
  write_string_attr(g, "GitRevision", h.git_revision, file);
  write_string_attr(g, "Compiler", h.compiler, file);
}

// `slab`: this rank's rows start at slab->offset of `total` (a collective write), else all rows.
void write_dataset(hid_t group, const Dataset& d, const std::string& file, const Slab* slab = nullptr,
                   long long total = 0) {
  const int rank = d.cols == 1 ? 1 : 2;
  const hsize_t rows = slab ? static_cast<hsize_t>(total) : static_cast<hsize_t>(d.rows);
  const hsize_t dims[2] = {rows, static_cast<hsize_t>(d.cols)};
  Hid space = check(H5Screate_simple(rank, dims, nullptr), H5Sclose, file, "cannot create the dataspace of " + d.name);
  const std::size_t count = d.rows * d.cols;

  hid_t file_type, mem_type;
  const void* buf;
  std::vector<unsigned long long> ids;
  if (!d.is_int()) {
    file_type = H5T_IEEE_F64LE;
    mem_type = H5T_NATIVE_DOUBLE;
    buf = d.f.data();
  } else if (d.name == "ParticleIDs") {  // unsigned 64-bit, as GADGET writes IDs
    ids.assign(d.i.begin(), d.i.end());
    file_type = H5T_STD_U64LE;
    mem_type = H5T_NATIVE_ULLONG;
    buf = ids.data();
  } else {
    file_type = H5T_STD_I64LE;
    mem_type = H5T_NATIVE_LLONG;
    buf = d.i.data();
  }
  Hid dset = check(H5Dcreate2(group, d.name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
                   file, "cannot create dataset /PartType0/" + d.name);
  if (!slab) {
    if (count > 0)
      check(H5Dwrite(dset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf), file,
            "cannot write dataset /PartType0/" + d.name);
    return;
  }
  // Every rank takes part in the write, one with no rows too.
  const hsize_t start[2] = {static_cast<hsize_t>(slab->offset), 0}, mine[2] = {d.rows, d.cols};
  Hid fspace = check(H5Dget_space(dset), H5Sclose, file, "cannot select in " + d.name);
  Hid mspace = check(H5Screate_simple(rank, mine, nullptr), H5Sclose, file, "cannot create a memory space");
  if (d.rows > 0) {
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, mine, nullptr);
  } else {
    H5Sselect_none(fspace);
    H5Sselect_none(mspace);
  }
  Hid xfer = check(H5Pcreate(H5P_DATASET_XFER), H5Pclose, file, "cannot create a transfer list");
  H5Pset_dxpl_mpio(xfer, H5FD_MPIO_COLLECTIVE);
  check(H5Dwrite(dset, mem_type, mspace, fspace, xfer, buf), file, "cannot write dataset /PartType0/" + d.name);
}

void validate(const std::string& path, const SnapshotHeader& h, const std::vector<Dataset>& data,
              const std::vector<std::pair<std::string, std::string>>& params) {
  auto bad = [&](const std::string& what) { throw std::runtime_error(path + ": cannot write snapshot: " + what); };
  if (h.npart < 0) bad("negative particle count " + std::to_string(h.npart));
  if (h.dimension < 1 || h.dimension > 3) bad("Dimension " + std::to_string(h.dimension) + " is not 1, 2 or 3");
  std::set<std::string> names;
  for (const Dataset& d : data) {
    if (d.name.empty() || d.name.find('/') != std::string::npos || d.name == ".")
      bad("invalid dataset name '" + d.name + "'");
    if (!names.insert(d.name).second) bad("duplicate dataset '" + d.name + "'");
    if (d.cols == 0) bad("dataset '" + d.name + "' has 0 columns");
    if (static_cast<long long>(d.rows) != h.npart)
      bad("dataset '" + d.name + "' has " + std::to_string(d.rows) + " rows, the header says " +
          std::to_string(h.npart) + " particles");
    if (!d.f.empty() && !d.i.empty()) bad("dataset '" + d.name + "' holds both floating-point and integer values");
    const std::size_t have = d.is_int() ? d.i.size() : d.f.size();
    if (have != d.rows * d.cols)
      bad("dataset '" + d.name + "' holds " + std::to_string(have) + " values, expected " + std::to_string(d.rows) +
          " x " + std::to_string(d.cols));
    if (d.name == "ParticleIDs" && d.is_int())
      for (long long id : d.i)
        if (id < 0) bad("negative ParticleIDs value " + std::to_string(id));
  }
  std::set<std::string> keys;
  for (const auto& [k, v] : params) {
    if (k.empty() || k == ".") bad("empty parameter name");
    if (!keys.insert(k).second) bad("duplicate parameter '" + k + "'");
  }
}

// ---------------------------------------------------------------------------------------
// Reading

Hid open_group(hid_t loc, const char* name, const std::string& file) {
  if (!has_link(loc, name)) bad_layout(file, std::string("missing group /") + name);
  Hid obj = check(H5Oopen(loc, name, H5P_DEFAULT), H5Oclose, file, std::string("cannot open /") + name);
  if (H5Iget_type(obj) != H5I_GROUP) bad_layout(file, std::string("/") + name + " is not a group");
  return obj;
}

// Numeric attribute as n values converted to T (double or long long).
template <class T>
std::vector<T> read_numeric_attr(hid_t loc, const char* name, const std::string& file) {
  Hid attr = check(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, file, std::string("cannot open attribute ") + name);
  Hid type = check(H5Aget_type(attr), H5Tclose, file, "cannot query attribute type");
  const H5T_class_t cls = H5Tget_class(type);
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) bad_layout(file, std::string("attribute ") + name + " is not numeric");
  Hid space = check(H5Aget_space(attr), H5Sclose, file, "cannot query attribute space");
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) fail(file, std::string("cannot query the size of attribute ") + name);
  std::vector<T> v(static_cast<std::size_t>(n));
  const hid_t mem = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_LLONG;
  if (n > 0) check(H5Aread(attr, mem, v.data()), file, std::string("cannot read attribute ") + name);
  return v;
}

std::string read_string_attr(hid_t attr, const std::string& what, const std::string& file) {
  Hid type = check(H5Aget_type(attr), H5Tclose, file, "cannot query the type of " + what);
  if (H5Tget_class(type) != H5T_STRING) bad_layout(file, what + " is not a string");
  Hid space = check(H5Aget_space(attr), H5Sclose, file, "cannot query the space of " + what);
  if (H5Sget_simple_extent_npoints(space) != 1) bad_layout(file, what + " is not one string");
  const htri_t var = H5Tis_variable_str(type);
  if (var < 0) fail(file, "cannot query the type of " + what);
  if (var > 0) {  // e.g. written by h5py from a Python str
    Hid mem = check(H5Tcopy(H5T_C_S1), H5Tclose, file, "cannot create a string type");
    check(H5Tset_size(mem, H5T_VARIABLE), file, "cannot size a string type");
    check(H5Tset_cset(mem, H5Tget_cset(type)), file, "cannot set a string character set");
    char* s = nullptr;
    check(H5Aread(attr, mem, &s), file, "cannot read " + what);
    std::string out = s != nullptr ? s : "";
    H5free_memory(s);
    return out;
  }
  const std::size_t size = H5Tget_size(type);
  std::vector<char> buf(size + 1, '\0');
  Hid mem = check(H5Tcopy(type), H5Tclose, file, "cannot copy a string type");
  if (size > 0) check(H5Aread(attr, mem, buf.data()), file, "cannot read " + what);
  std::string out(buf.data());  // up to the first NUL (NULLTERM or NULLPAD)
  if (H5Tget_strpad(type) == H5T_STR_SPACEPAD)
    while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

std::string read_string_attr(hid_t loc, const char* name, const std::string& file) {
  Hid attr = check(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, file, std::string("cannot open attribute ") + name);
  return read_string_attr(attr, std::string("attribute ") + name, file);
}

SnapshotHeader read_header(hid_t file_id, const std::string& file) {
  Hid g = open_group(file_id, "Header", file);
  SnapshotHeader h;

  if (!has_attr(g, "Time")) bad_layout(file, "/Header has no Time");
  const auto t = read_numeric_attr<double>(g, "Time", file);
  if (t.size() != 1) bad_layout(file, "/Header Time is not one value");
  h.time = t[0];

  const char* box_name = has_attr(g, "BoxSizeFull") ? "BoxSizeFull" : "BoxSize";
  if (!has_attr(g, box_name)) bad_layout(file, "/Header has no BoxSize");
  const auto box = read_numeric_attr<double>(g, box_name, file);
  if (box.size() == 1) {  // GADGET writes a scalar box size
    h.box[0] = h.box[1] = h.box[2] = box[0];
  } else if (box.size() == 3) {
    for (int k = 0; k < 3; ++k) h.box[k] = box[static_cast<std::size_t>(k)];
  } else {
    bad_layout(file,
               std::string("/Header ") + box_name + " has " + std::to_string(box.size()) + " values, expected 1 or 3");
  }

  if (has_attr(g, "Dimension")) {
    const auto d = read_numeric_attr<long long>(g, "Dimension", file);
    if (d.size() != 1 || d[0] < 1 || d[0] > 3) bad_layout(file, "/Header Dimension is not 1, 2 or 3");
    h.dimension = static_cast<int>(d[0]);
  } else {
    h.dimension_given = false;
  }
  if (has_attr(g, "MassTable")) {
    const auto mt = read_numeric_attr<double>(g, "MassTable", file);
    if (!mt.empty()) h.mass_table0 = mt[0];
  }

  if (has_attr(g, "NumFilesPerSnapshot")) {
    const auto nf = read_numeric_attr<long long>(g, "NumFilesPerSnapshot", file);
    if (nf.size() != 1 || nf[0] > 1)
      bad_layout(file, "multi-file snapshots (NumFilesPerSnapshot > 1) are not supported");
  }

  if (has_attr(g, "NumPart_ThisFile")) {
    const auto n = read_numeric_attr<long long>(g, "NumPart_ThisFile", file);
    if (n.empty()) bad_layout(file, "/Header NumPart_ThisFile is empty");
    h.npart = n[0];
  } else if (has_attr(g, "NumPart_Total")) {
    const auto n = read_numeric_attr<long long>(g, "NumPart_Total", file);
    if (n.empty()) bad_layout(file, "/Header NumPart_Total is empty");
    long long high = 0;
    if (has_attr(g, "NumPart_Total_HighWord")) {
      const auto hw = read_numeric_attr<long long>(g, "NumPart_Total_HighWord", file);
      if (!hw.empty()) high = hw[0];
    }
    h.npart = n[0] + (high << 32);
  } else {
    bad_layout(file, "/Header has neither NumPart_ThisFile nor NumPart_Total");
  }
  if (h.npart < 0) bad_layout(file, "negative particle count in /Header");

  if (has_attr(g, "CodeVersion")) h.code_version = read_string_attr(g, "CodeVersion", file);
  if (has_attr(g, "GitRevision")) h.git_revision = read_string_attr(g, "GitRevision", file);
  if (has_attr(g, "Compiler")) h.compiler = read_string_attr(g, "Compiler", file);
  return h;
}

Dataset read_dataset(hid_t group, const std::string& name, long long npart, Rows rows, const std::string& file) {
  const std::string where = "/PartType0/" + name;
  Hid dset = check(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose, file, "cannot open dataset " + where);
  Hid space = check(H5Dget_space(dset), H5Sclose, file, "cannot query the space of " + where);
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) fail(file, "cannot query the rank of " + where);
  if (rank < 1 || rank > 2) bad_layout(file, where + " has rank " + std::to_string(rank) + ", expected 1 or 2");
  hsize_t dims[2] = {0, 1};
  if (H5Sget_simple_extent_dims(space, dims, nullptr) < 0) fail(file, "cannot query the shape of " + where);

  Dataset d;
  d.name = name;
  d.rows = static_cast<std::size_t>(dims[0]);
  d.cols = rank == 2 ? static_cast<std::size_t>(dims[1]) : 1;
  if (static_cast<long long>(d.rows) != npart)
    bad_layout(file, where + " has " + std::to_string(d.rows) + " rows, /Header NumPart_ThisFile[0] is " +
                         std::to_string(npart));
  if (d.cols == 0) bad_layout(file, where + " has 0 columns");
  // The part read: the whole dataset, or the rows [first, first + count) selected in the file.
  hid_t fspace = H5S_ALL, mspace = H5S_ALL;
  Hid mem;
  if (rows.count == 0) d.rows = 0;
  if (rows.count > 0) {
    const hsize_t start[2] = {rows.first, 0}, extent[2] = {static_cast<hsize_t>(rows.count), dims[1]};
    if (rows.first + static_cast<std::size_t>(rows.count) > d.rows)
      bad_layout(file, where + ": rows beyond its " + std::to_string(d.rows) + " requested");
    check(H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, extent, nullptr), file,
          "cannot select rows of " + where);
    mem = check(H5Screate_simple(rank, extent, nullptr), H5Sclose, file, "cannot create a memory space");
    fspace = space;
    mspace = mem;
    d.rows = static_cast<std::size_t>(rows.count);
  }
  const std::size_t count = d.rows * d.cols;

  Hid type = check(H5Dget_type(dset), H5Tclose, file, "cannot query the type of " + where);
  const H5T_class_t cls = H5Tget_class(type);
  if (cls == H5T_FLOAT) {
    d.kind = Dataset::Kind::real;
    d.f.resize(count);
    if (count > 0)
      check(H5Dread(dset, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, d.f.data()), file, "cannot read " + where);
  } else if (cls == H5T_INTEGER) {
    d.kind = Dataset::Kind::integer;
    d.i.resize(count);
    if (count == 0) return d;
    const bool unsigned64 = H5Tget_sign(type) == H5T_SGN_NONE && H5Tget_size(type) >= 8;
    if (unsigned64) {  // e.g. ParticleIDs: refuse to clip values beyond int64
      std::vector<unsigned long long> u(count);
      check(H5Dread(dset, H5T_NATIVE_ULLONG, mspace, fspace, H5P_DEFAULT, u.data()), file, "cannot read " + where);
      for (std::size_t k = 0; k < count; ++k) {
        if (u[k] > static_cast<unsigned long long>(LLONG_MAX))
          bad_layout(file, where + " holds a value beyond the int64 range");
        d.i[k] = static_cast<long long>(u[k]);
      }
    } else {
      check(H5Dread(dset, H5T_NATIVE_LLONG, mspace, fspace, H5P_DEFAULT, d.i.data()), file, "cannot read " + where);
    }
  } else {
    bad_layout(file, where + " is neither floating-point nor integer");
  }
  return d;
}

std::vector<std::string> link_names(hid_t group, const std::string& file) {
  H5G_info_t info;
  check(H5Gget_info(group, &info), file, "cannot list a group");
  std::vector<std::string> names;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail(file, "cannot list a group");
    std::vector<char> buf(static_cast<std::size_t>(len) + 1, '\0');
    if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, buf.data(), buf.size(), H5P_DEFAULT) < 0)
      fail(file, "cannot list a group");
    names.emplace_back(buf.data());
  }
  return names;
}

herr_t collect_attr_name(hid_t, const char* name, const H5A_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}

}  // namespace

std::string temporary_name(const std::string& path) { return path + ".tmp"; }

double CodeUnits::magnetic_gauss() {
  return std::sqrt(4.0 * std::numbers::pi * mass_g / (length_cm * time_s * time_s));
}

namespace {
void write_file(const std::string& path, const SnapshotHeader& h, const std::vector<Dataset>& particle_data,
                const std::vector<std::pair<std::string, std::string>>& params, const Slab* slab) {
  const std::string tmp = temporary_name(path);
  ErrorPrintingOff quiet;
  try {
    Hid fapl = check(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, path, "cannot create a file access list");
    if (slab) H5Pset_fapl_mpio(fapl, MPI_COMM_WORLD, MPI_INFO_NULL);
    Hid file = check(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose, path, "cannot create " + tmp);
    write_header(file, h, path);
    {
      Hid g = check(H5Gcreate2(file, "PartType0", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, path,
                    "cannot create group /PartType0");
      for (const Dataset& d : particle_data) write_dataset(g, d, path, slab, h.npart);
    }
    failpoint::reach("snapshot");
    {
      Hid g = check(H5Gcreate2(file, "Parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, path,
                    "cannot create group /Parameters");
      for (const auto& [key, value] : params) write_string_attr(g, key, value, path);
    }
    {
      Hid g = check(H5Gcreate2(file, "Units", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, path,
                    "cannot create group /Units");
      const double one[1] = {1.0};
      for (const char* name : {"Unit length in cgs (U_L)", "Unit mass in cgs (U_M)", "Unit time in cgs (U_t)",
                               "Unit current in cgs (U_I)", "Unit temperature in cgs (U_T)"})
        write_attr(g, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, one, path);
    }
    if (H5Fflush(file, H5F_SCOPE_LOCAL) < 0) fail(path, "cannot flush " + tmp);
    if (!file.close()) fail(path, "cannot close " + tmp);
    int rank = 0;
    if (slab) MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0 && std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error(path + ": cannot rename " + tmp + ": " + std::strerror(errno));
    if (slab) MPI_Barrier(MPI_COMM_WORLD);
  } catch (...) {
    std::remove(tmp.c_str());  // the file handle is closed by now (stack unwound)
    throw;
  }
}
}  // namespace

void write_snapshot(const std::string& path, const SnapshotHeader& h, const std::vector<Dataset>& particle_data,
                    const std::vector<std::pair<std::string, std::string>>& params) {
  validate(path, h, particle_data, params);
  write_file(path, h, particle_data, params, nullptr);
}

void write_snapshot_collective(const std::string& path, const SnapshotHeader& h, const std::vector<Dataset>& particle_data,
                               const std::vector<std::pair<std::string, std::string>>& params, const Slab& slab) {
  SnapshotHeader mine = h;
  mine.npart = particle_data.empty() ? 0 : static_cast<long long>(particle_data.front().rows);
  validate(path, mine, particle_data, params);
  if (slab.offset < 0 || slab.offset + mine.npart > h.npart)
    throw std::runtime_error(path + ": cannot write snapshot: rows [" + std::to_string(slab.offset) + ", " +
                             std::to_string(slab.offset + mine.npart) + ") outside the " + std::to_string(h.npart) +
                             " particles");
  write_file(path, h, particle_data, params, &slab);
}

SnapshotHeader read_snapshot_header(const std::string& path) {
  ErrorPrintingOff quiet;
  if (H5Fis_hdf5(path.c_str()) <= 0) throw std::runtime_error(path + ": not a readable HDF5 file");
  Hid file = check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path, "cannot open the file");
  return read_header(file, path);
}

Snapshot read_snapshot(const std::string& path, Rows rows) {
  {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw std::runtime_error(path + ": no such file");
    if (std::filesystem::is_directory(path, ec))
      throw std::runtime_error(path + ": is a directory, not a snapshot file");
  }
  ErrorPrintingOff quiet;
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 == 0) throw std::runtime_error(path + ": not an HDF5 file");
  if (is_hdf5 < 0) fail(path, "cannot read the file");

  Hid file = check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path, "cannot open the file");
  Snapshot s;
  s.header = read_header(file, path);

  if (has_link(file, "PartType0") || s.header.npart > 0) {
    Hid g = open_group(file, "PartType0", path);
    for (const std::string& name : link_names(g, path)) {
      Hid obj = check(H5Oopen(g, name.c_str(), H5P_DEFAULT), H5Oclose, path, "cannot open /PartType0/" + name);
      if (H5Iget_type(obj) != H5I_DATASET) continue;  // ignore sub-groups
      s.data.emplace(name, read_dataset(g, name, s.header.npart, rows, path));
    }
  }

  if (has_link(file, "Parameters")) {
    Hid g = open_group(file, "Parameters", path);
    std::vector<std::string> names;
    hsize_t idx = 0;
    check(H5Aiterate2(g, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attr_name, &names), path, "cannot list /Parameters");
    for (const std::string& name : names) {
      Hid attr =
          check(H5Aopen(g, name.c_str(), H5P_DEFAULT), H5Aclose, path, "cannot open /Parameters attribute " + name);
      s.params.emplace(name, read_string_attr(attr, "/Parameters attribute " + name, path));
    }
  }
  if (!file.close()) fail(path, "cannot close the file");
  return s;
}

}  // namespace vpmhd::io
