# The MRI with a uniform vertical field B0: linear ideal-MRI theory gives the m = 4 channel mode
# the growth rate q Omega / 2 = 0.75. eps_p > 0 seeds that eigenmode (radial velocity amplitude)
# on top of the random velocities, so its growth can be measured from t = 0 (growth.py).
Scene:
  name: mri_2d_netflux
  resolution: 64
  B0: 0.03852527775384374   # sqrt(15) / (8 pi m), m = 4
  perturbation: 0.005
  eps_p: 0.0
ShearingBox:
  gauge: periodic
Hydro:
  scheme: mfm
  slope_limiter_beta: 0.0   # the scene's numerics (docs/shearing_box.md): no per-particle limiter,
Kernel:
  type: wendland_c4         # and Wendland C4, reach the linear rate at 16 particles per wavelength
MHD:
  scheme: vp
TimeIntegration:
  time_end: 10.0
Snapshots:
  directory: output/mri_2d_netflux
  times: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0]
