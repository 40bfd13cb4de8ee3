# Gardiner & Stone (2005) MHD blast; Scene.B0: 10 for the low-beta variant.
Scene:
  name: mhd_blast_2d
  resolution: 128
  B0: 1.0
MHD:
  scheme: vp
TimeIntegration:
  time_end: 0.2
  global_step: false
Snapshots:
  directory: output/mhd_blast_2d
  times: [0.1, 0.2]
