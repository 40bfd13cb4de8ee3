#include "scenes/scenes.hpp"

#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <stdexcept>

#include "config/params.hpp"
#include "io/ic_check.hpp"
#include "io/ic_parts.hpp"
#include "io/snapshot.hpp"
#include "parallel/comm.hpp"
#include "scenes/mri.hpp"

namespace vpmhd {

void InitialConditions::add(const std::array<double, 3>& pos, double mass, double density, double pressure,
                            const std::array<double, 3>& vel, const std::array<double, 3>& b,
                            const std::array<double, 3>& a) {
  x.push_back(pos);
  v.push_back(vel);
  B.push_back(b);
  A.push_back(a);
  m.push_back(mass);
  rho.push_back(density);
  P.push_back(pressure);
  ep.push_back({0, 0});
  id.push_back(x.size());
}

void InitialConditions::keep_rows(std::size_t first, std::size_t count) {
  auto cut = [&](auto& f) {
    if (f.empty()) return;
    f.erase(f.begin() + static_cast<std::ptrdiff_t>(first + count), f.end());
    f.erase(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(first));
  };
  n_total = total();
  offset += first;
  cut(x), cut(v), cut(B), cut(A), cut(m), cut(rho), cut(P), cut(ep), cut(id);
}

std::pair<std::size_t, std::size_t> part_of(std::size_t n, int rank, int ranks) {
  const auto at = [&](int r) {
    return static_cast<std::size_t>(static_cast<unsigned __int128>(n) * static_cast<unsigned>(r) / static_cast<unsigned>(ranks));
  };
  return {at(rank), at(rank + 1) - at(rank)};
}

namespace {

constexpr double pi = std::numbers::pi;

// A uniform lattice of n_x x n_y x n_z points filling [lo, hi) with cell-centred spacing.
template <class F>
void lattice(int dim, const std::array<int, 3>& n, const std::array<double, 3>& lo, const std::array<double, 3>& hi,
             F&& f) {
  const int nz = dim > 2 ? n[2] : 1, ny = dim > 1 ? n[1] : 1;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < n[0]; ++i) {
        std::array<double, 3> x{lo[0] + (i + 0.5) * (hi[0] - lo[0]) / n[0],
                                dim > 1 ? lo[1] + (j + 0.5) * (hi[1] - lo[1]) / n[1] : 0.0,
                                dim > 2 ? lo[2] + (k + 0.5) * (hi[2] - lo[2]) / n[2] : 0.0};
        f(x);
      }
}

InitialConditions sod_1d(const config::Params& prm) {
  // Periodic [0,2]: (rho,P) = (1,1) on [0,1), (0.125,0.1) on [1,2); equal-mass particles, so the
  // right half has 1/8 of the left's number density.
  InitialConditions ic;
  ic.box.dim = 1;
  ic.box.L = {2, 1, 1};
  const int nl = static_cast<int>(prm.get_int("Scene.resolution"));
  const int nr = std::max(2, static_cast<int>(std::lround(nl * 0.125)));
  const double m = 1.0 / nl;
  for (int i = 0; i < nl; ++i) ic.add({(i + 0.5) / nl, 0, 0}, m, 1.0, 1.0, {0, 0, 0});
  const double mr = 0.125 / nr;
  for (int i = 0; i < nr; ++i) ic.add({1.0 + (i + 0.5) / nr, 0, 0}, mr, 0.125, 0.1, {0, 0, 0});
  return ic;
}

InitialConditions gresho_2d(const config::Params& prm) {
  // Gresho & Chan (1990) vortex in the unit box, as in Springel (2010) and Hopkins (2015).
  InitialConditions ic;
  ic.box.dim = 2;
  ic.box.L = {1, 1, 1};
  const int n = static_cast<int>(prm.get_int("Scene.resolution"));
  const double m = 1.0 / (static_cast<double>(n) * n);
  lattice(2, {n, n, 1}, {0, 0, 0}, {1, 1, 1}, [&](const std::array<double, 3>& x) {
    const double dx = x[0] - 0.5, dy = x[1] - 0.5, r = std::hypot(dx, dy);
    double vphi, P;
    if (r < 0.2) {
      vphi = 5 * r;
      P = 5 + 12.5 * r * r;
    } else if (r < 0.4) {
      vphi = 2 - 5 * r;
      P = 9 + 12.5 * r * r - 20 * r + 4 * std::log(5 * r);
    } else {
      vphi = 0;
      P = 3 + 4 * std::log(2.0);
    }
    const double vx = r > 0 ? -vphi * dy / r : 0, vy = r > 0 ? vphi * dx / r : 0;
    ic.add(x, m, 1.0, P, {vx, vy, 0});
  });
  return ic;
}

InitialConditions uniform(const config::Params& prm) {
  // A periodic box of unit density and pressure, with the lattice and velocities perturbed by
  // Scene.perturbation: the conservation and determinism tests run on it.
  InitialConditions ic;
  long dim = prm.get_int("Scene.dimension");
  if (dim == 0) dim = 2;
  ic.box.dim = static_cast<int>(dim);
  ic.box.L = {1, 1, 1};
  const int n = static_cast<int>(prm.get_int("Scene.resolution"));
  const double eps = prm.get_double("Scene.perturbation");
  std::mt19937_64 rng(static_cast<std::uint64_t>(prm.get_int("Scene.seed")));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double dx = 1.0 / n;
  const double m = std::pow(dx, static_cast<double>(dim));
  const auto Bu = prm.get_double_list("MHD.B0");
  const auto bulk = prm.get_double_list("Scene.velocity");
  const bool rigid = !bulk.empty();
  lattice(ic.box.dim, {n, n, n}, {0, 0, 0}, {1, 1, 1}, [&](std::array<double, 3> x) {
    std::array<double, 3> v{0, 0, 0};
    for (int d = 0; d < ic.box.dim; ++d) {
      x[d] += 0.25 * eps * dx * u(rng);
      v[d] = rigid ? (d < static_cast<int>(bulk.size()) ? bulk[d] : 0.0) : eps * u(rng);
    }
    const double P = rigid ? 1.0 : 1.0 + 0.5 * eps * u(rng);
    std::array<double, 3> B{0, 0, 0};
    for (std::size_t d = 0; d < Bu.size() && d < 3; ++d) B[d] = Bu[d];
    ic.add(x, m, 1.0, P, v, B);
  });
  for (std::size_t d = 0; d < Bu.size() && d < 3; ++d) ic.B0[d] = Bu[d];
  return ic;
}

InitialConditions brio_wu(const config::Params& prm, int dim) {
  // Brio & Wu (1988) as in the paper's Sec. 4.1: periodic (0,4) [x (0,0.25) in 2D], a uniform
  // lattice with masses proportional to density, gamma = 2, discontinuities at x = 2 and at the
  // periodic seam x = 0 = 4. The paper's A_z = 0.75 y -+ (x - 2) is split into the mean field
  // B0 = (0.75, 0, 0) and the periodic part A'_z = |x - 2| - 2.
  InitialConditions ic;
  ic.box.dim = dim;
  const int res = static_cast<int>(prm.get_int("Scene.resolution"));
  const int nx = 4 * res, ny = dim > 1 ? std::max(2, static_cast<int>(std::lround(0.25 * res))) : 1;
  ic.box.L = {4.0, dim > 1 ? ny / static_cast<double>(res) : 1.0, 1.0};
  const double cell = 1.0 / res;
  const double vol = dim > 1 ? cell * cell : cell;
  lattice(dim, {nx, ny, 1}, {0, 0, 0}, ic.box.L, [&](const std::array<double, 3>& x) {
    const bool left = x[0] < 2.0;
    const double rho = left ? 1.0 : 0.125, P = left ? 1.0 : 0.1, By = left ? 1.0 : -1.0;
    const double Az = std::fabs(x[0] - 2.0) - 2.0;
    ic.add(x, rho * vol, rho, P, {0, 0, 0}, {0.75, By, 0}, {0, 0, Az});
  });
  ic.B0 = {0.75, 0, 0};
  return ic;
}

InitialConditions orszag_tang_2d(const config::Params& prm) {
  // Orszag & Tang (1979) in the paper's Sec. 4.2 units (magnetic pressure B^2/2).
  InitialConditions ic;
  ic.box.dim = 2;
  ic.box.L = {1, 1, 1};
  const int n = static_cast<int>(prm.get_int("Scene.resolution"));
  const double rho = 25.0 / (36.0 * pi), P = 5.0 / (12.0 * pi), b0 = 1.0 / std::sqrt(4.0 * pi);
  const double m = rho / (static_cast<double>(n) * n);
  // The fields are evaluated at c = x - 1/2, where sin and cos are exactly odd and even, so that
  // the initial state is point-symmetric about the centre to the last bit (Box::lo).
  lattice(2, {n, n, 1}, {0, 0, 0}, {1, 1, 1}, [&](const std::array<double, 3>& x) {
    const double cx = x[0] - 0.5, cy = x[1] - 0.5;
    const double Az = (std::cos(4 * pi * cx) - 2.0 * std::cos(2 * pi * cy)) / (8.0 * std::pow(pi, 1.5));
    ic.add(x, m, rho, P, {std::sin(2 * pi * cy), -std::sin(2 * pi * cx), 0},
           {b0 * std::sin(2 * pi * cy), b0 * std::sin(4 * pi * cx), 0}, {0, 0, Az});
  });
  return ic;
}

InitialConditions field_loop_2d(const config::Params& prm) {
  // Gardiner & Stone (2005) advected field loop: [-1,1]x[-0.5,0.5] (here shifted to [0,2)x[0,1)),
  // rho = P = 1, v = (2,1), A_z = A0 (R - r) inside R = 0.3, A0 = 1e-3, gamma 5/3.
  InitialConditions ic;
  ic.box.dim = 2;
  ic.box.L = {2, 1, 1};
  const int n = static_cast<int>(prm.get_int("Scene.resolution"));  // particles per unit length
  const double A0 = 1e-3, R = 0.3, m = 1.0 / (static_cast<double>(n) * n);
  lattice(2, {2 * n, n, 1}, {0, 0, 0}, {2, 1, 1}, [&](const std::array<double, 3>& x) {
    const double dx = x[0] - 1.0, dy = x[1] - 0.5, r = std::hypot(dx, dy);
    const double Az = r < R ? A0 * (R - r) : 0.0;
    std::array<double, 3> B{0, 0, 0};
    if (r < R && r > 0) B = {-A0 * dy / r, A0 * dx / r, 0};  // curl of A_z
    ic.add(x, m, 1.0, 1.0, {2, 1, 0}, B, {0, 0, Az});
  });
  return ic;
}

InitialConditions orszag_tang_3d(const config::Params& prm) {
  // The 3D Orszag-Tang vortex of Helzel et al. (2011) as in the paper's Sec. 4.3.
  InitialConditions ic;
  ic.box.dim = 3;
  ic.box.L = {1, 1, 1};
  const int n = static_cast<int>(prm.get_int("Scene.resolution"));
  const double eps = prm.get_double("Scene.eps_p");
  const double rho = 25.0 / (36.0 * pi), P = 5.0 / (12.0 * pi), b0 = 1.0 / std::sqrt(4.0 * pi);
  const double m = rho / (static_cast<double>(n) * n * n);
  // A thin periodic slab (with eps_p = 0) is the 2D vortex run in 3D.
  const int nz = prm.get_int("Scene.slab_layers") > 0 ? static_cast<int>(prm.get_int("Scene.slab_layers")) : n;
  ic.box.L[2] = static_cast<double>(nz) / n;
  lattice(3, {n, n, nz}, {0, 0, 0}, ic.box.L, [&](const std::array<double, 3>& x) {
    const double sz = 1.0 + eps * std::sin(2 * pi * x[2]);
    const double Az = (2.0 * std::cos(2 * pi * x[1]) + std::cos(4 * pi * x[0])) / (8.0 * std::pow(pi, 1.5));
    ic.add(x, m, rho, P, {-sz * std::sin(2 * pi * x[1]), sz * std::sin(2 * pi * x[0]), eps * std::sin(2 * pi * x[2])},
           {-b0 * std::sin(2 * pi * x[1]), b0 * std::sin(4 * pi * x[0]), 0}, {0, 0, Az});
  });
  return ic;
}

InitialConditions sedov_2d(const config::Params& prm) {
  // Point blast (docs/architecture.md): unit box, rho = 1, P = 1e-5, E = 1 shared by the particles within
  // 1.5 lattice spacings of the centre, gamma 5/3.
  InitialConditions ic;
  ic.box.dim = 2;
  ic.box.L = {1, 1, 1};
  const int n = static_cast<int>(prm.get_int("Scene.resolution"));
  const double gamma = prm.get_double("Hydro.gamma"), m = 1.0 / (static_cast<double>(n) * n);
  const double r_inj = 1.5 / n;
  std::vector<std::array<double, 3>> xs;
  lattice(2, {n, n, 1}, {0, 0, 0}, {1, 1, 1}, [&](const std::array<double, 3>& x) { xs.push_back(x); });
  int inside = 0;
  for (const auto& x : xs) inside += std::hypot(x[0] - 0.5, x[1] - 0.5) < r_inj;
  // An optional uniform field (MHD.B0) makes it a magnetised blast for the MHD schemes.
  const auto Bu = prm.get_double_list("MHD.B0");
  std::array<double, 3> B{0, 0, 0};
  for (std::size_t d = 0; d < Bu.size() && d < 3; ++d) B[d] = Bu[d];
  for (const auto& x : xs) {
    const bool hot = std::hypot(x[0] - 0.5, x[1] - 0.5) < r_inj;
    const double P = hot ? (gamma - 1.0) * (1.0 / inside) / (m / 1.0) : 1e-5;  // E_blast / V per hot particle
    ic.add(x, m, 1.0, P, {0, 0, 0}, B);
  }
  ic.B0 = B;
  return ic;
}

InitialConditions mhd_blast_2d(const config::Params& prm) {
  // Gardiner & Stone (2005) MHD blast: [-0.5,0.5]x[-0.75,0.75] (shifted to [0,1)x[0,1.5)), rho = 1,
  // P = 0.1, P = 10 within r < 0.1, B = B0 (1,1,0)/sqrt 2, gamma 5/3; A_z' = 0 with B0 apart.
  InitialConditions ic;
  ic.box.dim = 2;
  ic.box.L = {1, 1.5, 1};
  const int n = static_cast<int>(prm.get_int("Scene.resolution"));
  const double B0 = prm.get_double("Scene.B0") / std::sqrt(2.0);
  const double m = 1.0 / (static_cast<double>(n) * n);
  lattice(2, {n, 3 * n / 2, 1}, {0, 0, 0}, {1, 1.5, 1}, [&](const std::array<double, 3>& x) {
    const double r = std::hypot(x[0] - 0.5, x[1] - 0.75);
    ic.add(x, m, 1.0, r < 0.1 ? 10.0 : 0.1, {0, 0, 0}, {B0, B0, 0}, {0, 0, 0});
  });
  ic.B0 = {B0, B0, 0};
  return ic;
}

// vp and ep evolve the vector potential, direct and cg the field: a file that gives only the
// other would silently run with B = 0.
void potential_or_field(const config::Params& prm, const io::CheckedIC& c, const std::string& path) {
  const std::string mhd = prm.get_string("MHD.scheme");
  const bool potential = mhd == "vp" || mhd == "ep", field = mhd == "direct" || mhd == "cg";
  if (potential && c.has_B && !c.has_A)
    throw config::ParamError("Scene.ic_file: " + path + ": /PartType0/VectorPotential: missing, but MHD.scheme=" + mhd +
                             " evolves the vector potential and the file has a MagneticField; add a " +
                             "VectorPotential (N x 3, curl A = B) or run MHD.scheme direct or cg");
  if (field && !c.has_B && c.has_A)
    throw config::ParamError("Scene.ic_file: " + path + ": /PartType0/MagneticField: missing, but MHD.scheme=" + mhd +
                             " evolves the field and the file has only a VectorPotential; add a MagneticField " +
                             "(N x 3) or run MHD.scheme vp");
}

InitialConditions from_file(const config::Params& prm) {
  // A bad file is bad input (exit 2, before the output directory is touched): the reader's
  // and the checks' messages already name the file and the dataset.
  const std::string path = prm.get_string("Scene.ic_file");
  if (path.empty()) throw config::ParamError("Scene.ic_file is not set; Scene.name: ic_file needs an HDF5 file");
  // With ranks each reads and checks its own rows; the checks agree on the first defect.
  // A read that fails on some ranks only (a value one part holds, a node that cannot read the
  // file) is agreed on before the checks' collectives, so that every rank stops with it.
  io::CheckedIC c;
  try {
    const parallel::Comm& w = parallel::world();
    io::Snapshot s;
    std::size_t first = 0;
    std::string failed;
    try {
      const long long n = io::read_snapshot_header(path).npart;
      const auto part = part_of(static_cast<std::size_t>(std::max(n, 0LL)), w.rank, w.size);
      first = part.first;
      s = io::read_snapshot(path, w.on() ? io::Rows{first, static_cast<long long>(part.second)} : io::Rows{});
    } catch (const std::runtime_error& e) { failed = e.what(); }
    failed = io::first_defect(failed.empty() ? io::none : -1, failed);
    if (!failed.empty()) throw std::runtime_error(failed);
    c = io::check_initial_conditions(s, path, first);
  } catch (const std::runtime_error& e) { throw config::ParamError(std::string("Scene.ic_file: ") + e.what()); }
  if (parallel::world().root())
    for (const auto& note : c.notes) std::clog << "vpmhd: note: " << path << ": " << note << "\n";
  InitialConditions ic;
  ic.box.dim = c.dim;
  ic.box.L = {c.box[0], c.box[1], c.box[2]};
  const double gamma = prm.get_double("Hydro.gamma");
  auto row = [](const std::vector<double>& f, std::size_t k) -> std::array<double, 3> {
    if (f.empty()) return {0, 0, 0};
    return {f[3 * k], f[3 * k + 1], f[3 * k + 2]};
  };
  potential_or_field(prm, c, path);
  if (c.time >= prm.get_double("TimeIntegration.time_end"))
    throw config::ParamError("Scene.ic_file: " + path + ": /Header Time " + std::to_string(c.time) +
                             " is not before TimeIntegration.time_end=" +
                             std::to_string(prm.get_double("TimeIntegration.time_end")) + "; the run starts at Time");
  for (std::size_t k = 0; k < c.n; ++k)
    ic.add(row(c.x, k), c.m[k], c.rho[k], (gamma - 1) * c.rho[k] * c.u[k], row(c.v, k), row(c.B, k), row(c.A, k));
  ic.id = c.id;
  ic.offset = c.offset;
  ic.n_total = c.n_total;
  ic.time = c.time;  // the timeline starts at the file's Time
  return ic;
}

}  // namespace

