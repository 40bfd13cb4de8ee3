#pragma once
// The bodies of a step's cell tasks: what each shape does, and for self, pair and ghost tasks
// which pass it belongs to — the meshless passes of src/hydro/passes.hpp or one of the scheme's.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/compensated.hpp"
#include "geometry/cells.hpp"
#include "hydro/passes.hpp"
#include "tasks/graph.hpp"
#include "time/integrator.hpp"
#include "time/timeline.hpp"

namespace vpmhd {

template <int Dim, class S>
struct TaskRunner {
  Particles& p;
  Cells& cs;
  const PhysicsConfig& cfg;
  double dt_max;

  void execute(Passes<Dim, S>& P, const tasks::Task& t) {
    using tasks::Shape;
    if constexpr (pair_counts::on)
      pair_counts::enter(t.type.pass ? t.type.pass->id : -1, t.type.pass ? t.type.pass->name : "");
    switch (t.type.shape) {
      case Shape::drift: drift(P, t.ci); break;
      case Shape::self: self(P, *t.type.pass, t.ci); break;
      case Shape::pair: pair(P, *t.type.pass, cs.pairs[t.pair]); break;
      case Shape::ghost: ghost(P, *t.type.pass, t.ci); break;
      case Shape::end_flux:
        P.for_particles(t.ci, [&](int i) {
          fold_flux_sums(i);
          S::template end_flux<Dim>(p, cfg, i, P.dt_own(i), &p.dcons[i * p.n_cons]);
          S::template end_flux<Dim>(p, cfg, i, 1.0, &p.rate[i * p.n_cons]);
        });
        if (cfg.shear.on) shear_sources(P, t.ci);
        break;
      case Shape::kick: {
        Integrator<Dim, S> I{p, cfg};
        // The step's length, for the next exchange weights (Passes::exchange_window); at start-up
        // the window of the start-up exchanges.
        P.for_particles(t.ci, [&](int i) {
          I.kick(i, P.initial);
          p.dt_prev[i] = P.dt_own(i);
        });
        break;
      }
      case Shape::timestep: timestep(P, t.ci); break;
      case Shape::send:  // the step exchange runs these (src/parallel/step_exchange.hpp)
      case Shape::recv:
      case Shape::count: break;
    }
  }

 private:
  // The flux pass's sums of particle i are complete once its cell's flux tasks are done.
  void fold_flux_sums(std::size_t i) {
    const std::size_t nc = static_cast<std::size_t>(p.n_cons);
    fold_sums(p.dcons, p.dcons_c, i * nc, nc);
    fold_sums(p.rate, p.rate_c, i * nc, nc);
    fold_sums(p.divB, p.divB_c, i, 1);
    fold_sums(p.divB_own, p.divB_own_c, i, 1);
    fold_sums(p.gradpsi, p.gradpsi_c, i * 3, 3);
  }

  // The shearing box's Coriolis and tidal terms enter the exchange and the rate as the fluxes do.
  void shear_sources(Passes<Dim, S>& P, int c) {
    P.for_particles(c, [&](int i) {
      shear_source(cfg.shear, p, i, P.dt_own(i), &p.dcons[i * p.n_cons]);
      shear_source(cfg.shear, p, i, 1.0, &p.rate[i * p.n_cons]);
    });
  }

  // A scheme pass's pairs, one by one, or a row at a time where the scheme takes rows.
  struct SchemePairs {
    Passes<Dim, S>& P;
    const tasks::Pass& pass;
    void operator()(int i, int j, const double* dx, double r2, bool ui, bool uj) const {
      S::template pass_pair<Dim>(P, pass, i, j, dx, r2, ui, uj);
    }
    void row(const PairRow& r) const requires requires { S::template pass_row<Dim>(P, pass, r); }
    { S::template pass_row<Dim>(P, pass, r); }
  };

  void self(Passes<Dim, S>& P, const tasks::Pass& pass, int c) {
    switch (pass.id) {
      case tasks::pass::density.id: P.density_self(c); break;
      case tasks::pass::gradient.id: P.gradient_self(c); break;
      case tasks::pass::flux.id: P.flux_self(c); break;
      default:
        PairDriver{p, cs, S::pass_reach(pass, cfg)}.template self_task<Dim>(
            c, ActiveMask{p}, SchemePairs{P, pass}, [&](int i) { S::template pass_self<Dim>(P, pass, i); });
    }
  }
  void pair(Passes<Dim, S>& P, const tasks::Pass& pass, const CellPair& pr) {
    switch (pass.id) {
      case tasks::pass::density.id: P.density_pair(pr); break;
      case tasks::pass::gradient.id: P.gradient_pair(pr); break;
      case tasks::pass::flux.id: P.flux_pair(pr); break;
      default:
        PairDriver{p, cs, S::pass_reach(pass, cfg)}.template pair_task<Dim>(pr, ActiveMask{p}, SchemePairs{P, pass});
    }
  }
  void ghost(Passes<Dim, S>& P, const tasks::Pass& pass, int c) {
    switch (pass.id) {
      case tasks::pass::density.id: density_ghost(P, c); break;
      case tasks::pass::gradient.id: gradient_ghost(P, c); break;
      default: P.for_particles(c, [&](int i) { S::template pass_ghost<Dim>(P, pass, i); });
    }
  }

