#pragma once
// Faces solved W at a time: the effective face of Eq. 10, the reconstruction and pairwise
// limiter, Eq. 15-16's normal field and HLLD's Lagrangian flux (Miyoshi & Kusano 2005, eqs.
// 38-63; face.hpp and hlld.hpp), on packs of two faces (core/simd.hpp). The scalar face is
// instruction-bound, not memory-bound (docs/performance.md, "Roofline"): one face per
// instruction stream leaves half of each packed register idle.
//
// Each lane repeats the scalar code's operations in the scalar code's order, so a face's flux
// is the scalar one bit for bit. Where the scalar code would branch off its common path (an
// ill-conditioned E, the limiter's sign-keeping bound, an inadmissible or degenerate star
// state, a weak normal field, M&K's eq. 67 retry, the HLL fallback, the first-order retry) the
// lane is marked and the caller solves that face with the scalar face_flux instead.
//
// For MFM faces of the schemes with FieldFaces' face hooks (direct, cg, vp, ep), through
// images that do not transform; everything else keeps the scalar face.
#include <cmath>

#include "core/particles.hpp"
#include "core/simd.hpp"
#include "hydro/config.hpp"
#include "hydro/face.hpp"
#include "kernels/kernels.hpp"

namespace vpmhd {

enum class Lane : unsigned char { solved, no_face, scalar };

template <int Dim, int W = 4>
struct FaceBatch {
  static_assert(W % simd::width == 0);
  int n = 0;
  int i[W], j[W];
  bool ai[W], aj[W];
  double dx[3][W], r2[W];
  // Results, per lane.
  Lane status[W];
  double A[3][W], amag[W];
  double F[N_CONS_MAX][W];
  double vsig[W], Bn[W], Bn_own[W], psi[W];