const std::vector<SceneInfo>& scene_list() {
  static const std::vector<SceneInfo> list = {
      {"sod_1d",
       1,
       "Sod shock tube in a periodic box [0,2], t=0.2",
       {{"Scene.resolution", "400"},
        {"Hydro.gamma", "1.4"},
        {"TimeIntegration.time_end", "0.2"},
        {"Snapshots.directory", "\"output/sod_1d\""},
        {"Snapshots.times", "[0.1, 0.2]"}}},
      {"gresho_2d",
       2,
       "Gresho-Chan vortex in the unit box, t=1",
       {{"Scene.resolution", "64"},
        {"Hydro.gamma", "1.6666666666666667"},
        {"TimeIntegration.time_end", "1.0"},
        {"Snapshots.directory", "\"output/gresho_2d\""},
        {"Snapshots.times", "[0.5, 1.0]"}}},
      {"brio_wu",
       2,
       "Brio-Wu shock tube, the paper's Sec. 4.1: (0,4)x(0,0.25), 896x56, gamma 2, t=0.2",
       {{"Scene.resolution", "224"},
        {"Hydro.gamma", "2.0"},
        {"MHD.scheme", "direct"},
        {"TimeIntegration.time_end", "0.2"},
        {"Snapshots.directory", "\"output/brio_wu\""}}},
      {"brio_wu_1d",
       1,
       "Brio-Wu shock tube in 1D on (0,4), t=0.2",
       {{"Scene.resolution", "224"},
        {"Hydro.gamma", "2.0"},
        {"MHD.scheme", "direct"},
        {"TimeIntegration.time_end", "0.2"},
        {"Snapshots.directory", "\"output/brio_wu_1d\""}}},
      {"orszag_tang_2d",
       2,
       "Orszag-Tang vortex, the paper's Sec. 4.2, 256^2, to t=4",
       {{"Scene.resolution", "256"},
        {"Hydro.gamma", "1.6666666666666667"},
        {"MHD.scheme", "direct"},
        {"TimeIntegration.time_end", "4.0"},
        {"Snapshots.times", "[0.2, 0.5, 1.0, 1.5, 2.0, 4.0]"},
        {"Snapshots.directory", "\"output/orszag_tang_2d\""}}},
      {"field_loop_2d",
       2,
       "Gardiner-Stone field loop advected across the periodic box, to t=2",
       {{"Scene.resolution", "64"},
        {"Hydro.gamma", "1.6666666666666667"},
        {"MHD.scheme", "vp"},
        {"TimeIntegration.time_end", "2.0"},
        {"Snapshots.times", "[0.5, 1.0, 2.0]"},
        {"Snapshots.directory", "\"output/field_loop_2d\""}}},
      {"orszag_tang_3d",
       3,
       "3D Orszag-Tang vortex (Helzel et al.), eps_p=0.2, 64^3, to t=4",
       {{"Scene.resolution", "64"},
        {"Hydro.gamma", "1.6666666666666667"},
        {"MHD.scheme", "vp"},
        {"TimeIntegration.time_end", "4.0"},
        {"Snapshots.times", "[0.5, 1.0, 2.0, 3.0, 4.0]"},
        {"Snapshots.directory", "\"output/orszag_tang_3d\""}}},
      {"sedov_2d",
       2,
       "Sedov-Taylor point blast in a uniform medium, t=0.1 (individual time steps)",
       {{"Scene.resolution", "128"},
        {"Hydro.gamma", "1.6666666666666667"},
        {"TimeIntegration.time_end", "0.1"},
        {"TimeIntegration.global_step", "false"},
        {"Snapshots.times", "[0.05, 0.1]"},
        {"Snapshots.directory", "\"output/sedov_2d\""}}},
      {"mhd_blast_2d",
       2,
       "Gardiner-Stone MHD blast, B0 = 1 (beta 0.2) or Scene.B0: 10, t=0.2",
       {{"Scene.resolution", "128"},
        {"Hydro.gamma", "1.6666666666666667"},
        {"MHD.scheme", "vp"},
        {"TimeIntegration.time_end", "0.2"},
        {"TimeIntegration.global_step", "false"},
        {"Snapshots.times", "[0.1, 0.2]"},
        {"Snapshots.directory", "\"output/mhd_blast_2d\""}}},
      {"mri_2d",
       2,
       "MRI in the axisymmetric shearing box, the paper's Sec. 4.4: B = B0 sin(2 pi x) vertical, to t=20",
       {{"Scene.resolution", "128"},
        {"Scene.B0", "0.03852527775384374"},
        {"Scene.perturbation", "0.005"},
        {"Hydro.gamma", "1.6666666666666667"},
        {"MHD.scheme", "vp"},
        {"TimeIntegration.time_end", "20.0"},
        {"Snapshots.times", "[10.0, 16.0, 18.0, 20.0]"},
        {"Snapshots.directory", "\"output/mri_2d\""}}},
      {"mri_2d_netflux",
       2,
       "MRI in the shearing box with a uniform vertical field B0: the m = 4 mode grows at 0.75 Omega",
       {{"Scene.resolution", "64"},
        {"Scene.B0", "0.03852527775384374"},
        {"Scene.perturbation", "0.005"},
        {"Scene.eps_p", "0.0"},
        {"Hydro.gamma", "1.6666666666666667"},
        {"Kernel.type", "wendland_c4"},
        {"Hydro.slope_limiter_beta", "0.0"},
        {"MHD.scheme", "vp"},
        {"TimeIntegration.time_end", "10.0"},
        {"Snapshots.times", "[2.0, 4.0, 6.0, 8.0, 10.0]"},
        {"Snapshots.directory", "\"output/mri_2d_netflux\""}}},
      {"uniform",
       0,
       "perturbed uniform periodic box (conservation and determinism checks)",
       {{"Scene.resolution", "16"},
        {"Scene.perturbation", "0.1"},
        {"TimeIntegration.time_end", "1.0"},
        {"Snapshots.directory", "\"output/uniform\""}}},
      {"ic_file",
       0,
       "initial conditions from an HDF5 file in the snapshot layout (Scene.ic_file)",
       {{"Snapshots.directory", "\"output/ic_file\""}}},
  };
  return list;
}