  // Pending first half kicks, the drift to now (KDK, Eq. 23-24), the reset of the density sums
  // of the active particles and the predicted state of the inactive ones that neighbours will see.
  void drift(Passes<Dim, S>& P, int c) {
    Integrator<Dim, S> I{p, cfg};
    const Cell& C = cs.cells[c];
    for (int i = C.first; i < C.first + C.count; ++i) {
      I.drift(i, P.ti_now, P.tick);
      if (p.active(i)) {
        if (!P.initial) predict_h(P, i);
        clear_sums(p.omega, p.omega_c, i, 1);
        clear_sums(p.domega_dh, p.domega_dh_c, i, 1);
      } else {
        predicted_primitives(P, I, i, p.volume[i]);
      }
    }
    refresh_cell_bounds(cs, c, p, Dim);
  }

  // The primitives of the predicted state of Eq. 26 now, with volume V (at start-up the initial
  // state).
  void predicted_primitives(Passes<Dim, S>& P, Integrator<Dim, S>& I, int i, double V) {
    const double dt = P.initial ? 0.0 : P.dt_own(i);
    double up[N_CONS_MAX];
    I.predicted(i, dt, up);
    I.set_primitives(i, up, V, dt);
  }

  // The starting guess of the h iteration: h follows the volume of a fluid element,
  // d ln h / dt = (div v) / Dim, with the velocity divergence of the last evaluation over the time
  // since (the drift of h of SWIFT and GIZMO). The iteration converges to the same tolerance from
  // any guess; from this one, about half the particles need no walk beyond the density pass.
  void predict_h(Passes<Dim, S>& P, int i) {
    p.h[i] = std::min(p.h[i] * std::exp(velocity_divergence<Dim>(p, i) * P.dt_own(i) / Dim), P.hcap);
  }

  // Finish h and the volumes, build the predicted primitives of Eq. 26 and reset the gradient sums.
  void density_ghost(Passes<Dim, S>& P, int c) {
    Integrator<Dim, S> I{p, cfg};
    const int ng = p.n_grad;
    P.for_particles(c, [&](int i) {
      P.converge_h(i);
      const double V = 1.0 / p.omega[i];
      p.volume[i] = V;
      predicted_primitives(P, I, i, V);
      clear_sums(p.T, p.T_c, i * 9, 9);
      clear_sums(p.grad, p.grad_c, i * ng * 3, ng * 3);
      p.rmax[i] = 0;
      const int np = p.n_prim;
      for (int f = 0; f < np; ++f) p.gmin[i * np + f] = p.gmax[i * np + f] = p.prim[i * np + f];
    });
    refresh_cell_hmax(c);
  }

  // Only hmax: the bounding boxes are read concurrently by neighbouring ghosts.
  double refresh_cell_hmax(int ci) {
    Cell& cl = cs.cells[ci];
    double h = 0;
    if (cl.leaf())
      for (int k = cl.first; k < cl.first + cl.count; ++k) h = std::max(h, p.h[k]);
    else
      for (int o = 0; o < cl.n_children; ++o) h = std::max(h, refresh_cell_hmax(cl.child_first + o));
    cs.cells[ci].hmax = h;
    return h;
  }

  void gradient_ghost(Passes<Dim, S>& P, int c) {
    const int nc = p.n_cons;
    P.for_particles(c, [&](int i) {
      P.finish_gradients(i);
      S::template gradient_ghost<Dim>(p, cfg, i);
      clear_sums(p.dcons, p.dcons_c, i * nc, nc);
      clear_sums(p.rate, p.rate_c, i * nc, nc);
      p.vsig[i] = 0;
      clear_sums(p.divB, p.divB_c, i, 1);
      clear_sums(p.divB_own, p.divB_own_c, i, 1);
      clear_sums(p.gradpsi, p.gradpsi_c, i * 3, 3);
    });
  }

  // CFL from the pairwise signal speed (Hopkins 2015, Eq. 31), on the particle's own size, and
  // the Dedner cleaning speed of the paper's Sec. 3.1, c_h,i = v_sig,i^max / 2 (read only by the
  // field schemes).
  void timestep(Passes<Dim, S>& P, int c) {
    P.for_particles(c, [&](int i) {
      const double vs = p.vsig[i];
      p.ch[i] = cfg.ch_factor * vs;
      const double L = dim_root<Dim>(p.volume[i]);
      p.dt_want[i] = vs > 0 ? std::min(2.0 * cfg.cfl * L / vs, dt_max) : dt_max;
      // Explicit diffusion of A_z by a uniform eta is stable for dt below about L^2 / (4 eta): the
      // Courant factor's share of it, never above that.
      if (cfg.resistivity > 0)
        p.dt_want[i] = std::min(p.dt_want[i], std::min(0.5 * cfg.cfl, 0.25) * L * L / cfg.resistivity);
    });
  }
};

}  // namespace vpmhd
