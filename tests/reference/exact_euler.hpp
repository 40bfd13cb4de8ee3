#pragma once
// Exact solution of the Euler Riemann problem, for the tests that compare against it.
#include <algorithm>
#include <cmath>

namespace vpmhd::reference {

// Exact solution of the hydro Riemann problem (Toro ch. 4: eqs. 4.6-4.7 pressure functions,
// Newton iteration 4.44 from the PVRS guess 4.47, sampling Sec. 4.5). No vacuum.
struct ExactRiemann {
  double rl, ul, pl, rr, ur, pr, g;
  double cl, cr, ps, us;

  ExactRiemann(double rl_, double ul_, double pl_, double rr_, double ur_, double pr_, double g_)
      : rl(rl_), ul(ul_), pl(pl_), rr(rr_), ur(ur_), pr(pr_), g(g_) {
    cl = std::sqrt(g * pl / rl);
    cr = std::sqrt(g * pr / rr);
    double p = std::max(1e-8, 0.5 * (pl + pr) - 0.125 * (ur - ul) * (rl + rr) * (cl + cr));
    for (int it = 0; it < 100; ++it) {
      double fl, dl, fr, dr;
      pfun(p, rl, pl, cl, fl, dl);
      pfun(p, rr, pr, cr, fr, dr);
      const double pn = std::max(1e-12, p - (fl + fr + ur - ul) / (dl + dr));
      const bool done = std::fabs(pn - p) < 1e-15 * (pn + p);
      p = pn;
      if (done) break;
    }
    double fl, dl, fr, dr;
    pfun(p, rl, pl, cl, fl, dl);
    pfun(p, rr, pr, cr, fr, dr);
    ps = p;
    us = 0.5 * (ul + ur) + 0.5 * (fr - fl);
  }
  void pfun(double p, double rk, double pk, double ck, double& f, double& d) const {
    if (p > pk) {  // shock
      const double A = 2.0 / ((g + 1) * rk), B = (g - 1) / (g + 1) * pk;
      const double q = std::sqrt(A / (p + B));
      f = (p - pk) * q;
      d = q * (1.0 - 0.5 * (p - pk) / (B + p));
    } else {  // rarefaction
      f = 2.0 * ck / (g - 1) * (std::pow(p / pk, (g - 1) / (2 * g)) - 1.0);
      d = 1.0 / (rk * ck) * std::pow(p / pk, -(g + 1) / (2 * g));
    }
  }
  // Density at similarity coordinate s = x/t.
  double rho(double s) const {
    const double gm = (g - 1) / (g + 1);
    if (s <= us) {
      if (ps > pl) {
        const double sl = ul - cl * std::sqrt((g + 1) / (2 * g) * ps / pl + (g - 1) / (2 * g));
        return s <= sl ? rl : rl * (ps / pl + gm) / (gm * ps / pl + 1);
      }
      const double shl = ul - cl, csl = cl * std::pow(ps / pl, (g - 1) / (2 * g));
      const double stl = us - csl;
      if (s <= shl) return rl;
      if (s >= stl) return rl * std::pow(ps / pl, 1 / g);
      return rl * std::pow(2 / (g + 1) + gm / cl * (ul - s), 2 / (g - 1));
    }
    if (ps > pr) {
      const double sr = ur + cr * std::sqrt((g + 1) / (2 * g) * ps / pr + (g - 1) / (2 * g));
      return s >= sr ? rr : rr * (ps / pr + gm) / (gm * ps / pr + 1);
    }
    const double shr = ur + cr, csr = cr * std::pow(ps / pr, (g - 1) / (2 * g));
    const double str = us + csr;
    if (s >= shr) return rr;
    if (s <= str) return rr * std::pow(ps / pr, 1 / g);
    return rr * std::pow(2 / (g + 1) - gm / cr * (ur - s), 2 / (g - 1));
  }
};


}  // namespace vpmhd::reference