const SceneInfo& scene_info(const std::string& name) {
  for (const auto& s : scene_list())
    if (s.name == name) return s;
  std::string allowed;
  for (const auto& s : scene_list()) allowed += (allowed.empty() ? "" : ", ") + s.name;
  throw config::ParamError("Scene.name=" + name + ": unknown scene; allowed values: " + allowed);
}

namespace {
InitialConditions generate(const config::Params& prm) {
  const std::string name = prm.get_string("Scene.name");
  if (name == "sod_1d") return sod_1d(prm);
  if (name == "gresho_2d") return gresho_2d(prm);
  if (name == "uniform") return uniform(prm);
  if (name == "brio_wu") return brio_wu(prm, 2);
  if (name == "brio_wu_1d") return brio_wu(prm, 1);
  if (name == "orszag_tang_2d") return orszag_tang_2d(prm);
  if (name == "field_loop_2d") return field_loop_2d(prm);
  if (name == "sedov_2d") return sedov_2d(prm);
  if (name == "mhd_blast_2d") return mhd_blast_2d(prm);
  if (name == "orszag_tang_3d") return orszag_tang_3d(prm);
  if (name == "mri_2d" || name == "mri_2d_netflux") return mri_2d(prm, name == "mri_2d_netflux");
  if (name == "ic_file") return from_file(prm);
  scene_info(name);  // throws naming the allowed scenes
  throw config::ParamError("Scene.name=" + name + ": scene is listed but has no generator yet");
}
}  // namespace

