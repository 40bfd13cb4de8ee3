# Gresho-Chan vortex: a stationary, pressure-supported vortex in the unit periodic box.
Scene:
  name: gresho_2d
  resolution: 64         # particles per side
Hydro:
  scheme: mfm
  gamma: 1.6666666666666667
TimeIntegration:
  time_end: 1.0
Snapshots:
  directory: output/gresho_2d
  times: [0.5, 1.0]
