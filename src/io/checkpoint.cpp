#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "core/failpoint.hpp"
#include "io/checkpoint_archive.hpp"
#include "io/checkpoint_cells.hpp"
#include "io/snapshot.hpp"
#include "time/run_state.hpp"

namespace vpmhd::io {
namespace {

using ckpt::Reader;
using ckpt::Writer;

constexpr const char* kind_text = "vpmhd checkpoint";
constexpr int format_version = 2;        // 2: positions about the box centre (Box::lo)
constexpr char grid_separator = '\x1e';  // ASCII record separator: never inside XDMF's XML

[[noreturn]] void mismatch(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

template <class Ar>
void header(Ar& ar, CheckpointInfo& c, const std::string& path) {
  ar.group("Header");
  std::string kind = kind_text;
  int version = format_version;
  ar.text_attr("Kind", kind);
  ar.attr("FormatVersion", version);
  if (kind != kind_text) mismatch(path, "/Header Kind is '" + kind + "', not a vpmhd checkpoint");
  if (version != format_version)
    mismatch(path, "checkpoint format " + std::to_string(version) + "; this vpmhd reads format " +
                       std::to_string(format_version));
  ar.text_attr("CodeVersion", c.code_version);
  ar.text_attr("GitRevision", c.git_revision);
  ar.text_attr("Compiler", c.compiler);
  ar.attr("Dimension", c.dimension);
  ar.text_attr("MHDScheme", c.mhd_scheme);
  ar.attr("NumPart", c.npart);
  ar.attr("Step", c.steps);
  ar.attr("Time", c.time);
  ar.attr("TimeBegin", c.t_begin);
  ar.attr("Number", c.number);
  ar.attr("WallSeconds", c.wall_seconds);
}

template <class Ar>
void output(Ar& ar, CheckpointInfo& c) {
  ar.group("Output");
  OutputCounters& o = c.output;
  ar.attr("snapshots", o.snapshots);
  std::int64_t stats = o.statistics_bytes, steps = o.timesteps_bytes;
  ar.attr("statistics_bytes", stats);
  ar.attr("timesteps_bytes", steps);
  o.statistics_bytes = stats;
  o.timesteps_bytes = steps;
  std::string grids;
  for (const auto& g : o.xdmf_grids) grids += g + grid_separator;
  ar.text("xdmf_grids", grids);
  if constexpr (!Ar::writing) {
    o.xdmf_grids.clear();
    std::size_t at = 0;
    for (std::size_t end; (end = grids.find(grid_separator, at)) != std::string::npos; at = end + 1)
      o.xdmf_grids.push_back(grids.substr(at, end - at));
  }
}

template <class Ar>
void timeline(Ar& ar, Timeline& t, const std::string& path) {
  double begin = t.begin();
  std::vector<double> ends = t.segment_ends();
  std::uint64_t segment = t.segment();
  std::int64_t tick = t.tick();
  ar.attr("timeline_begin", begin);
  ar.array("timeline_ends", ends, 1);
  ar.attr("timeline_segment", segment);
  ar.attr("timeline_tick", tick);
  if constexpr (!Ar::writing) {
    if (begin != t.begin() || ends != t.segment_ends())
      mismatch(path, "the output times and end time differ from the parameters the restart was built with");
    t.restore(static_cast<std::size_t>(segment), tick);
  }
}

template <class Ar>
void run_state(Ar& ar, RunState& st, const std::string& path) {
  ar.group("RunState");
  ar.attr_array("BoxSize", st.box.L.data(), 3);
  ar.attr("BoxDimension", st.box.dim);
  ar.attr_array("B0", st.B0.data(), 3);
  timeline(ar, st.timeline, path);
  ar.attr("steps", st.steps);
  ar.attr("updates", st.updates);
  ar.attr("woken", st.woken);
  ar.attr("bin_gap", st.bin_gap);
  ar.attr("dt_last", st.dt_last);
  ar.attr("drift_since_rebuild", st.drift_since_rebuild);
  ar.attr("snapshots_written", st.snapshots_written);
  int initialised = st.initialised, capped = st.h_capped.load();
  ar.attr("initialised", initialised);
  ar.attr("h_capped", capped);
  st.initialised = initialised != 0;
  st.h_capped = capped != 0;
  ar.attr("riemann_retries", st.faces.retries);
  ar.attr("riemann_fallbacks", st.faces.fallbacks);
}

// Every F_STATE array of the registry, by its registry name.
template <class Ar>
void particles(Ar& ar, Particles& p, const std::string& path) {
  ar.group("Particles");
  std::int64_t n = static_cast<std::int64_t>(p.n);
  int widths[5] = {p.n_cons, p.n_prim, p.n_grad, p.n_extra, p.n_aux};
  ar.attr("NumPart", n);
  ar.attr_array("widths", widths, 5);
  if constexpr (!Ar::writing) {
    if (widths[0] != p.n_cons || widths[1] != p.n_prim || widths[2] != p.n_grad || widths[3] != p.n_extra ||
        widths[4] != p.n_aux)
      mismatch(path, "the particle arrays' widths differ from this run's MHD.scheme and dimension");
    p.resize(static_cast<std::size_t>(n));
  }
  p.fields([&](auto& a, const FieldInfo& f) {
    if (!(f.flags & F_STATE) || f.width == 0) return;
    const std::string name(f.name);
    ar.array(name, a, static_cast<std::size_t>(f.width));
    if (a.size() != static_cast<std::size_t>(n) * static_cast<std::size_t>(f.width))
      mismatch(path, "/Particles/" + name + " does not hold " + std::to_string(n) + " particles");
  });
}

template <class Ar>
void layout(Ar& ar, RunState& st, Cells& cells, const std::string& path) {
  run_state(ar, st, path);
  particles(ar, st.p, path);
  ckpt::cells(ar, cells, path);
}

void fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(path + ": cannot fsync: " + why);
  }
  ::close(fd);
}

void write_contents(const std::string& tmp, const std::string& path, RunState& st, Cells& cells, CheckpointInfo c,
                    const std::vector<std::pair<std::string, std::string>>& flat_params) {
  h5::Hid file = h5::check(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, path,
                           "cannot create " + tmp);
  Writer w(file, path);
  header(w, c, path);
  w.group("Parameters");
  for (const auto& [key, value] : flat_params) h5::write_string_attr(w.current(), key, value, path);
  w.text("yaml", c.params_yaml);
  output(w, c);
  layout(w, st, cells, path);
  if (H5Fflush(file, H5F_SCOPE_LOCAL) < 0) h5::fail(path, "cannot flush " + tmp + " (disk full?)");
  if (!file.close()) h5::fail(path, "cannot close " + tmp + " (disk full?)");
}

}  // namespace

