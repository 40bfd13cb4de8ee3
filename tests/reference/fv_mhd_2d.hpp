#pragma once
// The independent 2D mesh reference of vpmhd: ideal MHD on a uniform periodic Cartesian grid,
// with an optional uniform resistivity eta (Options::eta).
//  - Integrator: the van Leer predictor-corrector "VL2" of Stone & Gardiner (2009), New Astron.
//    14, 139, Sec. 2 (steps 1-6): a first-order half step, then the full step from the half-step
//    state with PLM reconstruction of the primitive variables (fv_grid_2d.hpp).
//  - Fluxes: HLLD of Miyoshi & Kusano (2005), hlld_ref.hpp, normal field taken from the face.
//  - Induction: constrained transport of the face-centred Bx, By (Gardiner & Stone 2005, J.
//    Comput. Phys. 205, 509, eqs. 22-23), with the corner E_z of their "CT-contact" scheme,
//    eqs. (41) and (50): the face E_z integrated to the corner along gradients upwinded by the
//    mass flux. The discrete div B (GS05 eq. 7) therefore stays at round-off.
// dt = cfl / max_cells max((|vx| + c_fx)/dx, (|vy| + c_fy)/dy); VL2 is stable for cfl <= 0.5 in
// 2D (SG09 Sec. 2), 0.4 by default; with eta also dt <= cfl min(dx, dy)^2 / (2 eta), the explicit
// diffusion bound. Rows run in parallel (oneTBB); each output element has one
// writer and reductions are taken over per-row values in order, so threads do not change results.
#include <tbb/parallel_for.h>

#include <stdexcept>
#include <string>

#include "reference/fv_grid_2d.hpp"

