#include "io/ic_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "io/ic_parts.hpp"

namespace vpmhd::io {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// What a check needs to name the culprit: the file, and the particle by its index in the file
// (this part's row k is particle offset + k) and its ID; `at` keeps the first one named.
struct Ctx {
  const Snapshot& s;
  const std::string& path;
  std::vector<std::string>& notes;
  std::size_t offset = 0;
  mutable std::int64_t at = -1;

  [[noreturn]] void bad(const std::string& where, const std::string& what) const {
    throw InputError(path + ": " + where + ": " + what);
  }
  std::string particle(std::size_t k) const {
    if (at < 0) at = static_cast<std::int64_t>(offset + k);
    std::string out = "particle " + std::to_string(offset + k);
    const auto it = s.data.find("ParticleIDs");
    if (it != s.data.end() && it->second.is_int() && k < it->second.i.size())
      out += " (ParticleIDs " + std::to_string(it->second.i[k]) + ")";
    return out;
  }
  const Dataset* find(const char* name) const {
    const auto it = s.data.find(name);
    return it == s.data.end() ? nullptr : &it->second;
  }
  // The dataset's values as doubles, N x cols, each finite; integer arrays are converted.
  std::vector<double> values(const char* name, std::size_t cols) const {
    const Dataset* d = find(name);
    const std::string where = std::string("/PartType0/") + name;
    if (d == nullptr) bad(where, "missing; an IC file needs it (N x " + std::to_string(cols) + ")");
    const std::string rows = std::to_string(s.header.npart);
    if (d->cols != cols)
      bad(where, "has shape " + rows + " x " + std::to_string(d->cols) + ", expected " + rows + " x " +
                     std::to_string(cols));
    std::vector<double> f = d->f;
    if (d->is_int()) {
      f.assign(d->i.begin(), d->i.end());
      notes.push_back(where + ": integer values converted to floating point");
    }
    for (std::size_t k = 0; k < f.size(); ++k)
      if (!std::isfinite(f[k]))
        bad(where, particle(k / cols) + " has the value " + num(f[k]) + "; values must be finite");
    return f;
  }
  void positive(const char* name, const std::vector<double>& f, bool zero_ok) const {
    for (std::size_t k = 0; k < f.size(); ++k)
      if (f[k] < 0 || (!zero_ok && f[k] == 0))
        bad(std::string("/PartType0/") + name,
            particle(k) + " has " + num(f[k]) + "; allowed: " + (zero_ok ? ">= 0" : "> 0"));
  }
};

// One group of checks on this part, then the first defect over all parts: every rank reports
// the line one rank reading the whole file would (the groups run in the one-rank order).
template <class F>
void stage(Ctx& c, F&& checks) {
  std::int64_t at = none;
  std::string message;
  c.at = -1;
  try {
    checks();
  } catch (const InputError& e) {
    at = c.at;
    message = e.what();
  }
  const std::string first = first_defect(at, message);
  if (!first.empty()) throw InputError(first);
}

int infer_dimension(Ctx& c, const std::vector<double>& x, std::size_t n) {
  bool y0 = true, z0 = true;
  for (std::size_t k = 0; k < n; ++k) {
    y0 = y0 && x[3 * k + 1] == 0;
    z0 = z0 && x[3 * k + 2] == 0;
  }
  y0 = all_ranks(y0);
  z0 = all_ranks(z0);
  const int dim = z0 ? (y0 ? 1 : 2) : 3;
  c.notes.push_back("/Header has no Dimension: " + std::to_string(dim) + "D inferred from /PartType0/Coordinates" +
                    (dim == 3   ? ""
                     : dim == 2 ? " (z = 0 for every particle)"
                                : " (y = z = 0 for every particle)"));
  return dim;
}

// Coordinates against the dimension and the box: unused axes 0, used ones inside [0, L] and
// not all equal (a flat 3D file is a 2D file without its Dimension).
void check_box(const Ctx& c, int dim, const double* box) {
  for (int d = 0; d < dim; ++d)
    if (!std::isfinite(box[d]) || box[d] <= 0)
      c.bad("/Header BoxSize",
            std::string("the side along ") + "xyz"[d] + " is " + num(box[d]) + "; allowed: finite and > 0");
}

void check_geometry(const Ctx& c, const std::vector<double>& x, std::size_t n, int dim, const double* box) {
  const char* axis = "xyz";
  for (std::size_t k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) {
      const double xd = x[3 * k + d];
      if (d >= dim && xd != 0)
        c.bad("/PartType0/Coordinates", c.particle(k) + " has " + axis[d] + " = " + num(xd) +
                                            " but /Header Dimension is " + std::to_string(dim) + "; " + axis[d] +
                                            " must be 0");
      if (d < dim && (xd < 0 || xd > box[d]))
        c.bad("/PartType0/Coordinates",
              c.particle(k) + " has " + axis[d] + " = " + num(xd) + ", outside the box [0, " + num(box[d]) + "]");
    }
}

// Over every part: an axis in use along which all particles share one coordinate.
void check_extent(const Ctx& c, const std::vector<double>& x, std::size_t n, int dim) {
  const char* axis = "xyz";
  for (int d = 0; d < dim; ++d) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t k = 0; k < n; ++k) {
      lo = std::min(lo, x[3 * k + d]);
      hi = std::max(hi, x[3 * k + d]);
    }
    lo = -max_all(-lo);
    hi = max_all(hi);
    if (lo == hi)
      c.bad("/PartType0/Coordinates", std::string("every particle has ") + axis[d] + " = " + num(hi) +
                                          ", but /Header Dimension " + std::to_string(dim) + " needs an extent along " +
                                          axis[d] + " (set Dimension to the number of axes in use)");
  }
}

