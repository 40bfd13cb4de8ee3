# Orszag-Tang vortex, the paper's Sec. 4.2 (maps of Figures 2, 3, 5 from plot.py).
Scene:
  name: orszag_tang_2d
  resolution: 256
Hydro:
  scheme: mfm
MHD:
  scheme: vp            # direct, cg, vp, ep
TimeIntegration:
  time_end: 4.0
Snapshots:
  directory: output/orszag_tang_2d
  times: [0.2, 0.5, 1.0, 1.5, 2.0, 4.0]
