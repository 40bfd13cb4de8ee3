#pragma once
// Particle storage: structure of arrays, so that the pair loops stream each field. Every array
// is declared once, in fields(), with its name, width and what it is for; resizing, the cell
// sort's permutation, memory accounting, checkpoints and (with ranks) the halo exchange all
// iterate that one list, so a new array is one line there.
#include <array>
#include <cstdint>
#include <string_view>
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

// What a field is needed for, beyond the step that computes it.
enum FieldFlag : unsigned {
  F_STATE = 1u,    // part of the state a run continues from (checkpoints write it)
  F_HALO = 2u,     // read from neighbours by the pair passes (sent across rank boundaries)
  F_SCRATCH = 4u,  // rebuilt inside every step before it is read
};

struct FieldInfo {
  std::string_view name;
  int width;                  // values per particle
  unsigned flags;             // FieldFlag bits
  std::string_view snapshot;  // the /PartType0 dataset it is written to as it is ("" if none)
};

struct Particles {
  std::size_t n = 0;
  int n_cons = N_CONS_HYDRO;  // conserved components in use
  int n_prim = N_PRIM_HYDRO;  // primitive components in use
  int n_grad = N_PRIM_HYDRO;  // fields whose gradients are computed (primitives + scheme extras)
  int n_extra = 0;            // scheme fields (vector potential, Euler potentials) per particle
  int n_aux = 0;              // scheme scratch per particle (e.g. constrained-gradient sums)
  bool compensated = false;   // Runtime.order_independent_sums: the summed arrays carry compensations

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
  std::vector<double> divB_own;             // the same sum of B's own face field (no psi jump)
  std::vector<double> gradpsi;              // n x 3, (V grad psi)* of Eq. 14
  std::vector<double> ch;                   // cleaning speed c_h,i
  std::vector<double> rate;                 // n x n_cons, d(cons)/dt at the last evaluation (Eq. 25-26)
  std::vector<double> dt_want;              // the CFL step the last evaluation asked for
  std::vector<double> entropy;              // P / rho^gamma of the last trusted thermal energy (dual energy)
  std::vector<std::uint64_t> id;
  std::vector<int> bin;                        // time bin on the integer timeline
  std::vector<std::int64_t> ti_begin, ti_end;  // current step on the integer timeline
  std::vector<double> dt_prev;                 // seconds the step before the current one lasted
  std::vector<std::int64_t> ti_drift;          // the tick its position refers to
  std::vector<int> min_ngb_bin;                // smallest bin among neighbours (time-step limiter)
  // The compensations of the arrays the pair passes sum into (src/core/compensated.hpp), each
  // as wide as its array when `compensated`, empty otherwise. pending's outlives the step.
  std::vector<double> omega_c, domega_dh_c, T_c, grad_c, dcons_c, pending_c, rate_c;
  std::vector<double> divB_c, divB_own_c, gradpsi_c, aux_c;
  std::vector<std::uint8_t> flags;             // bit 0: ill-conditioned E; bit 1: h hit its cap;
                                               // bit 2: active now; bit 3: first half kick pending;
                                               // bit 4: thermal energy from the entropy at the last kick
  bool active(std::size_t i) const { return flags[i] & 4; }