namespace vpmhd::reference2d {

struct Options {
  double cfl = 0.4;
  Limiter limiter = Limiter::mc;
  // Gas-pressure floor, after the first-order retries of the corrector: where the total energy minus kinetic and magnetic energy leaves less,
  // E is raised to give P = p_floor (Grid2D::floor_resets counts it). 0 (the default) keeps
  // energy exactly conservative, and a non-positive pressure stops the run instead. At plasma
  // beta ~ 1e-3 (mhd_blast_2d --B0 10) the truncation error of the magnetic energy exceeds the
  // thermal energy near the shock and a floor is the usual remedy (e.g. Athena's).
  double p_floor = 0.0;
  // Uniform resistivity: E = -v x B + eta J in the corner E_z (CT keeps div B = 0) and the
  // fluxes of B_z, and the Poynting flux eta J x B in the energy, so that the field energy it
  // removes is heat and E stays conserved. 0 (the default) is ideal MHD.
  double eta = 0.0;
};

namespace fv2d_detail {

struct Work {
  std::vector<Prim> W;
  std::vector<FaceW> Rxm, Rxp, Rym, Ryp;  // reconstructed states at a cell's low/high faces
  std::vector<Cons> Fx, Fy;          // fluxes through face x_{i-1/2} and y_{j-1/2} of cell (i, j)
  std::vector<double> Ecc, Ez;       // E_z at cell centres and at corners (x_{i-1/2}, y_{j-1/2})
  std::vector<double> Jz;            // J_z at the corners (resistive runs)
  std::vector<Cons> Uh, Un;          // half-step state, the corrector's result
  std::vector<double> bxh, byh, bxn, byn;
  std::vector<char> low;             // cells the corrector reconstructs at first order
  std::vector<long> fallbacks, floor_resets;  // per row
};

// Rows in parallel on grids big enough to pay for the hand-offs (a few per stage); serially on
// the small grids of the tests, which run beside others on a shared machine.
template <class F>
void rows(const Grid2D& g, F&& f) {
  if (static_cast<long>(g.nx) * g.ny < 65536) {
    for (int j = 0; j < g.ny; ++j) f(j);
  } else {
    tbb::parallel_for(0, g.ny, [&](int j) { f(j); });
  }
}

inline void primitives(const Grid2D& g, const std::vector<Cons>& U, Work& w) {
  rows(g, [&](int j) {
    for (int i = 0; i < g.nx; ++i) {
      const int c = j * g.nx + i;
      w.W[c] = to_prim(U[c], g.gamma);
      w.Ecc[c] = w.W[c].vy * w.W[c].Bx - w.W[c].vx * w.W[c].By;  // E = -v x B
    }
  });
}

inline Cons from_x(const Flux7& f) { return {f[0], f[1], f[2], f[3], f[4], 0.0, f[5], f[6]}; }
inline Cons from_y(const Flux7& f) { return {f[0], f[2], f[1], f[3], f[4], f[5], 0.0, f[6]}; }

// PLM states at both faces of every cell along x and y, then the HLLD flux of every face.
inline void face_fluxes(const Grid2D& g, const std::vector<double>& bx, const std::vector<double>& by,
                        bool plm, Limiter lim, Work& w) {
  rows(g, [&](int j) {
    const int n = j * g.nx, s = g.at(0, j - 1), nn = g.at(0, j + 1);
    for (int i = 0; i < g.nx; ++i) {
      const int c = n + i, im = i > 0 ? c - 1 : c + g.nx - 1, ip = i + 1 < g.nx ? c + 1 : c + 1 - g.nx;
      const bool p = plm && !w.low[c];
      reconstruct(w.W[im], w.W[c], w.W[ip], false, p, lim, w.Rxm[c], w.Rxp[c]);
      reconstruct(w.W[s + i], w.W[c], w.W[nn + i], true, p, lim, w.Rym[c], w.Ryp[c]);
    }
  });
  rows(g, [&](int j) {
    long fb = 0;
    const int n = j * g.nx, s = g.at(0, j - 1);
    for (int i = 0; i < g.nx; ++i) {
      const int c = n + i, im = i > 0 ? c - 1 : c + g.nx - 1;
      const FaceFlux fx = hlld(w.Rxp[im], w.Rxm[c], bx[c], g.gamma);
      const FaceFlux fy = hlld(w.Ryp[s + i], w.Rym[c], by[c], g.gamma);
      w.Fx[c] = from_x(fx.f);
      w.Fy[c] = from_y(fy.f);
      fb += fx.hll + fy.hll;
    }
    w.fallbacks[j] += fb;
  });
}

// Upwind choice of GS05 eq. (50) by the sign of the mass flux through the face.
inline double upwind(double mass_flux, double d_minus, double d_plus) {
  if (mass_flux > 0.0) return d_minus;
  if (mass_flux < 0.0) return d_plus;
  return 0.5 * (d_minus + d_plus);
}

// Corner E_z at (x_{i-1/2}, y_{j-1/2}), GS05 eq. (41): the x-face values are -F_x(By), the
// y-face values F_y(Bx); each d is (E at a centre - E at a face) along the upwind row/column.
inline void corner_emf(const Grid2D& g, Work& w) {
  rows(g, [&](int j) {
    for (int i = 0; i < g.nx; ++i) {
      const int c = j * g.nx + i, w_ = g.at(i - 1, j), s = g.at(i, j - 1), sw = g.at(i - 1, j - 1);
      const double ex_n = -w.Fx[c][6], ex_s = -w.Fx[s][6];  // x-faces above / below the corner
      const double ey_e = w.Fy[c][5], ey_w = w.Fy[w_][5];   // y-faces right / left of it
      const double dy_n = upwind(w.Fx[c][0], w.Ecc[w_] - ey_w, w.Ecc[c] - ey_e);
      const double dy_s = upwind(w.Fx[s][0], ey_w - w.Ecc[sw], ey_e - w.Ecc[s]);
      const double dx_e = upwind(w.Fy[c][0], w.Ecc[s] - ex_s, w.Ecc[c] - ex_n);
      const double dx_w = upwind(w.Fy[w_][0], ex_s - w.Ecc[sw], ex_n - w.Ecc[w_]);
      w.Ez[c] = 0.25 * (ex_n + ex_s + ey_e + ey_w) + 0.25 * (dy_s - dy_n + dx_w - dx_e);
    }
  });
}

// The resistive terms of E = -v x B + eta J, added to the ideal fluxes of one stage. J_z at the
// corner (x_{i-1/2}, y_{j-1/2}) is the discrete curl of the face fields around it (the one CT's
// update takes), J_x, J_y at the faces the centred differences of B_z; B at a face is the mean of
// the two cells'.
inline void resistive_fluxes(const Grid2D& g, const std::vector<double>& bx, const std::vector<double>& by, double eta,
                             Work& w) {
  rows(g, [&](int j) {
    for (int i = 0; i < g.nx; ++i) {
      const int c = j * g.nx + i;
      w.Jz[c] = (by[c] - by[g.at(i - 1, j)]) / g.dx - (bx[c] - bx[g.at(i, j - 1)]) / g.dy;
    }
  });
  rows(g, [&](int j) {
    for (int i = 0; i < g.nx; ++i) {
      const int c = j * g.nx + i, im = g.at(i - 1, j), s = g.at(i, j - 1);
      const Prim &q = w.W[c], &qw = w.W[im], &qs = w.W[s];
      w.Ez[c] += eta * w.Jz[c];
      // x-face x_{i-1/2}: E_y = eta J_y is B_z's flux, S_x = eta (J_y B_z - J_z B_y) the energy's.
      const double jy = -(q.Bz - qw.Bz) / g.dx, jzx = 0.5 * (w.Jz[c] + w.Jz[g.at(i, j + 1)]);
      w.Fx[c][7] += eta * jy;
      w.Fx[c][4] += eta * (jy * 0.5 * (q.Bz + qw.Bz) - jzx * 0.5 * (q.By + qw.By));
      // y-face y_{j-1/2}: -E_x = -eta J_x for B_z, S_y = eta (J_z B_x - J_x B_z).
      const double jx = (q.Bz - qs.Bz) / g.dy, jzy = 0.5 * (w.Jz[c] + w.Jz[g.at(i + 1, j)]);
      w.Fy[c][7] -= eta * jx;
      w.Fy[c][4] += eta * (jzy * 0.5 * (q.Bx + qs.Bx) - jx * 0.5 * (q.Bz + qs.Bz));
    }
  });
}

// U = U0 - dt div F for the cell variables, b = b0 - dt curl E_z for the faces, then the cell
// averages of the face fields (GS05 eq. 19). U may alias U0 and b b0: each reads only itself.
inline void update(const Grid2D& g, const std::vector<Cons>& U0, const std::vector<double>& bx0,
                   const std::vector<double>& by0, double dt, const Work& w, std::vector<Cons>& U,
                   std::vector<double>& bx, std::vector<double>& by) {
  const double ax = dt / g.dx, ay = dt / g.dy;
  rows(g, [&](int j) {
    for (int i = 0; i < g.nx; ++i) {
      const int c = j * g.nx + i, e = g.at(i + 1, j), n = g.at(i, j + 1);
      Cons u = U0[c];
      for (int k : {0, 1, 2, 3, 4, 7}) u[k] -= ax * (w.Fx[e][k] - w.Fx[c][k]) + ay * (w.Fy[n][k] - w.Fy[c][k]);
      U[c] = u;
      bx[c] = bx0[c] - ay * (w.Ez[n] - w.Ez[c]);
      by[c] = by0[c] + ax * (w.Ez[e] - w.Ez[c]);
    }
  });
  rows(g, [&](int j) {
    for (int i = 0; i < g.nx; ++i) {
      const int c = j * g.nx + i;
      U[c][5] = 0.5 * (bx[c] + bx[g.at(i + 1, j)]);
      U[c][6] = 0.5 * (by[c] + by[g.at(i, j + 1)]);
    }
  });
}

inline void floor_pressure(const Grid2D& g, std::vector<Cons>& U, double p_floor, Work& w) {
  if (p_floor <= 0.0) return;
  rows(g, [&](int j) {
    for (int i = 0; i < g.nx; ++i) {
      Cons& u = U[j * g.nx + i];
      const Prim p = to_prim(u, g.gamma);
      if (p.P >= p_floor) continue;
      u[4] += (p_floor - p.P) / (g.gamma - 1.0);
      ++w.floor_resets[j];
    }
  });
}

// Flags every cell that U leaves with non-positive density or pressure, and its 3x3 block: the
// cells whose reconstruction enters its face fluxes and corner E_z. Returns whether any was new.
inline bool mark_inadmissible(const Grid2D& g, const std::vector<Cons>& U, std::vector<char>& low) {
  bool fresh = false;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const Prim p = to_prim(U[j * g.nx + i], g.gamma);
      if (p.rho > 0.0 && p.P > 0.0 && std::isfinite(p.P + p.vx + p.vy + p.vz)) continue;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          char& f = low[g.at(i + di, j + dj)];
          fresh = fresh || !f;
          f = 1;
        }
    }
  return fresh;
}

