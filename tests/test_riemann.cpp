// Unit tests of the face Riemann solvers: HLLC (Toro, Spruce & Speares 1994) and HLLD
// (Miyoshi & Kusano 2005), riemann/hllc.hpp and riemann/hlld.hpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "riemann/hllc.hpp"
#include "riemann/hlld.hpp"

using namespace vpmhd::riemann;

namespace {

using Vec8 = std::array<double, 8>;  // mass, mom[3], energy, B[3]

Vec8 vec(const RiemannFlux& f) { return {f.mass, f.mom[0], f.mom[1], f.mom[2], f.energy, f.B[0], f.B[1], f.B[2]}; }

Vec8 cons(const FaceState& s, double gamma) {
  const double v2 = s.v[0] * s.v[0] + s.v[1] * s.v[1] + s.v[2] * s.v[2];
  const double b2 = s.B[0] * s.B[0] + s.B[1] * s.B[1] + s.B[2] * s.B[2];
  return {s.rho,  s.rho * s.v[0], s.rho * s.v[1], s.rho * s.v[2], s.P / (gamma - 1) + 0.5 * s.rho * v2 + 0.5 * b2,
          s.B[0], s.B[1],         s.B[2]};
}

Vec8 exact(const FaceState& s, double gamma) {
  RiemannFlux f;
  physical_flux(s, gamma, f);
  return vec(f);
}

// The natural size of each flux component for the states involved (rho c, rho c^2 + p_T, ...,
// with c = |v| + c_f): errors are measured against these, since a component can vanish while
// its neighbours do not.
Vec8 scales(const FaceState& a, const FaceState& b, double gamma) {
  Vec8 sc{};
  for (const FaceState* s : {&a, &b}) {
    const double vv = std::sqrt(s->v[0] * s->v[0] + s->v[1] * s->v[1] + s->v[2] * s->v[2]);
    const double bb = std::sqrt(s->B[0] * s->B[0] + s->B[1] * s->B[1] + s->B[2] * s->B[2]);
    const double c = vv + fast_speed(s->rho, s->P, gamma, s->B);
    const double pt = s->P + 0.5 * bb * bb;
    const Vec8 u = cons(*s, gamma);
    const double e[8] = {s->rho * c,
                         s->rho * c * c + pt,
                         s->rho * c * c + pt,
                         s->rho * c * c + pt,
                         (u[4] + pt) * c,
                         bb * c + std::sqrt(s->rho) * c * c,
                         bb * c + std::sqrt(s->rho) * c * c,
                         bb * c + std::sqrt(s->rho) * c * c};
    for (int k = 0; k < 8; ++k) sc[k] = std::max(sc[k], e[k]);
  }
  return sc;
}

double rel_err(const Vec8& a, const Vec8& b, const Vec8& sc) {
  double e = 0;
  for (int k = 0; k < 8; ++k) e = std::max(e, std::fabs(a[k] - b[k]) / sc[k]);
  return e;
}

struct Rng {
  std::mt19937_64 g{20240611};
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  double logu(double a, double b) { return std::exp(uni(std::log(a), std::log(b))); }
  FaceState state(bool mhd) {
    FaceState s{logu(0.05, 20.0), logu(0.01, 20.0), {uni(-3, 3), uni(-3, 3), uni(-3, 3)}, {0, 0, 0}};
    if (mhd)
      for (double& b : s.B) b = uni(-3, 3);
    return s;
  }
};

FaceState mirror(const FaceState& s) {
  FaceState m = s;
  m.v[0] = -s.v[0];
  m.B[0] = -s.B[0];
  return m;
}

using Solver = RiemannFlux (*)(const FaceState&, const FaceState&, double, FaceMotion);

}  // namespace

