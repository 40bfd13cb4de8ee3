# Resistive Orszag-Tang: vp with a uniform resistivity on A_z, a problem the mesh reference solves
# with the same eta, so that the centre at t = 1 has a converged answer for both codes to meet
# (docs/vp.md, "The resistive Orszag-Tang centre").
Scene:
  name: orszag_tang_2d
  resolution: 128
MHD:
  scheme: vp
  resistivity: 1.0e-3
TimeIntegration:
  time_end: 1.0
Snapshots:
  directory: output/orszag_tang_2d_resistive
  times: [0.5, 1.0]
