// The batched faces of hydro/face_batch.hpp against the scalar face of hydro/face.hpp: every
// lane the batch solves must carry the scalar face's flux bit for bit, and must be a face the
// scalar code solves on its common path (no retry, no HLL fallback).
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "harness.hpp"
#include "hydro/face.hpp"
#include "hydro/face_batch.hpp"
#include "mhd/direct/scheme.hpp"

using namespace vpmhd;

namespace {

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// Fills a disordered periodic set with MHD states: smooth fields with a few particles that send
// their faces off the common path (an ill-conditioned E, a tenfold density jump that brings in
// the limiter's sign-keeping bound, no field, no cleaning speed).
template <int Dim>
Particles face_states(int n, unsigned seed) {
  const Particles s = test::disordered_set<Dim>(n, 0.3, seed, default_neighbours<Dim>());
  Particles p;
  p.n_prim = N_PRIM_MAX;
  p.n_grad = N_PRIM_MAX;
  p.n_cons = N_CONS_MAX;
  p.resize(s.n);
  p.x = s.x;
  p.h = s.h;
  p.flags = s.flags;
  std::mt19937_64 rng(seed + 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double V = std::pow(1.0 / n, Dim);
  for (std::size_t i = 0; i < p.n; ++i) {
    double* q = &p.prim[i * N_PRIM_MAX];
    q[W_RHO] = 1.0 + 0.3 * u(rng);
    q[W_P] = 1.0 + 0.3 * u(rng);
    for (int d = 0; d < 3; ++d) q[W_VX + d] = 0.5 * u(rng);
    for (int d = 0; d < 3; ++d) q[W_BX + d] = 0.4 + 0.4 * u(rng);
    q[W_PSI] = 0.01 * u(rng);
    for (int k = 0; k < N_PRIM_MAX * 3; ++k) p.grad[i * N_PRIM_MAX * 3 + k] = 0.5 * u(rng);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) p.T[i * 9 + 3 * a + b] = (a == b ? 1.0 : 0.1 * u(rng)) / V;
    p.volume[i] = V * (1.0 + 0.1 * u(rng));
    p.ch[i] = 1.0 + 0.1 * u(rng);
    const double pick = 0.5 * (1.0 + u(rng));
    if (pick < 0.03)
      p.flags[i] |= 1;
    else if (pick < 0.08)
      q[W_RHO] *= 10.0;
    else if (pick < 0.10)
      q[W_BX] = q[W_BY] = q[W_BZ] = 0.0;
    else if (pick < 0.12)
      p.ch[i] = 0.0;
  }
  return p;
}

struct Tally {
  long solved = 0, scalar = 0, none = 0, mismatches = 0, off_path = 0;
};

// Every pair within reach, in batches, each lane checked against face_area + face_flux.
template <int Dim>
Tally check_batches(KernelType kt, bool dedner, unsigned seed) {
  const int n = Dim == 2 ? 14 : 6;
  Particles p = face_states<Dim>(n, seed);
  Kernel<Dim> K(kt);
  PhysicsConfig cfg;
  cfg.kernel = kt;
  cfg.dedner = dedner;
  FaceCounters counters;
  Tally t;
  FaceBatch<Dim> b;
  auto check = [&] {
    solve_faces(b, p, K, cfg);
    for (int l = 0; l < b.n; ++l) {
      const int i = b.i[l], j = b.j[l];
      const double dx[3] = {b.dx[0][l], b.dx[1][l], b.dx[2][l]};
      const double r = std::sqrt(b.r2[l]);
      double A[3];
      face_area<Dim>(p, K, i, j, dx, r, A);
      double a2 = 0;
      for (int d = 0; d < Dim; ++d) a2 += A[d] * A[d];
      if (b.status[l] == Lane::no_face) {
        ++t.none;
        if (a2 > 0) ++t.mismatches;
        continue;
      }
      if (b.status[l] == Lane::scalar) {
        ++t.scalar;
        continue;
      }
      ++t.solved;
      const long before = counters.retries + counters.fallbacks;
      FaceFlux ff;
      const double amag = std::sqrt(a2);
      const bool ok = face_flux<Dim, mhd::Direct>(p, cfg, i, j, dx, r, A, amag, &p.prim[j * N_PRIM_MAX],
                                                  &p.grad[j * N_PRIM_MAX * 3], ff, &counters);
      if (!ok || counters.retries + counters.fallbacks != before) ++t.off_path;
      bool same = same_bits(amag, b.amag[l]) && same_bits(ff.vsig, b.vsig[l]) && same_bits(ff.Bn, b.Bn[l]) &&
                  same_bits(ff.Bn_own, b.Bn_own[l]) && same_bits(ff.psi, b.psi[l]);
      for (int d = 0; d < Dim; ++d) same = same && same_bits(A[d], b.A[d][l]);
      for (int k = 0; k < N_CONS_MAX; ++k) same = same && same_bits(ff.F[k], b.F[k][l]);
      if (!same) ++t.mismatches;
    }
    b.n = 0;
  };
  test::brute_force_pairs<Dim>(p, [&](int i, int j, const std::array<double, 3>& dx, double r2) {
    b.add(i, j, dx.data(), r2, true, true);
    if (b.full()) check();
  });
  if (b.n) check();
  return t;
}

template <int Dim>
void expect_scalar_bits(KernelType kt, bool dedner) {
  const Tally t = check_batches<Dim>(kt, dedner, 11);
  INFO("solved " << t.solved << ", scalar " << t.scalar << ", no face " << t.none);
  CHECK(t.mismatches == 0);
  CHECK(t.off_path == 0);
  // The states are built so that both paths are taken: most faces on the batch's, and the
  // planted particles' faces (about a fifth of all) on the scalar one.
  CHECK(t.solved > 2 * t.scalar);
  CHECK(t.scalar > 0);
}

}  // namespace

TEST_CASE("batched faces carry the scalar face's flux bit for bit, or leave the face to it", "[unit][riemann]") {
  SECTION("2D, cubic spline, Dedner") { expect_scalar_bits<2>(KernelType::CubicSpline, true); }
  SECTION("2D, Wendland C2, no cleaning") { expect_scalar_bits<2>(KernelType::WendlandC2, false); }
  SECTION("3D, Wendland C4, Dedner") { expect_scalar_bits<3>(KernelType::WendlandC4, true); }
  SECTION("3D, cubic spline, no cleaning") { expect_scalar_bits<3>(KernelType::CubicSpline, false); }
}