std::string named(std::int64_t index, std::int64_t label) {
  return "particle " + std::to_string(index) + (label >= 0 ? " (ParticleIDs " + std::to_string(label) + ")" : "");
}

// Over every part: the first particle whose position repeats an earlier one's.
void check_duplicates(const Ctx& c, const std::vector<double>& x) {
  std::vector<long long> labels;
  const Dataset* ids = c.find("ParticleIDs");
  if (ids && ids->is_int() && ids->cols == 1) labels = ids->i;
  const Repeat r = first_repeated_position(x, c.offset, labels);
  if (r.b >= 0)
    c.bad("/PartType0/Coordinates", named(r.a, r.label_a) + " and " + named(r.b, r.label_b) + " share the position (" +
                                        num(r.x[0]) + ", " + num(r.x[1]) + ", " + num(r.x[2]) +
                                        "); positions must differ");
}

// Each pass over the particles is a stage of its own (the finite values, then their signs), so
// that the defect reported is the one a single pass in that order meets first on one rank.
std::vector<double> masses(Ctx& c, std::size_t n) {
  if (c.find("Masses")) {
    std::vector<double> m;
    stage(c, [&] { m = c.values("Masses", 1); });
    stage(c, [&] { c.positive("Masses", m, false); });
    return m;
  }
  const double m0 = c.s.header.mass_table0;
  if (!(std::isfinite(m0) && m0 > 0))
    c.bad("/PartType0/Masses",
          "missing, and /Header MassTable[0] is " + num(m0) + "; give Masses or a MassTable[0] > 0");
  c.notes.push_back("no /PartType0/Masses: every particle has /Header MassTable[0] = " + num(m0));
  return std::vector<double>(n, m0);
}