TEST_CASE("HLLC and HLLD are consistent: F(UU) = F(U)", "[unit][riemann]") {
  Rng rng;
  const double gamma = 5.0 / 3.0;
  double worst[2][2] = {{0, 0}, {0, 0}};
  for (int it = 0; it < 500; ++it) {
    for (int is = 0; is < 2; ++is) {
      const bool mhd = is == 1;
      const Solver solve = mhd ? hlld : hllc;
      const FaceState s = rng.state(mhd);
      const Vec8 f = exact(s, gamma), u = cons(s, gamma), sc = scales(s, s, gamma);
      Vec8 lag;  // the face moves with u: F(U) - u U, no mass flux, normal field untouched
      for (int k = 0; k < 8; ++k) lag[k] = f[k] - s.v[0] * u[k];
      lag[0] = 0.0;
      lag[5] = 0.0;
      const RiemannFlux e = solve(s, s, gamma, FaceMotion::Eulerian);
      const RiemannFlux l = solve(s, s, gamma, FaceMotion::Lagrangian);
      REQUIRE(e.ok);
      REQUIRE(l.ok);
      REQUIRE_FALSE(e.hll_fallback);  // U* = U has the input's positive pressure
      REQUIRE(l.S_M == Approx(s.v[0]).margin(1e-13 * sc[0] / s.rho));
      worst[is][0] = std::max(worst[is][0], rel_err(vec(e), f, sc));
      worst[is][1] = std::max(worst[is][1], rel_err(vec(l), lag, sc));
    }
  }
  // Only rounding separates U* from U here; 1e-13 is ~500 ulp of the component scale.
  INFO("hllc eul " << worst[0][0] << " lag " << worst[0][1] << "; hlld eul " << worst[1][0] << " lag " << worst[1][1]);
  CHECK(worst[0][0] < 1e-13);
  CHECK(worst[0][1] < 1e-13);
  CHECK(worst[1][0] < 1e-13);
  CHECK(worst[1][1] < 1e-13);
}

TEST_CASE("HLLC and HLLD are mirror symmetric", "[unit][riemann]") {
  // Under x -> -x the normal v and B flip. The flux along +x' of a quantity with parity p is
  // -p times the flux along +x: mass, tangential momentum, energy and tangential B fluxes
  // change sign, the normal momentum flux (p = -1 for rho v_n) keeps it; S_M flips.
  const double sign[8] = {-1, +1, -1, -1, -1, +1, -1, -1};
  Rng rng;
  const double gamma = 1.4;
  double worst = 0;
  int fallbacks = 0;
  for (int it = 0; it < 2000; ++it) {
    const bool mhd = it % 2 == 1;
    const Solver solve = mhd ? hlld : hllc;
    FaceState L = rng.state(mhd), R = rng.state(mhd);
    R.B[0] = L.B[0];
    for (FaceMotion mo : {FaceMotion::Eulerian, FaceMotion::Lagrangian}) {
      const RiemannFlux a = solve(L, R, gamma, mo);
      const RiemannFlux b = solve(mirror(R), mirror(L), gamma, mo);
      REQUIRE(a.ok == b.ok);
      REQUIRE(a.hll_fallback == b.hll_fallback);
      fallbacks += a.hll_fallback;
      const Vec8 fa = vec(a), fb = vec(b), sc = scales(L, R, gamma);
      Vec8 fm;
      for (int k = 0; k < 8; ++k) fm[k] = sign[k] * fb[k];
      worst = std::max(worst, rel_err(fa, fm, sc));
      worst = std::max(worst, std::fabs(a.S_M + b.S_M) / sc[0] * L.rho);
    }
  }
  // The solvers are written so that the mirrored problem does the same floating-point
  // operations with flipped signs, so the fluxes agree bit for bit: a point-symmetric scene
  // stays symmetric only if every face does (Runtime.order_independent_sums, docs/vp.md).
  INFO("worst " << worst << " fallbacks " << fallbacks << " of 4000");
  CHECK(worst == 0.0);
}

TEST_CASE("A face problem that is its own mirror image exchanges exactly no mass", "[unit][riemann]") {
  // The face between a particle and its own mirror image in a point-symmetric scene: R is L
  // reflected, either through the face (v_n, B_n flip) or through its centre (v, B flip), with
  // B_n = 0 as the mean of the two sides gives it. S_M is then 0 and the two sides' star
  // fluxes agree only to rounding; the solvers take their mean (riemann/face_state.hpp, mean),
  // so that the odd fluxes vanish bit for bit instead of leaving a face that prefers a side.
  Rng rng;
  const double gamma = 5.0 / 3.0;
  int n_odd_nonzero = 0, n_rotational = 0, n = 0;
  for (int it = 0; it < 2000; ++it) {
    const bool mhd = it % 2 == 1;
    const Solver solve = mhd ? hlld : hllc;
    FaceState L = rng.state(mhd);
    L.B[0] = 0;
    FaceState R = mirror(L);
    if (it % 4 >= 2)
      for (int k = 1; k < 3; ++k) R.v[k] = -L.v[k], R.B[k] = -L.B[k];
    n_rotational += it % 4 == 3;
    const RiemannFlux f = solve(L, R, gamma, FaceMotion::Eulerian);
    REQUIRE(f.ok);
    ++n;
    // mass and energy are odd under either reflection; so are the tangential fluxes under the
    // reflection through the face
    bool odd_zero = f.mass == 0.0 && f.energy == 0.0 && f.S_M == 0.0;
    if (it % 4 < 2) odd_zero = odd_zero && f.mom[1] == 0.0 && f.mom[2] == 0.0 && f.B[1] == 0.0 && f.B[2] == 0.0;
    n_odd_nonzero += !odd_zero;
  }
  INFO(n_odd_nonzero << " of " << n << " problems (" << n_rotational << " reflected through the centre with a field)");
  CHECK(n_odd_nonzero == 0);
}

