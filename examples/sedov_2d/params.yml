# Sedov-Taylor point blast (E = 1 in the central particles), individual time steps.
Scene:
  name: sedov_2d
  resolution: 128
TimeIntegration:
  time_end: 0.1
  global_step: false
Snapshots:
  directory: output/sedov_2d
  times: [0.05, 0.1]
