#pragma once
// Particle storage: structure of arrays, so that the pair loops stream each field and the
// cell sort can permute every field generically.
#include <array>
#include <cstdint>
#include <vector>

namespace vpmhd {

// Conserved variables carried per particle. Magnetic entries are present only when an MHD
// scheme is active (n_cons() tells how many are in use), so a hydro run pays nothing for them.
// Cleaning scalar before V B, so that the potential schemes, which never evolve V B, stop at 6.
enum Cons : int { C_MASS = 0, C_MOMX, C_MOMY, C_MOMZ, C_ENERGY, C_MPSI, C_VBX, C_VBY, C_VBZ, N_CONS_MAX };
// Primitive (reconstructed) variables at a particle.
enum Prim : int { W_RHO = 0, W_VX, W_VY, W_VZ, W_P, W_BX, W_BY, W_BZ, W_PSI, N_PRIM_MAX };
inline constexpr int N_CONS_HYDRO = 5;
inline constexpr int N_PRIM_HYDRO = 5;

struct Particles {
  std::size_t n = 0;
  int n_cons = N_CONS_HYDRO;   // conserved components in use
  int n_prim = N_PRIM_HYDRO;   // primitive components in use
  int n_grad = N_PRIM_HYDRO;   // fields whose gradients are computed (primitives + scheme extras)
  int n_extra = 0;             // scheme fields (vector potential, Euler potentials) per particle
  int n_aux = 0;               // scheme scratch per particle (e.g. constrained-gradient sums)

  std::array<std::vector<double>, 3> x, v;  // position, velocity v^{n+1/2} after the first kick
  std::vector<double> h;                    // kernel support radius (Eq. 13)
  std::vector<double> omega, domega_dh;     // kernel sum (1/V) and its h-derivative
  std::vector<double> volume;               // V_i = 1/omega_i
  std::vector<double> cond;                 // condition number of E (Eq. 9)
  std::vector<double> T;                    // E^-1, n x 9 (row-major 3x3, Dim x Dim part used)
  std::vector<double> cons;                 // n x n_cons, conserved at the last kick
  std::vector<double> dcons;                // n x n_cons, flux exchange integrated over each face's window
  std::vector<double> pending;              // n x n_cons, exchanges received while inactive
  std::vector<double> prim;                 // n x n_prim, predicted primitives used by fluxes
  std::vector<double> grad;                 // n x n_grad x 3, gradients (limited after gradient_ghost)
  std::vector<double> gmin, gmax;           // n x n_prim, neighbour extrema for the slope limiter
  std::vector<double> rmax;                 // max neighbour distance (limiter reach)
  std::vector<double> vsig;                 // max pairwise signal speed
  std::vector<double> extra;                // n x n_extra scheme variables (A, or alpha/beta)
  std::vector<double> aux;                  // n x n_aux scheme scratch
  std::vector<double> divB;                 // (V div B)* of Eq. 14
  std::vector<double> gradpsi;              // n x 3, (V grad psi)* of Eq. 14
  std::vector<double> ch;                   // cleaning speed c_h,i
  std::vector<std::uint64_t> id;
  std::vector<int> bin;                     // time bin on the integer timeline
  std::vector<std::int64_t> ti_begin, ti_end;  // current step on the integer timeline
  std::vector<std::int64_t> ti_drift;       // the tick its position refers to
  std::vector<double> dt_eval;              // length of the step ending at the last evaluation
  std::vector<int> min_ngb_bin;             // smallest bin among neighbours (time-step limiter)
  std::vector<std::uint8_t> flags;          // bit 0: ill-conditioned E; bit 1: h hit its cap;
                                            // bit 2: active now; bit 3: first half kick pending
  bool active(std::size_t i) const { return flags[i] & 4; }

  void resize(std::size_t count);
  // Every per-particle array with its number of doubles per particle, for generic permutation.
  template <class F> void for_each_field(F&& f) {
    for (auto* a : {&x[0], &x[1], &x[2], &v[0], &v[1], &v[2]}) f(*a, 1);
    f(h, 1); f(omega, 1); f(domega_dh, 1); f(volume, 1); f(cond, 1); f(T, 9);
    f(cons, n_cons); f(dcons, n_cons); f(pending, n_cons); f(dt_eval, 1); f(prim, n_prim); f(grad, n_grad * 3);
    f(gmin, n_prim); f(gmax, n_prim); f(rmax, 1); f(vsig, 1); f(extra, n_extra); f(aux, n_aux);
    f(divB, 1); f(gradpsi, 3); f(ch, 1);
  }
  void permute(const std::vector<std::uint32_t>& order);  // new[k] = old[order[k]]
  std::size_t bytes_per_particle() const;
};

}  // namespace vpmhd