TEST_CASE("Contacts: stationary contact gives only the pressure flux - S_M follows the flow", "[unit][riemann]") {
  const double gamma = 1.4;
  SECTION("stationary, hydro and MHD with Bn != 0") {
    for (int mhd = 0; mhd < 2; ++mhd) {
      const Solver solve = mhd ? hlld : hllc;
      const double B[3] = {mhd ? 0.6 : 0.0, mhd ? 0.4 : 0.0, mhd ? -0.3 : 0.0};
      const FaceState L{1.0, 1.0, {0, 0, 0}, {B[0], B[1], B[2]}};
      const FaceState R{0.1, 1.0, {0, 0, 0}, {B[0], B[1], B[2]}};
      const double pt = 1.0 + 0.5 * (B[0] * B[0] + B[1] * B[1] + B[2] * B[2]);
      const Vec8 expect{0, pt - B[0] * B[0], -B[0] * B[1], -B[0] * B[2], 0, 0, 0, 0};
      const Vec8 sc = scales(L, R, gamma);
      for (FaceMotion mo : {FaceMotion::Eulerian, FaceMotion::Lagrangian}) {
        const RiemannFlux f = solve(L, R, gamma, mo);
        REQUIRE(f.ok);
        REQUIRE_FALSE(f.hll_fallback);
        const double err = rel_err(vec(f), expect, sc);
        INFO("mhd " << mhd << " err " << err << " S_M " << f.S_M);
        // The contact is an exact solution of both solvers; only rounding is left.
        CHECK(err < 1e-14);
        CHECK(std::fabs(f.S_M) < 1e-14);
      }
    }
  }
  SECTION("moving contact") {
    for (int mhd = 0; mhd < 2; ++mhd) {
      const Solver solve = mhd ? hlld : hllc;
      const double B[3] = {mhd ? -0.6 : 0.0, mhd ? 0.4 : 0.0, mhd ? 0.9 : 0.0};
      const FaceState L{2.0, 0.7, {0.45, 0.2, -0.1}, {B[0], B[1], B[2]}};
      const FaceState R{0.3, 0.7, {0.45, 0.2, -0.1}, {B[0], B[1], B[2]}};
      const Vec8 sc = scales(L, R, gamma);
      const RiemannFlux lag = solve(L, R, gamma, FaceMotion::Lagrangian);
      const RiemannFlux eul = solve(L, R, gamma, FaceMotion::Eulerian);
      Vec8 expect = exact(L, gamma);
      const Vec8 u = cons(L, gamma);
      for (int k = 0; k < 8; ++k) expect[k] -= L.v[0] * u[k];
      expect[0] = expect[5] = 0.0;
      INFO("mhd " << mhd << " S_M " << lag.S_M);
      CHECK(std::fabs(lag.S_M - 0.45) < 1e-14);  // exact contact: S_M = u up to rounding
      CHECK(rel_err(vec(lag), expect, sc) < 1e-14);
      // The contact moves right, so a face at rest sees the left state.
      CHECK(rel_err(vec(eul), exact(L, gamma), sc) < 1e-14);
    }
  }
}

