# Gardiner & Stone (2005) field loop advected with v = (2,1) across [-1,1]x[-0.5,0.5] to t = 2.
Scene:
  name: field_loop_2d
  resolution: 64        # 128 x 64 particles
MHD:
  scheme: vp
TimeIntegration:
  time_end: 2.0
Snapshots:
  directory: output/field_loop_2d
  times: [0.5, 1.0, 2.0]
