#include "time/memory.hpp"

#include <unistd.h>

#include <fstream>
#include <sstream>

#include "config/params.hpp"
#include "mhd/schemes.hpp"
#include "scenes/scenes.hpp"

namespace vpmhd {
namespace {

// What start-up holds beside the particles until the first step: the initial conditions (x, v,
// B, A, ep, m, rho, P, id), the start-up fields by id, the cell sort's order and copies.
constexpr double startup_bytes = 4 * 24 + 16 + 4 * 8 + 80 + 16;

template <int Dim, class S>
double registry_bytes(bool compensated) {
  Particles p;
  p.compensated = compensated;
  p.n_cons = S::n_cons;
  p.n_prim = S::n_prim;
  p.n_extra = S::template n_extra<Dim>();
  p.n_aux = S::template n_aux<Dim>();
  p.n_grad = p.n_prim + p.n_extra;
  return static_cast<double>(p.bytes_per_particle());
}

template <int Dim, class... S>
double registry_bytes(const std::string& scheme, bool compensated, mhd::SchemeList<S...>) {
  double b = 0;
  ((scheme == S::name ? (void)(b = registry_bytes<Dim, S>(compensated)) : (void)0), ...);
  return b;
}

double per_particle(int dim, const std::string& scheme, bool compensated) {
  const mhd::AllSchemes all;
  const double b = dim == 1   ? registry_bytes<1>(scheme, compensated, all)
                   : dim == 2 ? registry_bytes<2>(scheme, compensated, all)
                              : registry_bytes<3>(scheme, compensated, all);
  return b + startup_bytes;
}

std::string gib(double bytes) {
  std::ostringstream s;
  s.precision(3);
  s << bytes / (1024.0 * 1024.0 * 1024.0) << " GiB";
  return s.str();
}

}  // namespace

double available_memory() {
  std::ifstream f("/proc/meminfo");
  for (std::string key; f >> key;) {
    double kb = 0;
    f >> kb;
    if (key == "MemAvailable:") return kb * 1024.0;
    f.ignore(256, '\n');
  }
  return static_cast<double>(sysconf(_SC_AVPHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

MemoryEstimate estimate_memory(const config::Params& prm) {
  const SceneSize z = scene_size(prm);
  MemoryEstimate m;
  m.particles = z.n;
  m.dim = z.dim;
  m.key = z.key;
  m.bytes_per_particle =
      per_particle(z.dim, prm.get_string("MHD.scheme"), prm.get_bool("Runtime.order_independent_sums"));
  m.bytes = m.particles * m.bytes_per_particle;
  const double given = prm.get_double("Runtime.max_memory");
  m.limit_given = given > 0;
  m.limit = m.limit_given ? given * 1024.0 * 1024.0 * 1024.0 : available_memory();
  return m;
}

std::string MemoryEstimate::describe() const {
  std::ostringstream s;
  s << "memory: about " << gib(bytes) << " for " << particles << " particles (" << bytes_per_particle
    << " B each); limit " << gib(limit) << (limit_given ? " (Runtime.max_memory)" : " (available now)");
  return s.str();
}

void refuse_too_large(const MemoryEstimate& m, const config::Params& prm) {
  if (m.bytes <= m.limit) return;
  std::ostringstream s;
  s << m.key << "=" << (m.key == "Scene.ic_file" ? prm.get_string(m.key) : std::to_string(prm.get_int(m.key)))
    << ": the run needs about " << gib(m.bytes) << " for " << m.particles << " particles, more than the "
    << gib(m.limit) << (m.limit_given ? " of Runtime.max_memory" : " available") << "; lower " << m.key
    << " or raise Runtime.max_memory";
  throw config::ParamError(s.str());
}

}  // namespace vpmhd
