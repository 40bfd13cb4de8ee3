#pragma once
// Independent 1D reference for the MHD scenes: a second-order finite-volume Godunov scheme,
// MUSCL-Hancock (van Leer 1984; Toro, "Riemann Solvers and Numerical Methods", Sec. 14.4):
// MC-limited slopes of the primitive variables, a conservative half-step predictor of the
// face values, HLLD fluxes (riemann/hlld.hpp) at cell faces at rest, uniform grid, constant
// Bx (exact in 1D: div B = dBx/dx = 0), transmissive or periodic boundaries,
// dt = CFL dx / max(|vx| + c_f).
//
// It shares only the Riemann solver with the meshless code, so agreement between the two tests
// the meshless geometry, reconstruction and time integration rather than the flux.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "riemann/hlld.hpp"

namespace vpmhd::reference {

struct Prim1D {
  double rho, vx, vy, vz, By, Bz, P;
};

struct FVResult {
  std::vector<double> x;    // cell centres
  std::vector<Prim1D> q;    // cell averages, converted to primitives
  double Bx;
  long steps = 0;           // time steps taken
  long hll_fallbacks = 0;   // face solves where HLLD fell back to HLL, all steps together
};

namespace fv_detail {

// Conserved (rho, mx, my, mz, E, By, Bz); Bx is a constant of the 1D problem.
using Cons = std::array<double, 7>;
constexpr int kNPrim = 7;

inline riemann::FaceState face(const Prim1D& w, double bx) {
  return riemann::FaceState{w.rho, w.P, {w.vx, w.vy, w.vz}, {bx, w.By, w.Bz}};
}

inline Cons to_cons(const Prim1D& w, double bx, double gamma) {
  const double v2 = w.vx * w.vx + w.vy * w.vy + w.vz * w.vz;
  const double b2 = bx * bx + w.By * w.By + w.Bz * w.Bz;
  return {w.rho, w.rho * w.vx, w.rho * w.vy, w.rho * w.vz,
          w.P / (gamma - 1.0) + 0.5 * w.rho * v2 + 0.5 * b2, w.By, w.Bz};
}

inline Prim1D to_prim(const Cons& u, double bx, double gamma) {
  Prim1D w;
  w.rho = u[0];
  w.vx = u[1] / u[0];
  w.vy = u[2] / u[0];
  w.vz = u[3] / u[0];
  w.By = u[5];
  w.Bz = u[6];
  const double v2 = w.vx * w.vx + w.vy * w.vy + w.vz * w.vz;
  const double b2 = bx * bx + w.By * w.By + w.Bz * w.Bz;
  w.P = (gamma - 1.0) * (u[4] - 0.5 * w.rho * v2 - 0.5 * b2);
  return w;
}

inline Cons flux_of(const riemann::RiemannFlux& f) {
  return {f.mass, f.mom[0], f.mom[1], f.mom[2], f.energy, f.B[1], f.B[2]};
}

inline double* comp_ref(Prim1D& w, int k) {
  double* p[kNPrim] = {&w.rho, &w.vx, &w.vy, &w.vz, &w.By, &w.Bz, &w.P};
  return p[k];
}
inline double comp(const Prim1D& w, int k) {
  const double p[kNPrim] = {w.rho, w.vx, w.vy, w.vz, w.By, w.Bz, w.P};
  return p[k];
}

// Monotonised central limiter (van Leer 1977): second order in smooth flow, no new extrema.
inline double mc(double a, double b) {
  if (a * b <= 0.0) return 0.0;
  const double s = a > 0.0 ? 1.0 : -1.0;
  return s * std::min({2.0 * std::fabs(a), 2.0 * std::fabs(b), 0.5 * std::fabs(a + b)});
}

inline bool admissible(const Prim1D& w) {
  return w.rho > 0.0 && w.P > 0.0 && std::isfinite(w.rho) && std::isfinite(w.P) &&
         std::isfinite(w.vx) && std::isfinite(w.vy) && std::isfinite(w.vz) &&
         std::isfinite(w.By) && std::isfinite(w.Bz);
}

}  // namespace fv_detail

// CFL 0.8: MUSCL-Hancock is linearly stable up to 1 in 1D; 0.8 leaves room for the wave-speed
// estimate lagging the fan by one step.
inline FVResult solve_mhd_1d(const std::function<Prim1D(double)>& ic, double Bx, double x0,
                             double x1, int ncell, double t_end, double gamma, bool periodic) {
  using namespace fv_detail;
  constexpr double cfl = 0.8;
  constexpr int ng = 2;  // ghost cells: the slope of the first ghost needs a second one
  const int n = ncell;
  const double dx = (x1 - x0) / n;

  FVResult res;
  res.Bx = Bx;
  res.x.resize(n);
  std::vector<Cons> U(n + 2 * ng);
  std::vector<Prim1D> W(n + 2 * ng), WL(n + 2 * ng), WR(n + 2 * ng);
  std::vector<Cons> F(n + 1);
  for (int i = 0; i < n; ++i) {
    res.x[i] = x0 + (i + 0.5) * dx;
    U[i + ng] = to_cons(ic(res.x[i]), Bx, gamma);
  }

  double t = 0.0;
  while (t < t_end) {
    for (int i = ng; i < n + ng; ++i) W[i] = to_prim(U[i], Bx, gamma);
    for (int g = 0; g < ng; ++g) {
      if (periodic) {
        W[g] = W[n + g];
        W[n + ng + g] = W[ng + g];
      } else {
        W[g] = W[ng];
        W[n + ng + g] = W[n + ng - 1];
      }
    }
    double smax = 0.0;
    for (int i = ng; i < n + ng; ++i) {
      const riemann::FaceState s = face(W[i], Bx);
      smax = std::max(smax, std::fabs(W[i].vx) + riemann::fast_speed(s.rho, s.P, gamma, s.B));
    }
    double dt = cfl * dx / smax;
    if (t + dt > t_end) dt = t_end - t;
    const double hdx = 0.5 * dt / dx;

    // Reconstruct and predict the face values of every cell that borders an interior face.
    for (int i = ng - 1; i <= n + ng; ++i) {
      Prim1D l = W[i], r = W[i];
      for (int k = 0; k < kNPrim; ++k) {
        const double d = mc(comp(W[i], k) - comp(W[i - 1], k), comp(W[i + 1], k) - comp(W[i], k));
        *comp_ref(l, k) -= 0.5 * d;
        *comp_ref(r, k) += 0.5 * d;
      }
      bool good = admissible(l) && admissible(r);
      if (good) {
        riemann::RiemannFlux fl, fr;
        riemann::physical_flux(face(l, Bx), gamma, fl);
        riemann::physical_flux(face(r, Bx), gamma, fr);
        const Cons gl = flux_of(fl), gr = flux_of(fr);
        Cons ul = to_cons(l, Bx, gamma), ur = to_cons(r, Bx, gamma);
        for (int k = 0; k < 7; ++k) {
          ul[k] += hdx * (gl[k] - gr[k]);
          ur[k] += hdx * (gl[k] - gr[k]);
        }
        l = to_prim(ul, Bx, gamma);
        r = to_prim(ur, Bx, gamma);
        good = admissible(l) && admissible(r);
      }
      // First order where the predictor would leave the admissible set.
      WL[i] = good ? l : W[i];
      WR[i] = good ? r : W[i];
    }
    for (int f = 0; f <= n; ++f) {
      const int i = ng - 1 + f;  // face between cells i and i+1
      const riemann::RiemannFlux rf = riemann::hlld(face(WR[i], Bx), face(WL[i + 1], Bx), gamma,
                                                    riemann::FaceMotion::Eulerian);
      res.hll_fallbacks += rf.hll_fallback ? 1 : 0;
      F[f] = flux_of(rf);
    }
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 7; ++k) U[i + ng][k] -= dt / dx * (F[i + 1][k] - F[i][k]);
    t += dt;
    ++res.steps;
  }
  res.q.resize(n);
  for (int i = 0; i < n; ++i) res.q[i] = to_prim(U[i + ng], Bx, gamma);
  return res;
}

// Brio & Wu (1988) shock tube as set up in the paper's Sec. 4.1 (on (0,4), discontinuity at 2).
inline FVResult brio_wu_reference(int ncell = 8192) {
  auto ic = [](double x) {
    return x < 2.0 ? Prim1D{1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0}
                   : Prim1D{0.125, 0.0, 0.0, 0.0, -1.0, 0.0, 0.1};
  };
  return solve_mhd_1d(ic, 0.75, 0.0, 4.0, ncell, 0.2, 2.0, false);
}

}  // namespace vpmhd::reference