inline double max_signal_rate(const Grid2D& g, const Work& w) {
  std::vector<double> row(g.ny, 0.0);
  rows(g, [&](int j) {
    for (int i = 0; i < g.nx; ++i) {
      const Prim& p = w.W[j * g.nx + i];
      const double cx = fast_speed(frame(p, false), p.Bx, g.gamma);
      const double cy = fast_speed(frame(p, true), p.By, g.gamma);
      row[j] = std::max({row[j], (std::fabs(p.vx) + cx) / g.dx, (std::fabs(p.vy) + cy) / g.dy});
    }
  });
  return *std::max_element(row.begin(), row.end());
}

inline void check_state(const Grid2D& g, const Work& w) {
  for (int c = 0; c < g.nx * g.ny; ++c) {
    const Prim& p = w.W[c];
    if (!(p.rho > 0.0 && p.P > 0.0 && std::isfinite(p.vx + p.vy + p.vz + p.Bz)))
      throw std::runtime_error("reference2d: inadmissible state (rho " + std::to_string(p.rho) + ", P " +
                               std::to_string(p.P) + ") in cell (" + std::to_string(c % g.nx) + ", " +
                               std::to_string(c / g.nx) + ") at t = " + std::to_string(g.t));
  }
}

}  // namespace fv2d_detail