  // The field registry: f(array, info) for every per-particle array, in a fixed order.
  template <class F>
  void fields(F&& f) {
    static constexpr unsigned S = F_STATE, H = F_HALO, X = F_SCRATCH;
    f(x[0], FieldInfo{"x0", 1, S | H, ""});
    f(x[1], FieldInfo{"x1", 1, S | H, ""});
    f(x[2], FieldInfo{"x2", 1, S | H, ""});
    f(v[0], FieldInfo{"v0", 1, S | H, ""});
    f(v[1], FieldInfo{"v1", 1, S | H, ""});
    f(v[2], FieldInfo{"v2", 1, S | H, ""});
    f(h, FieldInfo{"h", 1, S | H, "SmoothingLength"});
    f(omega, FieldInfo{"omega", 1, S | H, ""});
    f(domega_dh, FieldInfo{"domega_dh", 1, S, ""});
    f(volume, FieldInfo{"volume", 1, S | H, "Volume"});
    f(cond, FieldInfo{"cond", 1, S, ""});
    f(T, FieldInfo{"T", 9, S | H, ""});
    f(cons, FieldInfo{"cons", n_cons, S | H, ""});
    f(dcons, FieldInfo{"dcons", n_cons, S, ""});
    f(pending, FieldInfo{"pending", n_cons, S, ""});
    f(rate, FieldInfo{"rate", n_cons, S, ""});
    f(prim, FieldInfo{"prim", n_prim, S | H, ""});
    f(grad, FieldInfo{"grad", n_grad * 3, S | H, ""});
    f(gmin, FieldInfo{"gmin", n_prim, X, ""});
    f(gmax, FieldInfo{"gmax", n_prim, X, ""});
    f(rmax, FieldInfo{"rmax", 1, X, ""});
    f(vsig, FieldInfo{"vsig", 1, S | H, ""});
    f(extra, FieldInfo{"extra", n_extra, S | H, ""});
    f(aux, FieldInfo{"aux", n_aux, S | H, ""});
    f(divB, FieldInfo{"divB", 1, S, "DivergenceOfMagneticField"});
    f(divB_own, FieldInfo{"divB_own", 1, S, ""});
    f(gradpsi, FieldInfo{"gradpsi", 3, S, ""});
    f(ch, FieldInfo{"ch", 1, S | H, ""});
    f(dt_want, FieldInfo{"dt_want", 1, S, ""});
    f(entropy, FieldInfo{"entropy", 1, S | H, ""});
    f(id, FieldInfo{"id", 1, S | H, "ParticleIDs"});
    f(bin, FieldInfo{"bin", 1, S | H, "TimeBin"});
    f(ti_begin, FieldInfo{"ti_begin", 1, S | H, ""});
    f(ti_end, FieldInfo{"ti_end", 1, S | H, ""});
    f(dt_prev, FieldInfo{"dt_prev", 1, S | H, ""});
    f(ti_drift, FieldInfo{"ti_drift", 1, S | H, ""});
    f(min_ngb_bin, FieldInfo{"min_ngb_bin", 1, S, ""});
    f(flags, FieldInfo{"flags", 1, S | H, ""});
    const int c = compensated ? 1 : 0;
    f(omega_c, FieldInfo{"omega_c", c, X, ""});
    f(domega_dh_c, FieldInfo{"domega_dh_c", c, X, ""});
    f(T_c, FieldInfo{"T_c", 9 * c, X, ""});
    f(grad_c, FieldInfo{"grad_c", n_grad * 3 * c, X, ""});
    f(dcons_c, FieldInfo{"dcons_c", n_cons * c, X, ""});
    f(pending_c, FieldInfo{"pending_c", n_cons * c, S, ""});
    f(rate_c, FieldInfo{"rate_c", n_cons * c, X, ""});
    f(divB_c, FieldInfo{"divB_c", c, X, ""});
    f(divB_own_c, FieldInfo{"divB_own_c", c, X, ""});
    f(gradpsi_c, FieldInfo{"gradpsi_c", 3 * c, X, ""});
    f(aux_c, FieldInfo{"aux_c", n_aux * c, X, ""});
  }
  template <class F>
  void fields(F&& f) const {
    const_cast<Particles*>(this)->fields(std::forward<F>(f));
  }

  void resize(std::size_t count);
  void permute(const std::vector<std::uint32_t>& order);  // new[k] = old[order[k]]
  std::size_t bytes_per_particle() const;
};

// div v of particle i from the velocity gradient of its last evaluation (d v_k / d x_d at
// grad[(i n_grad + W_VX + k) 3 + d]).
template <int Dim>
inline double velocity_divergence(const Particles& p, std::size_t i) {
  const double* gv = &p.grad[(i * p.n_grad + W_VX) * 3];
  double div = 0;
  for (int d = 0; d < Dim; ++d) div += gv[3 * d + d];
  return div;
}

}  // namespace vpmhd