  void add(int a, int b, const double* d, double rr, bool ua, bool ub) {
    i[n] = a;
    j[n] = b;
    ai[n] = ua;
    aj[n] = ub;
    for (int k = 0; k < 3; ++k) dx[k][n] = k < Dim ? d[k] : 0.0;
    r2[n] = rr;
    ++n;
  }
  bool full() const { return n == W; }
};

namespace face_lanes {
using simd::D;
using simd::M;

// V^2 W(r, H) inside the support, 0 outside: Kernel::W times V V, as face_area takes it.
template <int Dim>
inline D weight(const Kernel<Dim>& K, D r, D H, D V) {
  const D hinv = 1.0 / H;
  const D q = r * hinv, t = 1.0 - q;
  D w;
  switch (K.type) {
    case KernelType::CubicSpline: {
      const D w_in = 1.0 - 6.0 * q * q + 6.0 * q * q * q, w_out = 2.0 * t * t * t;
      w = simd::sel(q < 0.5, w_in, w_out);
      break;
    }
    case KernelType::WendlandC2:
      if constexpr (Dim == 1) {
        w = t * t * t * (1.0 + 3.0 * q);
      } else {
        const D t3 = t * t * t;
        w = t3 * t * (1.0 + 4.0 * q);
      }
      break;
    default:
      if constexpr (Dim == 1) {
        const D t4 = t * t * t * t;
        w = t4 * t * (1.0 + 5.0 * q + 8.0 * q * q);
      } else {
        const D t5 = t * t * t * t * t;
        w = t5 * t * (1.0 + 6.0 * q + 35.0 / 3.0 * q * q);
      }
  }
  const D zero = simd::splat(0.0);
  w = simd::sel(q >= 1.0, zero, w);
  D inv = hinv;
  if constexpr (Dim >= 2) inv = hinv * hinv;
  if constexpr (Dim == 3) inv = inv * hinv;
  const D Wv = K.sigma * inv * w;
  return simd::sel(r < H, Wv * V * V, zero);
}

// riemann::fast_speed.
inline D fast_speed(D rho, D P, double gamma, D b0, D b1, D b2) {
  const D irho = 1.0 / rho;
  const D a2 = gamma * P * irho;
  const D bb = (b0 * b0 + b1 * b1 + b2 * b2) * irho;
  const D bn2 = b0 * b0 * irho;
  const D s = a2 + bb;
  const D d = simd::sqrt(simd::max(simd::splat(0.0), (a2 - bb) * (a2 - bb) + 4.0 * a2 * (bb - bn2)));
  return simd::sqrt(0.5 * (s + d));
}

// Everything a lane carries between the stages.
template <int Dim, int W>
struct Work {
  static constexpr int NP = N_PRIM_MAX, C = W / simd::width;
  double r[W], hI[W], hJ[W], VI[W], VJ[W], chI[W], chJ[W];
  double TI[Dim * Dim][W], TJ[Dim * Dim][W];
  double qI[NP][W], qJ[NP][W], gI[NP][Dim][W], gJ[NP][Dim][W];
  double wL[NP][W], wR[NP][W];
  double n[3][W], t1[3][W], t2[3][W], vf[3][W];
  double L[8][W], R[8][W];  // face-frame states: rho, P, v_n, v_t1, v_t2, B_n, B_t1, B_t2
  double psiR[W];
  // HLLD's fan: outer speeds, contact, p_T*, B_n, p_TL + p_TR, the two outer star states.
  double sL[W], sR[W], sM[W], ptS[W], bn[W], ptLR[W];
  double star_rho[2][W], star_en[2][W], star_vb[2][W], star_vt[2][2][W], star_bt[2][2][W];
  double fin[W];
  // The Lagrangian flux in the face frame: momentum, energy, tangential induction.
  double mom[3][W], en[W], ind[2][W];
  M slow[C], ok[C], face[C];
};
enum : int { S_RHO = 0, S_P, S_VN, S_VT1, S_VT2, S_BN, S_BT1, S_BT2 };

template <int Dim, int W>
inline void gather(const FaceBatch<Dim, W>& b, const Particles& p, Work<Dim, W>& w) {
  const int np = p.n_prim, ng3 = p.n_grad * 3;
  bool slow[W];
  for (int l = 0; l < W; ++l) {
    const int i = b.i[l], j = b.j[l];
    w.r[l] = std::sqrt(b.r2[l]);
    w.hI[l] = p.h[i];
    w.hJ[l] = p.h[j];
    w.VI[l] = p.volume[i];
    w.VJ[l] = p.volume[j];
    w.chI[l] = p.ch[i];
    w.chJ[l] = p.ch[j];
    slow[l] = ((p.flags[i] | p.flags[j]) & 1) != 0;  // E ill-conditioned: the radial face
    for (int a = 0; a < Dim; ++a)
      for (int c = 0; c < Dim; ++c) {
        w.TI[Dim * a + c][l] = p.T[i * 9 + 3 * a + c];
        w.TJ[Dim * a + c][l] = p.T[j * 9 + 3 * a + c];
      }
    for (int f = 0; f < Work<Dim, W>::NP; ++f) {
      w.qI[f][l] = p.prim[i * np + f];
      w.qJ[f][l] = p.prim[j * np + f];
      for (int d = 0; d < Dim; ++d) {
        w.gI[f][d][l] = p.grad[i * ng3 + 3 * f + d];
        w.gJ[f][d][l] = p.grad[j * ng3 + 3 * f + d];
      }
    }
  }
  for (int c = 0; c < Work<Dim, W>::C; ++c) w.slow[c] = simd::mask(slow[2 * c], slow[2 * c + 1]);
}

// face_area's A_ij = (V_i^2 W_i T_i + V_j^2 W_j T_j) dx, its length, the unit normal and the
// tangents of face_basis.
template <int Dim, int W>
inline void area(FaceBatch<Dim, W>& b, const Kernel<Dim>& K, Work<Dim, W>& w) {
  for (int c = 0, l = 0; c < Work<Dim, W>::C; ++c, l += simd::width) {
    auto ld = [&](const double* a) { return simd::load(a + l); };
    const D r = ld(w.r);
    const D wi = weight<Dim>(K, r, ld(w.hI), ld(w.VI)), wj = weight<Dim>(K, r, ld(w.hJ), ld(w.VJ));
    const D zero = simd::splat(0.0), one = simd::splat(1.0);
    D A[3] = {zero, zero, zero}, a2 = zero;
    for (int a = 0; a < Dim; ++a) {
      D s = zero;
      for (int e = 0; e < Dim; ++e) s += (wi * ld(w.TI[Dim * a + e]) + wj * ld(w.TJ[Dim * a + e])) * ld(b.dx[e]);
      A[a] = s;
      a2 += s * s;
    }
    w.face[c] = a2 > 0.0;
    const D amag = simd::sqrt(a2);
    simd::store(b.amag + l, amag);
    D n[3] = {zero, zero, zero}, t1[3] = {zero, zero, zero}, t2[3] = {zero, zero, one};
    for (int d = 0; d < Dim; ++d) n[d] = A[d] / amag;
    if constexpr (Dim == 1) {
      t1[1] = one;
    } else if constexpr (Dim == 2) {
      t1[0] = -n[1];
      t1[1] = n[0];
    } else {
      const M x = simd::abs(n[0]) < 0.9;
      const D a0 = simd::sel(x, one, zero), a1 = simd::sel(x, zero, one), az = zero;
      t1[0] = a1 * n[2] - az * n[1];
      t1[1] = az * n[0] - a0 * n[2];
      t1[2] = a0 * n[1] - a1 * n[0];
      const D inv = 1.0 / simd::sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
      for (int d = 0; d < 3; ++d) t1[d] *= inv;
      t2[0] = n[1] * t1[2] - n[2] * t1[1];
      t2[1] = n[2] * t1[0] - n[0] * t1[2];
      t2[2] = n[0] * t1[1] - n[1] * t1[0];
    }
    for (int d = 0; d < 3; ++d) {
      simd::store(b.A[d] + l, A[d]);
      simd::store(w.n[d] + l, n[d]);
      simd::store(w.t1[d] + l, t1[d]);
      simd::store(w.t2[d] + l, t2[d]);
    }
  }
}

// reconstruct() to the midpoint and pairwise_limit(), for every primitive.
template <int Dim, int W>
inline void reconstruct(const FaceBatch<Dim, W>& b, const PhysicsConfig& cfg, Work<Dim, W>& w) {
  const double psi2 = cfg.pairwise_midpoint;
  for (int c = 0, l = 0; c < Work<Dim, W>::C; ++c, l += simd::width) {
    auto ld = [&](const double* a) { return simd::load(a + l); };
    D sI[Dim], sJ[Dim];
    for (int d = 0; d < Dim; ++d) {
      sI[d] = 0.5 * ld(b.dx[d]);
      sJ[d] = -0.5 * ld(b.dx[d]);
    }
    M slow = w.slow[c];
    for (int f = 0; f < Work<Dim, W>::NP; ++f) {
      const D qi = ld(w.qI[f]), qj = ld(w.qJ[f]);
      D vL = qi, vR = qj;
      for (int d = 0; d < Dim; ++d) vL += ld(w.gI[f][d]) * sI[d];
      for (int d = 0; d < Dim; ++d) vR += ld(w.gJ[f][d]) * sJ[d];
      const D dq = simd::abs(qi - qj);
      const D qmin = simd::min(qi, qj), qmax = simd::max(qi, qj);
      const D qbar = 0.5 * (qi + qj);
      const D lo = qmin - 0.5 * dq, hi = qmax + 0.5 * dq;
      const M same = qi == qj;
      // The sign-keeping bound divides: rare, left to the scalar face.
      if (f == W_RHO || f == W_P) slow |= ~same & (lo <= 0.0);
      const D up = qbar + psi2 * dq, dn = qbar - psi2 * dq;
      const D upL = simd::max(lo, simd::min(vL, up)), dnL = simd::min(hi, simd::max(vL, dn));
      const D upR = simd::max(lo, simd::min(vR, up)), dnR = simd::min(hi, simd::max(vR, dn));
      simd::store(w.wL[f] + l, simd::sel(same, qi, simd::sel(qi < qj, upL, dnL)));
      simd::store(w.wR[f] + l, simd::sel(same, qj, simd::sel(qj < qi, upR, dnR)));
    }
    w.slow[c] = slow;
  }
}

// make_state() of face_flux and FieldFaces::face_field, then Eq. 15-16's normal field and psi
// (FieldFaces::face_normal_field).
template <int Dim, int W>
inline void states(FaceBatch<Dim, W>& b, const PhysicsConfig& cfg, Work<Dim, W>& w) {
  for (int c = 0, l = 0; c < Work<Dim, W>::C; ++c, l += simd::width) {
    auto ld = [&](const double* a) { return simd::load(a + l); };
    D n[3], t1[3], t2[3], vf[3];
    for (int d = 0; d < 3; ++d) {
      n[d] = ld(w.n[d]), t1[d] = ld(w.t1[d]), t2[d] = ld(w.t2[d]);
      vf[d] = 0.5 * (ld(w.qI[W_VX + d]) + ld(w.qJ[W_VX + d]));
      simd::store(w.vf[d] + l, vf[d]);
    }
    auto rotate = [&](const double(*q)[W], D* s) {
      s[S_RHO] = ld(q[W_RHO]);
      s[S_P] = ld(q[W_P]);
      const D u0 = ld(q[W_VX]) - vf[0], u1 = ld(q[W_VY]) - vf[1], u2 = ld(q[W_VZ]) - vf[2];
      const D B0 = ld(q[W_BX]), B1 = ld(q[W_BY]), B2 = ld(q[W_BZ]);
      s[S_VN] = u0 * n[0] + u1 * n[1] + u2 * n[2];
      s[S_VT1] = u0 * t1[0] + u1 * t1[1] + u2 * t1[2];
      s[S_VT2] = u0 * t2[0] + u1 * t2[1] + u2 * t2[2];
      s[S_BN] = B0 * n[0] + B1 * n[1] + B2 * n[2];
      s[S_BT1] = B0 * t1[0] + B1 * t1[1] + B2 * t1[2];
      s[S_BT2] = B0 * t2[0] + B1 * t2[1] + B2 * t2[2];
    };
    D sl[8], sr[8];
    rotate(w.wL, sl);
    rotate(w.wR, sr);
    const D ch = simd::max(ld(w.chI), ld(w.chJ));
    const D zero = simd::splat(0.0);
    const D psiL = cfg.dedner ? ld(w.qI[W_PSI]) : zero, psiR = cfg.dedner ? ld(w.qJ[W_PSI]) : zero;
    const D Bn0 = 0.5 * (sl[S_BN] + sr[S_BN]);
    const D psi0 = 0.5 * (psiL + psiR);
    D Bn = Bn0, psi = psi0;
    if (cfg.dedner) {
      const M clean = ch > 0.0;
      Bn = simd::sel(clean, Bn0 + (psiL - psiR) / (2.0 * ch), Bn0);
      psi = simd::sel(clean, psi0 + 0.5 * ch * (sl[S_BN] - sr[S_BN]), psi0);
    }
    simd::store(b.psi + l, psi);
    simd::store(b.Bn + l, Bn);
    simd::store(b.Bn_own + l, Bn0);
    sl[S_BN] = sr[S_BN] = Bn;
    simd::store(w.psiR + l, psiR);
    for (int k = 0; k < 8; ++k) simd::store(w.L[k] + l, sl[k]), simd::store(w.R[k] + l, sr[k]);
  }
}

// hlld() in Lagrangian mode on its first, Davis-bounded fan: eqs. 38, 41 and the outer star
// states of eqs. 43-48. `fin` gathers x * 0 over everything the scalar solver tests with
// isfinite: it stays 0 only if all of that is finite.
template <int Dim, int W>
inline void hlld_outer(const PhysicsConfig& cfg, Work<Dim, W>& w) {
  const double gamma = cfg.gamma;
  for (int c = 0, l = 0; c < Work<Dim, W>::C; ++c, l += simd::width) {
    auto ld = [&](const double* a) { return simd::load(a + l); };
    D fin = simd::splat(0.0), sl[8], sr[8];
    for (int k = 0; k < 8; ++k) {
      sl[k] = ld(w.L[k]), sr[k] = ld(w.R[k]);
      fin += sl[k] * 0.0 + sr[k] * 0.0;
    }
    M ok = (sl[S_RHO] > 0.0) & (sr[S_RHO] > 0.0) & (sl[S_P] > 0.0) & (sr[S_P] > 0.0);
    auto energy = [&](const D* s) {  // conserved()
      const D v2 = s[S_VN] * s[S_VN] + s[S_VT1] * s[S_VT1] + s[S_VT2] * s[S_VT2];
      const D b2 = s[S_BN] * s[S_BN] + s[S_BT1] * s[S_BT1] + s[S_BT2] * s[S_BT2];
      return s[S_P] / (gamma - 1.0) + 0.5 * s[S_RHO] * v2 + 0.5 * b2;
    };
    auto ptot = [](const D* s) {
      return s[S_P] + 0.5 * (s[S_BN] * s[S_BN] + s[S_BT1] * s[S_BT1] + s[S_BT2] * s[S_BT2]);
    };
    const D uL = energy(sl), uR = energy(sr);
    const D cfL = fast_speed(sl[S_RHO], sl[S_P], gamma, sl[S_BN], sl[S_BT1], sl[S_BT2]);
    const D cfR = fast_speed(sr[S_RHO], sr[S_P], gamma, sr[S_BN], sr[S_BT1], sr[S_BT2]);
    const D sL = simd::min(sl[S_VN] - cfL, sr[S_VN] - cfR), sR = simd::max(sl[S_VN] + cfL, sr[S_VN] + cfR);
    const D bn = 0.5 * (sl[S_BN] + sr[S_BN]), bn2 = bn * bn;
    const D ptL = ptot(sl), ptR = ptot(sr);
    const D dL = sl[S_RHO] * (sL - sl[S_VN]), dR = sr[S_RHO] * (sR - sr[S_VN]);
    const D den = dR - dL, iden = 1.0 / den;
    const D sM = ((dR * sr[S_VN] - dL * sl[S_VN]) + (ptL - ptR)) * iden;
    const D ptS = ((dR * ptL - dL * ptR) + (dL * dR) * (sr[S_VN] - sl[S_VN])) * iden;
    fin += sM * 0.0 + ptS * 0.0;
    ok &= den > 0.0;
    auto star = [&](const D* s, D u, D S, D d, D pt, int k) {
      const D e = S - sM, ie = 1.0 / e;
      const D rho = d * ie;
      const D q = d * e - bn2, scale = d * (S - s[S_VN]) + bn2;
      ok &= simd::abs(q) > 1e-10 * scale;  // else the degenerate limit below M&K's eq. 47
      const D iq = 1.0 / q;
      const D cv = bn * (sM - s[S_VN]) * iq, cb = (d * (S - s[S_VN]) - bn2) * iq;
      D vt[2], bt[2];
      for (int m = 0; m < 2; ++m) {
        vt[m] = s[S_VT1 + m] - s[S_BT1 + m] * cv;
        bt[m] = s[S_BT1 + m] * cb;
      }
      const D vb = s[S_VN] * s[S_BN] + s[S_VT1] * s[S_BT1] + s[S_VT2] * s[S_BT2];
      const D vbS = sM * bn + vt[0] * bt[0] + vt[1] * bt[1];
      const D en = (((S - s[S_VN]) * u - pt * s[S_VN]) + (ptS * sM + bn * (vb - vbS))) * ie;
      fin += rho * 0.0 + (rho * sM) * 0.0 + (rho * vt[0]) * 0.0 + (rho * vt[1]) * 0.0 + en * 0.0 + bt[0] * 0.0 +
             bt[1] * 0.0;
      simd::store(w.star_rho[k] + l, rho);
      simd::store(w.star_en[k] + l, en);
      simd::store(w.star_vb[k] + l, vbS);
      for (int m = 0; m < 2; ++m) simd::store(w.star_vt[k][m] + l, vt[m]), simd::store(w.star_bt[k][m] + l, bt[m]);
    };
    star(sl, uL, sL, dL, ptL, 0);
    star(sr, uR, sR, dR, ptR, 1);
    simd::store(w.sL + l, sL), simd::store(w.sR + l, sR), simd::store(w.sM + l, sM);
    simd::store(w.ptS + l, ptS), simd::store(w.bn + l, bn), simd::store(w.ptLR + l, ptL + ptR);
    simd::store(w.fin + l, fin);
    w.ok[c] = ok;
  }
}

// hlld_fan's inner states (eqs. 51, 59-63), its admissibility test and the Lagrangian flux
// F(U**) - S_M U** at the contact.
template <int Dim, int W>
inline void hlld_inner(const PhysicsConfig& cfg, Work<Dim, W>& w) {
  const double gamma = cfg.gamma;
  for (int c = 0, l = 0; c < Work<Dim, W>::C; ++c, l += simd::width) {
    auto ld = [&](const double* a) { return simd::load(a + l); };
    const D sL = ld(w.sL), sR = ld(w.sR), sM = ld(w.sM), ptS = ld(w.ptS), bn = ld(w.bn), bn2 = bn * bn;
    const D rL = ld(w.star_rho[0]), rR = ld(w.star_rho[1]);
    const D zero = simd::splat(0.0);
    const D sqL = simd::sqrt(simd::max(rL, zero)), sqR = simd::sqrt(simd::max(rR, zero));
    const D sLs = sM - simd::abs(bn) / sqL, sRs = sM + simd::abs(bn) / sqR;
    const M rotational = 0.5 * bn2 > 1e-12 * simd::max(simd::abs(ptS), ld(w.ptLR));
    const D sg = simd::sel(bn > 0.0, simd::splat(1.0), simd::splat(-1.0));
    const D inv = 1.0 / (sqL + sqR);
    D vt[2][2], bt[2][2], vtt[2], btt[2];
    for (int k = 0; k < 2; ++k)
      for (int m = 0; m < 2; ++m) vt[k][m] = ld(w.star_vt[k][m]), bt[k][m] = ld(w.star_bt[k][m]);
    for (int m = 0; m < 2; ++m) {
      const D vl = vt[0][m], vr = vt[1][m], bl = bt[0][m], br = bt[1][m];
      vtt[m] = ((sqL * vl + sqR * vr) + (br - bl) * sg) * inv;
      btt[m] = ((sqL * br + sqR * bl) + (sqL * sqR) * (vr - vl) * sg) * inv;
    }
    const D vbtt = sM * bn + vtt[0] * btt[0] + vtt[1] * btt[1];
    const D eL = ld(w.star_en[0]), eR = ld(w.star_en[1]);
    const D cL = eL + -1.0 * sqL * (ld(w.star_vb[0]) - vbtt) * sg;
    const D cR = eR + 1.0 * sqR * (ld(w.star_vb[1]) - vbtt) * sg;
    const D fin = ld(w.fin) + cL * 0.0 + cR * 0.0 + (rL * vtt[0]) * 0.0 + (rL * vtt[1]) * 0.0 + (rR * vtt[0]) * 0.0 +
                  (rR * vtt[1]) * 0.0 + btt[0] * 0.0 + btt[1] * 0.0;
    const D tol = 1e-12 * (simd::abs(sL) + simd::abs(sR));
    auto pgas_ok = [&](D rho, D en, const D* b, const D* v) {
      const D b2 = bn * bn + b[0] * b[0] + b[1] * b[1];
      const D v2 = sM * sM + v[0] * v[0] + v[1] * v[1];
      const D pg = (gamma - 1.0) * (en - 0.5 * rho * v2 - 0.5 * b2);
      return (ptS - 0.5 * b2 > 0.0) & (pg > 0.0);
    };
    const M pgas = pgas_ok(rL, eL, bt[0], vt[0]) & pgas_ok(rR, eR, bt[1], vt[1]) & pgas_ok(rL, cL, btt, vtt) &
                   pgas_ok(rR, cR, btt, vtt);
    const M admissible = w.ok[c] & (fin == 0.0) & (rL > 0.0) & (rR > 0.0) & (sL < sM) & (sM < sR) & pgas & rotational &
                         (sLs >= sL - tol) & (sRs <= sR + tol);
    w.slow[c] |= ~admissible;
    simd::store(w.mom[0] + l, ptS - bn2);
    simd::store(w.mom[1] + l, -bn * btt[0]);
    simd::store(w.mom[2] + l, -bn * btt[1]);
    simd::store(w.en + l, ptS * sM - bn * (sM * bn + vtt[0] * btt[0] + vtt[1] * btt[1]));
    simd::store(w.ind[0] + l, -bn * vtt[0]);
    simd::store(w.ind[1] + l, -bn * vtt[1]);
  }
}

// Back to lab axes and the lab frame (face_flux, FieldFaces::face_induction_flux), the
// pairwise signal speed of Hopkins 2015, Eq. 31, and each lane's verdict.
template <int Dim, int W>
inline void to_lab(FaceBatch<Dim, W>& b, const PhysicsConfig& cfg, Work<Dim, W>& w) {
  const double gamma = cfg.gamma;
  for (int c = 0, l = 0; c < Work<Dim, W>::C; ++c, l += simd::width) {
    auto ld = [&](const double* a) { return simd::load(a + l); };
    const D mass = simd::splat(0.0);
    D n[3], t1[3], t2[3], vf[3], mom[3];
    for (int d = 0; d < 3; ++d) n[d] = ld(w.n[d]), t1[d] = ld(w.t1[d]), t2[d] = ld(w.t2[d]), vf[d] = ld(w.vf[d]);
    const D m0 = ld(w.mom[0]), m1 = ld(w.mom[1]), m2 = ld(w.mom[2]);
    for (int d = 0; d < 3; ++d) mom[d] = m0 * n[d] + m1 * t1[d] + m2 * t2[d];
    const D vf2 = vf[0] * vf[0] + vf[1] * vf[1] + vf[2] * vf[2];
    simd::store(b.F[C_MASS] + l, mass);
    for (int d = 0; d < 3; ++d) simd::store(b.F[C_MOMX + d] + l, mom[d] + vf[d] * mass);
    simd::store(b.F[C_ENERGY] + l, ld(w.en) + vf[0] * mom[0] + vf[1] * mom[1] + vf[2] * mom[2] + 0.5 * vf2 * mass);
    const D Bn = ld(b.Bn), sm = ld(w.sM), b1 = ld(w.ind[0]), b2 = ld(w.ind[1]);
    for (int d = 0; d < 3; ++d) simd::store(b.F[C_VBX + d] + l, b1 * t1[d] + b2 * t2[d] - Bn * (vf[d] + sm * n[d]));
    simd::store(b.F[C_MPSI] + l, mass * ld(w.psiR));
    auto signal = [&](const double(*q)[W]) {
      const D bx = ld(q[W_BX]), by = ld(q[W_BY]), bz = ld(q[W_BZ]);
      return simd::sqrt((gamma * ld(q[W_P]) + (bx * bx + by * by + bz * bz)) / ld(q[W_RHO]));
    };
    const D ci = signal(w.qI), cj = signal(w.qJ);
    D vr = simd::splat(0.0);
    for (int d = 0; d < Dim; ++d) vr += (ld(w.qJ[W_VX + d]) - ld(w.qI[W_VX + d])) * ld(b.dx[d]);
    vr /= ld(w.r);
    simd::store(b.vsig + l, ci + cj - simd::min(simd::splat(0.0), vr));
    for (int k = 0; k < simd::width; ++k)
      b.status[l + k] = !simd::lane(w.face[c], k)  ? Lane::no_face
                        : simd::lane(w.slow[c], k) ? Lane::scalar
                                                   : Lane::solved;
  }
}

}  // namespace face_lanes

// Solves the batch's faces; a lane left `scalar` is for face_flux to solve.
template <int Dim, int W>
[[gnu::flatten]] void solve_faces(FaceBatch<Dim, W>& b, const Particles& p, const Kernel<Dim>& K,
                                  const PhysicsConfig& cfg) {
  for (int l = b.n; l < W; ++l) {  // a partial batch: the spare lanes repeat the first face
    b.i[l] = b.i[0], b.j[l] = b.j[0], b.r2[l] = b.r2[0];
    for (int d = 0; d < 3; ++d) b.dx[d][l] = b.dx[d][0];
  }
  face_lanes::Work<Dim, W> w;
  face_lanes::gather(b, p, w);
  face_lanes::area(b, K, w);
  face_lanes::reconstruct(b, cfg, w);
  face_lanes::states(b, cfg, w);
  face_lanes::hlld_outer(cfg, w);
  face_lanes::hlld_inner(cfg, w);
  face_lanes::to_lab(b, cfg, w);
}

}  // namespace vpmhd
