# The MRI in the axisymmetric shearing box, the paper's Sec. 4.4 (Figures 10-11 from plot.py):
# B = B0 sin(2 pi x) vertical, random |dv| <= 0.005, Omega = 1, q = 3/2, to t = 20.
Scene:
  name: mri_2d
  resolution: 128
  B0: 0.03852527775384374   # sqrt(15) / (8 pi m), m = 4
  perturbation: 0.005       # |dv| bound of the random velocities
  seed: 42
ShearingBox:
  gauge: periodic           # or paper: the paper's A1(x) = -A1(x + L) (its B2 noise)
Hydro:
  scheme: mfm
MHD:
  scheme: vp                # direct, cg, vp
TimeIntegration:
  time_end: 20.0
Snapshots:
  directory: output/mri_2d
  times: [10.0, 16.0, 18.0, 20.0]