// Advances g to t_end with VL2 + CT; returns the number of steps taken.
inline long run(Grid2D& g, double t_end, const Options& opt = {}) {
  using namespace fv2d_detail;
  const int n = g.nx * g.ny;
  Work w;
  w.Rxm.resize(n), w.Rxp.resize(n), w.Rym.resize(n), w.Ryp.resize(n);
  w.W.resize(n), w.Fx.resize(n), w.Fy.resize(n), w.Ecc.resize(n), w.Ez.resize(n), w.Jz.resize(n);
  w.Uh.resize(n), w.bxh.resize(n), w.byh.resize(n), w.Un.resize(n), w.bxn.resize(n), w.byn.resize(n);
  w.low.assign(n, 0);
  w.fallbacks.assign(g.ny, 0);
  w.floor_resets.assign(g.ny, 0);
  long taken = 0;
  while (g.t < t_end) {
    primitives(g, g.U, w);
    check_state(g, w);
    double dt = opt.cfl / max_signal_rate(g, w);
    if (opt.eta > 0) dt = std::min(dt, opt.cfl * std::min(g.dx * g.dx, g.dy * g.dy) / (2.0 * opt.eta));
    if (g.t + dt >= t_end * (1.0 - 1e-14)) dt = t_end - g.t;
    // Predictor: first-order fluxes of U^n, half a step (SG09 steps 1-3).
    std::fill(w.low.begin(), w.low.end(), 0);
    face_fluxes(g, g.bx, g.by, false, opt.limiter, w);
    corner_emf(g, w);
    if (opt.eta > 0) resistive_fluxes(g, g.bx, g.by, opt.eta, w);
    update(g, g.U, g.bx, g.by, 0.5 * dt, w, w.Uh, w.bxh, w.byh);
    floor_pressure(g, w.Uh, opt.p_floor, w);
    // Corrector: PLM fluxes of U^{n+1/2}, the full step from U^n (SG09 steps 4-6). Cells it
    // would leave with P <= 0 or rho <= 0 are redone with first-order reconstruction around
    // them (twice at most), as in the first-order flux correction of Lemaster & Stone (2009).
    primitives(g, w.Uh, w);
    for (int attempt = 0; attempt < 3; ++attempt) {
      face_fluxes(g, w.bxh, w.byh, true, opt.limiter, w);
      corner_emf(g, w);
      if (opt.eta > 0) resistive_fluxes(g, w.bxh, w.byh, opt.eta, w);
      update(g, g.U, g.bx, g.by, dt, w, w.Un, w.bxn, w.byn);
      if (attempt == 2 || !mark_inadmissible(g, w.Un, w.low)) break;
    }
    g.first_order_cells += std::count(w.low.begin(), w.low.end(), 1);
    std::swap(g.U, w.Un), std::swap(g.bx, w.bxn), std::swap(g.by, w.byn);
    floor_pressure(g, g.U, opt.p_floor, w);
    g.t = (g.t + dt >= t_end * (1.0 - 1e-14)) ? t_end : g.t + dt;
    ++g.steps, ++taken;
  }
  primitives(g, g.U, w);
  check_state(g, w);  // the last step too must leave an admissible state
  for (int j = 0; j < g.ny; ++j) g.hll_fallbacks += w.fallbacks[j], g.floor_resets += w.floor_resets[j];
  return taken;
}

}  // namespace vpmhd::reference2d
