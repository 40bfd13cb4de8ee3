# Brio-Wu shock tube, the paper's Sec. 4.1: periodic 1D variant on (0,4), 896 particles, gamma 2.
Scene:
  name: brio_wu_1d
  resolution: 224
Hydro:
  scheme: mfm
  gamma: 2.0
MHD:
  scheme: direct        # direct, cg, vp, ep
TimeIntegration:
  time_end: 0.2
Snapshots:
  directory: output/brio_wu_1d
