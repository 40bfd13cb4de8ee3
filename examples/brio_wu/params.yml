# Brio-Wu shock tube, the paper's Sec. 4.1: periodic (0,4)x(0,0.25), 896x56 lattice, gamma 2.
Scene:
  name: brio_wu
  resolution: 224
Hydro:
  scheme: mfm
  gamma: 2.0
MHD:
  scheme: direct        # direct, cg, vp, ep
TimeIntegration:
  time_end: 0.2
Snapshots:
  directory: output/brio_wu