InitialConditions make_scene(const config::Params& prm) {
  InitialConditions ic = generate(prm);
  const parallel::Comm& w = parallel::world();
  if (w.on() && ic.n_total == 0) {  // a generated scene: every rank made it, each keeps its part
    const auto [first, count] = part_of(ic.size(), w.rank, w.size);
    ic.keep_rows(first, count);
  }
  return ic;
}

// The counts of the generators above, in doubles: a resolution far too large must not overflow.
SceneSize scene_size(const config::Params& prm) {
  const std::string name = prm.get_string("Scene.name");
  const double n = static_cast<double>(prm.get_int("Scene.resolution"));
  SceneSize z;
  if (name == "ic_file") {
    z.key = "Scene.ic_file";
    const std::string path = prm.get_string("Scene.ic_file");
    if (path.empty()) return z;
    try {
      const io::SnapshotHeader h = io::read_snapshot_header(path);
      z.n = static_cast<double>(h.npart);
      z.dim = h.dimension;
    } catch (const std::runtime_error& e) { throw config::ParamError(std::string("Scene.ic_file: ") + e.what()); }
    return z;
  }
  z.dim = scene_info(name).dim;
  if (name == "sod_1d")
    z.n = n + std::max(2.0, std::round(0.125 * n));
  else if (name == "uniform") {
    z.dim = prm.get_int("Scene.dimension") > 0 ? static_cast<int>(prm.get_int("Scene.dimension")) : 2;
    z.n = std::pow(n, z.dim);
  } else if (name == "brio_wu")
    z.n = 4 * n * std::max(2.0, std::round(0.25 * n));
  else if (name == "brio_wu_1d")
    z.n = 4 * n;
  else if (name == "field_loop_2d")
    z.n = 2 * n * n;
  else if (name == "mhd_blast_2d")
    z.n = n * std::floor(1.5 * n);
  else if (name == "mri_2d" || name == "mri_2d_netflux") {
    const double layers = static_cast<double>(prm.get_int("Scene.slab_layers"));
    z.n = n * (layers > 0 ? layers : n);
  } else if (name == "orszag_tang_3d") {
    const double layers = static_cast<double>(prm.get_int("Scene.slab_layers"));
    z.n = n * n * (layers > 0 ? layers : n);
  } else
    z.n = n * n;  // the other 2D scenes: an n x n lattice of the unit box
  return z;
}

}  // namespace vpmhd