void write_checkpoint(const std::string& path, RunState& st, Cells& cells, CheckpointInfo& c,
                      const std::vector<std::pair<std::string, std::string>>& flat_params) {
  c.npart = static_cast<std::int64_t>(st.p.n);
  c.steps = st.steps;
  c.time = st.timeline.time();
  c.t_begin = st.timeline.begin();
  const std::string tmp = temporary_name(path);
  h5::ErrorPrintingOff quiet;
  try {
    write_contents(tmp, path, st, cells, c, flat_params);
    failpoint::reach("checkpoint");
    // The checksum covers what is now on disk, read back as a reader will see it.
    const std::uint64_t sum = c.checksum = checkpoint_checksum(tmp);
    {
      h5::Hid file = h5::check(H5Fopen(tmp.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, path, "cannot reopen " + tmp);
      h5::Hid g = h5::check(H5Gopen2(file, "Header", H5P_DEFAULT), H5Gclose, path, "cannot open /Header");
      h5::write_attr(g, "Checksum", H5T_NATIVE_UINT64, H5T_NATIVE_UINT64, 0, &sum, path);
      g = h5::Hid();
      if (!file.close()) h5::fail(path, "cannot close " + tmp + " (disk full?)");
    }
    fsync_path(tmp, O_RDONLY);
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error(path + ": cannot rename " + tmp + ": " + std::strerror(errno));
    const std::string dir = std::filesystem::path(path).parent_path().string();
    fsync_path(dir.empty() ? "." : dir, O_RDONLY | O_DIRECTORY);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

CheckpointInfo read_checkpoint_info(const std::string& path) {
  if (!is_checkpoint(path)) throw std::runtime_error(path + ": not a vpmhd checkpoint");
  h5::ErrorPrintingOff quiet;
  CheckpointInfo c;
  const std::uint64_t sum = checkpoint_checksum(path);
  h5::Hid file = h5::check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path, "cannot open the file");
  Reader r(file, path);
  header(r, c, path);
  r.attr("Checksum", c.checksum);
  if (c.checksum != sum)
    throw std::runtime_error(path +
                             ": checksum mismatch (the file is damaged or incomplete); use an earlier checkpoint");
  r.group("Parameters");
  r.text("yaml", c.params_yaml);
  output(r, c);
  return c;
}

void read_checkpoint(const std::string& path, RunState& st, Cells& cells) {
  read_checkpoint_info(path);  // verifies the checksum
  h5::ErrorPrintingOff quiet;
  h5::Hid file = h5::check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path, "cannot open the file");
  Reader r(file, path);
  layout(r, st, cells, path);
}

bool is_checkpoint(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  h5::ErrorPrintingOff quiet;
  if (H5Fis_hdf5(path.c_str()) <= 0) return false;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return false;
  h5::Hid file(f, H5Fclose);
  if (!h5::has_link(file, "Header")) return false;
  h5::Hid g(H5Gopen2(file, "Header", H5P_DEFAULT), H5Gclose);
  if (g.get() < 0 || !h5::has_attr(g, "Kind")) return false;
  try {
    Reader r(file, path);
    r.group("Header");
    std::string kind;
    r.text_attr("Kind", kind);
    return kind == kind_text;
  } catch (const std::runtime_error&) { return false; }
}

}  // namespace vpmhd::io