TEST_CASE("HLLD resolves an isolated rotational discontinuity exactly", "[unit][riemann]") {
  const double gamma = 5.0 / 3.0;
  const double rho = 1.3, P = 0.5, b = 0.8, th = 2.0;
  for (double bn : {1.1, -0.7}) {
    const double ca = std::fabs(bn) / std::sqrt(rho);
    const double sg = bn > 0 ? 1.0 : -1.0;
    for (int dir : {+1, -1}) {             // right- or left-going Alfven wave, S - u = dir c_A
      for (double u : {-dir * ca, 0.3}) {  // stationary, then moving with the flow
        FaceState L{rho, P, {u, 0.1, -0.2}, {bn, b, 0.0}};
        FaceState R = L;
        R.B[1] = b * std::cos(th);
        R.B[2] = b * std::sin(th);
        // Jump conditions rho (S-u)[v_t] = -Bn [B_t], (S-u)[B_t] = -Bn [v_t] with S-u = dir c_A.
        for (int k = 1; k < 3; ++k) R.v[k] = L.v[k] - dir * sg * (R.B[k] - L.B[k]) / std::sqrt(rho);
        const double S = u + dir * ca;
        const Vec8 sc = scales(L, R, gamma);
        const Vec8 fL = exact(L, gamma), fR = exact(R, gamma);
        const Vec8 uL = cons(L, gamma), uR = cons(R, gamma);
        // Rankine-Hugoniot holds for the crafted wave (checks the setup, not the solver).
        Vec8 rh;
        for (int k = 0; k < 8; ++k) rh[k] = fR[k] - fL[k] - S * (uR[k] - uL[k]);
        REQUIRE(rel_err(rh, Vec8{}, sc) < 1e-14);
        const RiemannFlux eul = hlld(L, R, gamma, FaceMotion::Eulerian);
        const RiemannFlux lag = hlld(L, R, gamma, FaceMotion::Lagrangian);
        REQUIRE_FALSE(eul.hll_fallback);
        // Upwind side of the wave for a face at rest, and for the face moving with the flow u.
        const Vec8& up = S > 0 ? fL : fR;
        const FaceState& side = dir > 0 ? L : R;  // the state at the contact x/t = u
        Vec8 lexp = exact(side, gamma);
        const Vec8 us = cons(side, gamma);
        for (int k = 0; k < 8; ++k) lexp[k] -= u * us[k];
        lexp[0] = lexp[5] = 0.0;
        const double ee = rel_err(vec(eul), up, sc), el = rel_err(vec(lag), lexp, sc);
        INFO("bn " << bn << " dir " << dir << " u " << u << " eul " << ee << " lag " << el);
        // Exactly resolved: U* = U and U** equals the upwind state; the rest is rounding.
        CHECK(ee < 1e-12);
        CHECK(el < 1e-12);
        CHECK(std::fabs(lag.S_M - u) < 1e-12);
      }
    }
  }
}

TEST_CASE("HLLD degenerate limits are continuous", "[unit][riemann]") {
  // Bn != 0 with B_t -> 0 and c_A > a makes c_f = c_A, so S_L* -> S_L and the denominator of
  // M&K eqs. 44-45 vanishes; Bn -> 0 merges the Alfven waves with the contact.
  const double gamma = 5.0 / 3.0;
  const FaceState L{1.0, 0.1, {0.1, 0.2, 0}, {1.0, 0, 0}};
  const FaceState R{0.8, 0.08, {-0.05, 0.0, 0.1}, {1.0, 0, 0}};
  const Vec8 sc = scales(L, R, gamma);
  double worst_bt = 0, worst_bn = 0;
  for (FaceMotion mo : {FaceMotion::Eulerian, FaceMotion::Lagrangian}) {
    const RiemannFlux f0 = hlld(L, R, gamma, mo);
    REQUIRE(f0.ok);
    REQUIRE_FALSE(f0.hll_fallback);
    for (double eps : {1e-6, 1e-8, 1e-10, 1e-12}) {
      FaceState l = L, r = R;
      l.B[1] = eps;
      r.B[2] = -eps;
      const RiemannFlux f = hlld(l, r, gamma, mo);
      REQUIRE(f.ok);
      worst_bt = std::max(worst_bt, rel_err(vec(f), vec(f0), sc) / eps);
    }
    FaceState l = L, r = R;  // now Bn -> 0 with a transverse field
    l.B[1] = 0.7;
    r.B[1] = -0.4;
    l.B[0] = r.B[0] = 0.0;
    const RiemannFlux g0 = hlld(l, r, gamma, mo);
    for (double eps : {1e-5, 1e-7, 1e-9}) {
      l.B[0] = r.B[0] = eps;
      const RiemannFlux g = hlld(l, r, gamma, mo);
      REQUIRE(g.ok);
      REQUIRE(g.hll_fallback == g0.hll_fallback);
      worst_bn = std::max(worst_bn, rel_err(vec(g), vec(g0), sc) / eps);
    }
  }
  // L = R exactly at the degeneracy (q = 0 up to rounding, the guarded branch): consistency,
  // and a B_t perturbation moves the flux continuously.
  double worst_deg = 0;
  for (FaceMotion mo : {FaceMotion::Eulerian, FaceMotion::Lagrangian}) {
    const RiemannFlux f0 = hlld(L, L, gamma, mo);
    REQUIRE_FALSE(f0.hll_fallback);
    Vec8 expect = exact(L, gamma);
    if (mo == FaceMotion::Lagrangian) {
      const Vec8 u = cons(L, gamma);
      for (int k = 0; k < 8; ++k) expect[k] -= L.v[0] * u[k];
      expect[0] = expect[5] = 0.0;
    }
    CHECK(rel_err(vec(f0), expect, scales(L, L, gamma)) < 1e-13);
    for (double eps : {1e-6, 1e-9, 1e-12}) {
      FaceState l = L, r = L;
      l.B[1] = eps;
      r.B[2] = -eps;
      const RiemannFlux f = hlld(l, r, gamma, mo);
      REQUIRE(f.ok);
      worst_deg = std::max(worst_deg, rel_err(vec(f), vec(f0), sc) / eps);
    }
  }
  CHECK(worst_deg < 10);
  INFO("d flux / d B_t " << worst_bt << ", d flux / d Bn " << worst_bn << ", at L = R " << worst_deg);
  // Lipschitz with an O(1) constant through both limits (no 0/0 blow-up at the guards).
  CHECK(worst_bt < 10);
  CHECK(worst_bn < 10);
}

