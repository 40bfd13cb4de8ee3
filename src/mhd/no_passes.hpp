#pragma once
// The scheme-pass hooks of a scheme that adds no pass of its own (none, direct): one place,
// inherited, so a scheme with passes (cg, vp, ep) hides them with its own.
#include <vector>

#include "hydro/config.hpp"
#include "tasks/task_types.hpp"

namespace vpmhd::mhd {

struct NoPasses {
  // Whether the flux pass may solve this scheme's faces in batches (hydro/face_batch.hpp),
  // which hard-code FieldFaces' face hooks.
  static constexpr bool batched_faces = false;
  static std::vector<const tasks::Pass*> passes(const PhysicsConfig&) { return {}; }
  // How many leading potentials a planar 2D flow (no v_z, B_z or shear) keeps at zero: their
  // gradients are not summed there (vp: A_x and A_y, which only carry B_z).
  template <int Dim>
  static constexpr int planar_zero_extras() {
    return 0;
  }
  // The reach of a pass's pair loops, over max(h_i, h_j): no pair beyond it adds to the pass.
  static double pass_reach(const tasks::Pass&, const PhysicsConfig&) { return 1.0; }
  template <int Dim, class P>
  static void pass_self(P&, const tasks::Pass&, int) {}
  template <int Dim, class P>
  static void pass_pair(P&, const tasks::Pass&, int, int, const double*, double, bool, bool) {}
  template <int Dim, class P>
  static void pass_ghost(P&, const tasks::Pass&, int) {}
};

}  // namespace vpmhd::mhd
