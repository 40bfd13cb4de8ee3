# 3D Orszag-Tang vortex (Helzel et al. 2011), the paper's Sec. 4.3, eps_p = 0.2.
Scene:
  name: orszag_tang_3d
  resolution: 64
  eps_p: 0.2
Hydro:
  scheme: mfm
MHD:
  scheme: vp            # direct, cg, vp, ep
TimeIntegration:
  time_end: 4.0
Snapshots:
  directory: output/orszag_tang_3d
  times: [0.5, 1.0, 2.0, 3.0, 4.0]
