#pragma once
// The /PartType0 datasets of a snapshot (GADGET/GIZMO names, docs/user_guide.md): the
// registered arrays a snapshot stores as they are, and the primitive variables derived from the
// conserved ones.
#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "boundary/image.hpp"
#include "geometry/cells.hpp"
#include "hydro/config.hpp"
#include "hydro/dual_energy.hpp"
#include "io/snapshot.hpp"

namespace vpmhd {

// The registered arrays that a snapshot stores as they are (FieldInfo::snapshot): integers as
// integers, everything else as doubles.
inline void export_registered(const Particles& p, std::vector<io::Dataset>& out) {
  p.fields([&](const auto& a, const FieldInfo& f) {
    if (f.snapshot.empty()) return;
    using T = std::decay_t<decltype(a[0])>;
    io::Dataset d{std::string(f.snapshot), p.n, static_cast<std::size_t>(f.width), {}, {}};
    if constexpr (std::is_floating_point_v<T>) d.f.assign(a.begin(), a.end());
    else d.i.assign(a.begin(), a.end());
    out.push_back(std::move(d));
  });
}

// The primitive variables derived from the conserved ones, in the GADGET names.
template <int Dim, class S>
std::vector<io::Dataset> export_datasets(const Particles& p, const Box& box, const PhysicsConfig& cfg) {
  const std::size_t n = p.n;
  const int nc = p.n_cons;
  auto vec3 = [&](const char* name) { return io::Dataset{name, n, 3, std::vector<double>(3 * n, 0.0), {}}; };
  auto scal = [&](const char* name) { return io::Dataset{name, n, 1, std::vector<double>(n, 0.0), {}}; };
  io::Dataset X = vec3("Coordinates"), V = vec3("Velocities"), B = vec3("MagneticField");
  io::Dataset M = scal("Masses"), R = scal("Density"), U = scal("InternalEnergy"), P = scal("Pressure");
  for (std::size_t i = 0; i < n; ++i) {
    const double* c = &p.cons[i * nc];
    const double m = c[C_MASS], vol = p.volume[i];
    double v2 = 0;
    for (int d = 0; d < 3; ++d) {
      double x = d < Dim ? p.x[d][i] : 0.0;
      if (d < Dim) {
        wrap_position(x, box.L[d], box.lo[d]);
        x -= box.lo[d];
        if (x >= box.L[d]) x = 0;  // just below lo + L can round up to L itself
      }
      X.f[3 * i + d] = x;
      V.f[3 * i + d] = c[C_MOMX + d] / m;
      v2 += V.f[3 * i + d] * V.f[3 * i + d];
    }
    double b[3];
    S::template field_at<Dim>(p, cfg, i, b);
    for (int d = 0; d < 3; ++d) B.f[3 * i + d] = b[d];
    const double em = S::template magnetic_energy<Dim>(p, cfg, i);
    M.f[i] = m;
    R.f[i] = m / vol;
    U.f[i] = thermal_energy((c[C_ENERGY] - 0.5 * m * v2 - em) / m, 0.5 * v2 + em / m, p.entropy[i], R.f[i], cfg);
    P.f[i] = (cfg.gamma - 1.0) * R.f[i] * U.f[i];
  }
  std::vector<io::Dataset> out{X, V, M, R, U, P, B};
  export_registered(p, out);
  S::template export_extra<Dim>(p, cfg, out);
  return out;
}

}  // namespace vpmhd