TEST_CASE("HLLD with B = 0 is HLLC", "[unit][riemann]") {
  Rng rng;
  const double gamma = 1.4;
  double worst = 0;
  int fallbacks = 0;
  for (int it = 0; it < 2000; ++it) {
    const FaceState L = rng.state(false), R = rng.state(false);
    for (FaceMotion mo : {FaceMotion::Eulerian, FaceMotion::Lagrangian}) {
      const RiemannFlux a = hllc(L, R, gamma, mo), b = hlld(L, R, gamma, mo);
      REQUIRE(a.hll_fallback == b.hll_fallback);
      fallbacks += a.hll_fallback;
      worst = std::max(worst, rel_err(vec(a), vec(b), scales(L, R, gamma)));
    }
  }
  // Same wave speeds and the same contact formulas: HLLD's ** states drop out at Bn = 0 and
  // its star states reduce to HLLC's; only the rounding of c_f vs c differs.
  INFO("worst " << worst << " fallbacks " << fallbacks << " of 4000");
  CHECK(worst < 1e-12);
}

namespace {

struct Cell {
  double q[8];  // conserved: rho, m[3], E, B[3]
};

FaceState prim(const Cell& c, double gamma) {
  FaceState s;
  s.rho = c.q[0];
  double v2 = 0, b2 = 0;
  for (int k = 0; k < 3; ++k) {
    s.v[k] = c.q[1 + k] / c.q[0];
    s.B[k] = c.q[5 + k];
    v2 += s.v[k] * s.v[k];
    b2 += s.B[k] * s.B[k];
  }
  s.P = (gamma - 1) * (c.q[4] - 0.5 * s.rho * v2 - 0.5 * b2);
  return s;
}

// First-order Godunov steps on a row of cells (transmissive ends), CFL 0.5; returns the
// smallest density and pressure seen and counts HLL fallbacks.
void godunov(Solver solve, std::vector<Cell>& cells, double gamma, int steps, double& rmin, double& pmin, int& nfall) {
  const int n = static_cast<int>(cells.size());
  std::vector<FaceState> w(n + 2);
  std::vector<Vec8> F(n + 1);
  for (int step = 0; step < steps; ++step) {
    for (int i = 0; i < n; ++i) w[i + 1] = prim(cells[i], gamma);
    w[0] = w[1];
    w[n + 1] = w[n];
    double smax = 0;
    for (int f = 0; f <= n; ++f) {
      const RiemannFlux r = solve(w[f], w[f + 1], gamma, FaceMotion::Eulerian);
      REQUIRE(r.ok);
      nfall += r.hll_fallback;
      smax = std::max(smax, r.smax);
      F[f] = vec(r);
    }
    const double dtdx = 0.5 / smax;  // dx = 1
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 8; ++k) cells[i].q[k] -= dtdx * (F[i + 1][k] - F[i][k]);
    for (int i = 0; i < n; ++i) {
      const FaceState s = prim(cells[i], gamma);
      rmin = std::min(rmin, s.rho);
      pmin = std::min(pmin, s.P);
    }
  }
}

}  // namespace