std::vector<double> densities(Ctx& c, const CheckedIC& ic) {
  if (c.find("Density")) {
    std::vector<double> rho;
    stage(c, [&] { rho = c.values("Density", 1); });
    stage(c, [&] { c.positive("Density", rho, false); });
    return rho;
  }
  double volume = 1;
  for (int d = 0; d < ic.dim; ++d) volume *= ic.box[d];
  const double mass = sum_all(ic.m);
  c.notes.push_back("no /PartType0/Density: the mean density " + num(mass / volume) +
                    " is the first guess of the smoothing lengths");
  return std::vector<double>(ic.n, mass / volume);
}

// The file's ParticleIDs (kept through the run and in every snapshot), or 1..N without them.
std::vector<std::uint64_t> particle_ids(Ctx& c, const CheckedIC& ic) {
  std::vector<std::uint64_t> id(ic.n);
  const Dataset* d = c.find("ParticleIDs");
  if (d == nullptr) {
    std::iota(id.begin(), id.end(), std::uint64_t{1} + ic.offset);
    c.notes.push_back("no /PartType0/ParticleIDs: the particles are numbered 1 to " + std::to_string(ic.n_total));
    return id;
  }
  stage(c, [&] {
    if (!d->is_int() || d->cols != 1)
      c.bad("/PartType0/ParticleIDs", "must be N integers (found " +
                                          std::string(d->is_int() ? "" : "floating point, ") +
                                          std::to_string(ic.n_total) + " x " + std::to_string(d->cols) + ")");
    for (std::size_t k = 0; k < ic.n; ++k) {
      if (d->i[k] < 0) c.bad("/PartType0/ParticleIDs", c.particle(k) + " is negative; allowed: >= 0");
      id[k] = static_cast<std::uint64_t>(d->i[k]);
    }
  });
  const Repeat r = first_repeated_id(id, ic.offset);
  if (r.b >= 0)
    c.bad("/PartType0/ParticleIDs", "particles " + std::to_string(r.a) + " and " + std::to_string(r.b) +
                                        " share the ID " + std::to_string(r.id) +
                                        "; IDs must be unique");
  return id;
}

}  // namespace

CheckedIC check_initial_conditions(const Snapshot& s, const std::string& path, std::size_t offset) {
  CheckedIC ic;
  Ctx c{s, path, ic.notes, offset};
  const long long np = s.header.npart;
  if (np < 2)
    c.bad("/Header NumPart_ThisFile",
          "the file holds " + std::to_string(np) + " gas particles (PartType0); a run needs at least 2");
  ic.n_total = static_cast<std::size_t>(np);
  ic.offset = offset;
  const Dataset* coordinates = c.find("Coordinates");
  ic.n = coordinates ? coordinates->rows : 0;
  if (!std::isfinite(s.header.time)) c.bad("/Header Time", num(s.header.time) + "; allowed: a finite number");
  ic.time = s.header.time;
  stage(c, [&] { ic.x = c.values("Coordinates", 3); });
  ic.dim = s.header.dimension_given ? s.header.dimension : infer_dimension(c, ic.x, ic.n);
  std::copy(s.header.box, s.header.box + 3, ic.box);
  check_box(c, ic.dim, ic.box);
  stage(c, [&] { check_geometry(c, ic.x, ic.n, ic.dim, ic.box); });
  check_extent(c, ic.x, ic.n, ic.dim);
  check_duplicates(c, ic.x);
  stage(c, [&] { ic.v = c.values("Velocities", 3); });
  ic.m = masses(c, ic.n);
  stage(c, [&] { ic.u = c.values("InternalEnergy", 1); });
  stage(c, [&] { c.positive("InternalEnergy", ic.u, true); });
  ic.rho = densities(c, ic);
  ic.has_B = c.find("MagneticField") != nullptr;
  ic.has_A = c.find("VectorPotential") != nullptr;
  if (ic.has_B) stage(c, [&] { ic.B = c.values("MagneticField", 3); });
  if (ic.has_A) stage(c, [&] { ic.A = c.values("VectorPotential", 3); });
  ic.id = particle_ids(c, ic);
  return ic;
}

}  // namespace vpmhd::io
