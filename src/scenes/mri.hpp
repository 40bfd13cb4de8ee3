#pragma once
// The shearing-box scenes mri_2d and mri_2d_netflux (scenes/mri.cpp).
#include "scenes/scenes.hpp"

namespace vpmhd {

// The field of the paper's MRI set-up, sqrt(15) / (8 pi m): the mode m fastest in ideal MRI.
double mri_b0(int m);

// The growth rate of the fastest ideal-MRI channel mode of vertical wavenumber k in a uniform
// vertical field B0 (incompressible linear theory; q Omega / 2 at the fastest k).
double mri_growth_rate(const ShearingBox& sb, double k, double B0);

// The shearing box a scene asks for (off for every scene but mri_2d*); the generator sets its
// radial side from the box, a restart from the checkpoint's box.
ShearingBox scene_shearing_box(const config::Params& prm);

InitialConditions mri_2d(const config::Params& prm, bool netflux);

}  // namespace vpmhd