TEST_CASE("Strong double rarefactions stay positive after Godunov updates", "[unit][riemann]") {
  const double gamma = 1.4;
  struct Case {
    double u, bn, bt;
  };
  // Einfeldt's 1-2-3 problem (u = -+2), a stronger one near vacuum (u = -+3.5; vacuum forms
  // at |u| > 2c/(gamma-1) = 3.74), and both with transverse and oblique fields.
  const Case cases[] = {{2.0, 0, 0}, {3.5, 0, 0}, {2.0, 0, 0.5}, {3.5, 0, 0.5}, {2.0, 0.5, 0.5}, {3.5, 0.3, 1.0}};
  for (const Case& c : cases) {
    for (int mhd = 0; mhd < 2; ++mhd) {
      if (!mhd && (c.bn != 0 || c.bt != 0)) continue;
      const Solver solve = mhd ? hlld : hllc;
      const FaceState L{1.0, 0.4, {-c.u, 0, 0}, {c.bn, c.bt, 0}};
      const FaceState R{1.0, 0.4, {c.u, 0, 0}, {c.bn, c.bt, 0}};
      auto cell = [&](const FaceState& s) {
        Cell x;
        const Vec8 u = cons(s, gamma);
        std::copy(u.begin(), u.end(), x.q);
        return x;
      };
      // Row of 4 cells L L R R: the two middle cells see the three interfaces.
      std::vector<Cell> row{cell(L), cell(L), cell(R), cell(R)};
      double rmin = 1e300, pmin = 1e300;
      int nfall = 0;
      godunov(solve, row, gamma, 1, rmin, pmin, nfall);
      const FaceState m1 = prim(row[1], gamma), m2 = prim(row[2], gamma);
      const double r1 = std::min(m1.rho, m2.rho), p1 = std::min(m1.P, m2.P);
      // And the same run continued on a longer row, where the near-vacuum centre develops.
      std::vector<Cell> longrow(100, cell(L));
      for (int i = 50; i < 100; ++i) longrow[i] = cell(R);
      rmin = pmin = 1e300;
      godunov(solve, longrow, gamma, 200, rmin, pmin, nfall);
      INFO("u " << c.u << " bn " << c.bn << " bt " << c.bt << " mhd " << mhd << " one step: rho " << r1 << " p " << p1
                << "; 200 steps: rho " << rmin << " p " << pmin << " fallbacks " << nfall);
      // HLL/HLLC/HLLD with bounding speeds are positively conservative (Einfeldt et al. 1991).
      CHECK(r1 > 0);
      CHECK(p1 > 0);
      CHECK(rmin > 0);
      CHECK(pmin > 0);
    }
  }
}

TEST_CASE("HLLD falls back to HLL only where it must", "[unit][riemann]") {
  const double gamma = 2.0;
  SECTION("Brio-Wu states: admissible, no fallback") {
    const FaceState L{1.0, 1.0, {0, 0, 0}, {0.75, 1.0, 0}};
    const FaceState R{0.125, 0.1, {0, 0, 0}, {0.75, -1.0, 0}};
    for (FaceMotion mo : {FaceMotion::Eulerian, FaceMotion::Lagrangian}) {
      const RiemannFlux f = hlld(L, R, gamma, mo);
      CHECK(f.ok);
      CHECK_FALSE(f.hll_fallback);
    }
  }
  SECTION("1-2-3 problem: p_T* < 0, fallback") {
    // p_T* = p_T - rho c_f (u_R - u_L)/2 + ... is negative for u = -+2: no admissible star state.
    const FaceState L{1.0, 0.4, {-2, 0, 0}, {0.0, 0.5, 0}};
    const FaceState R{1.0, 0.4, {2, 0, 0}, {0.0, 0.5, 0}};
    const RiemannFlux f = hlld(L, R, 1.4, FaceMotion::Eulerian);
    CHECK(f.ok);
    CHECK(f.hll_fallback);
  }
  SECTION("bad input: not ok") {
    const FaceState L{-1.0, 0.4, {0, 0, 0}, {0.0, 0.5, 0}};
    const FaceState R{1.0, 0.4, {0, 0, 0}, {0.0, 0.5, 0}};
    CHECK_FALSE(hlld(L, R, 1.4, FaceMotion::Eulerian).ok);
    CHECK_FALSE(hllc(L, R, 1.4, FaceMotion::Lagrangian).ok);
  }
}
