"""The Orszag-Tang centre: how high the pressure peaks at (0.5, 0.5) and what shape the hot
region has, measured the same way for particles and for a mesh solution.

A mesh code's centre at t = 1 is a sheet along the diagonal current sheet; a point-like spike
has the same peak but an aspect ratio near 1 and a size of a few particle spacings
(docs/accuracy.md, "The Orszag-Tang centre"). Both kinds of data are sampled on one grid over
the window [0.35, 0.65]^2 (particles: the nearest particle's value; mesh: the cell's), so the
region is found identically for both:

  peak      the largest P within r < R_PEAK of the centre (particles' or cells' own values)
  region    the connected set of grid points with P >= peak / 2 holding the peak's position
  aspect    sqrt(l1 / l2) of the region's second moments (l1 >= l2), 1 for a disc
  major, minor   4 sqrt(l1), 4 sqrt(l2): the full axes of the ellipse of the same moments
  angle     the direction of the major axis, degrees from +x
  open      the region reaches the window's edge (then its size is a lower bound)
  crowding  (particles only) the particles within R_CROWD = 2 spacings of the centre over the
            4 pi a uniform distribution puts there: particle paths converging on the X-point
            raise it; in MFV, where mass leaves through the faces, the crowded particles' volumes
            and with them the time step collapse (docs/vp.md, "vp-MFV's step at the centre")

    from centre import particle_centre, mesh_centre
    particle_centre(snap) -> dict;  mesh_centre(ref) -> dict (ref: dict of numpy arrays x, y, P)
"""

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

CENTRE = (0.5, 0.5)
R_PEAK = 0.02
WINDOW = (0.35, 0.65)
GRID = 301  # window samples per side: 0.001 apart, a quarter of a 1024^2 spacing
R_CROWD = 2.0  # spacings


def window_grid(n=GRID):
    s = np.linspace(WINDOW[0], WINDOW[1], n)
    gx, gy = np.meshgrid(s, s, indexing="xy")
    return s, gx, gy


def shape_of(grid_P, s, peak, peak_xy):
    """The half-peak region around peak_xy on the sampled window grid (rows = y)."""
    mask = grid_P >= 0.5 * peak
    labels, _ = ndimage.label(mask)
    ds = s[1] - s[0]
    iy = int(np.clip(round((peak_xy[1] - s[0]) / ds), 0, len(s) - 1))
    ix = int(np.clip(round((peak_xy[0] - s[0]) / ds), 0, len(s) - 1))
    lab = labels[iy, ix]
    if lab == 0:  # the peak's own sample lies just outside: take the nearest region pixel
        ys, xs = np.nonzero(labels)
        k = int(np.argmin((ys - iy) ** 2 + (xs - ix) ** 2))
        lab = labels[ys[k], xs[k]]
    ys, xs = np.nonzero(labels == lab)
    pts = np.stack([s[xs], s[ys]], axis=1)
    cov = np.cov(pts.T) if len(pts) > 2 else np.eye(2) * ds * ds / 12
    evals, evecs = np.linalg.eigh(cov)
    l2, l1 = max(float(evals[0]), ds * ds / 12), max(float(evals[1]), ds * ds / 12)
    v = evecs[:, 1]
    edge = bool(np.any(xs == 0) or np.any(ys == 0) or np.any(xs == len(s) - 1)
                or np.any(ys == len(s) - 1))
    return {"peak": float(peak), "aspect": float(np.sqrt(l1 / l2)),
            "major": float(4 * np.sqrt(l1)), "minor": float(4 * np.sqrt(l2)),
            "angle": float(np.degrees(np.arctan2(v[1], v[0]))), "area": float(len(pts) * ds * ds),
            "open": edge}


def _offsets(px, py, box):
    d = np.stack([px - CENTRE[0], py - CENTRE[1]], axis=1)
    return d - box * np.round(d / box)


def particle_centre(snap, n=GRID):
    """The centre of a 2D snapshot (a vpmhd_snap.load dict). Also gives the window grid."""
    box = np.asarray(snap["BoxSize"], dtype=float)[:2]
    pos = snap["Coordinates"][:, :2] % box
    P = snap["Pressure"] if "Pressure" in snap else None
    if P is None:
        gamma = float(snap["params"].get("Hydro:gamma", 5.0 / 3.0))
        P = (gamma - 1.0) * snap["Density"] * snap["InternalEnergy"]
    d = _offsets(pos[:, 0], pos[:, 1], box)
    r = np.hypot(d[:, 0], d[:, 1])
    near = r < R_PEAK
    k = int(np.argmax(np.where(near, P, -np.inf))) if np.any(near) else int(np.argmin(r))
    s, gx, gy = window_grid(n)
    _, idx = cKDTree(pos, boxsize=box).query(np.stack([gx.ravel(), gy.ravel()], axis=1))
    grid = P[idx].reshape(gx.shape)
    out = shape_of(grid, s, P[k], CENTRE + d[k])
    out["spacing"] = float(np.sqrt(box.prod() / len(pos)))
    rc = R_CROWD * out["spacing"]
    out["crowding"] = float(np.count_nonzero(r < rc) / (np.pi * R_CROWD ** 2))
    return out, (s, grid)


def mesh_centre(ref, n=GRID):
    """The centre of a cell-centred mesh solution (1D x, y; P of shape (ny, nx))."""
    x, y, P = np.asarray(ref["x"]), np.asarray(ref["y"]), np.asarray(ref["P"])
    dx, dy = x[1] - x[0], y[1] - y[0]
    box = np.array([dx * len(x), dy * len(y)])
    gx, gy = np.meshgrid(x, y, indexing="xy")
    d = _offsets(gx.ravel(), gy.ravel(), box)
    r = np.hypot(d[:, 0], d[:, 1])
    flat = P.ravel()
    near = r < R_PEAK
    k = int(np.argmax(np.where(near, flat, -np.inf)))
    s, wx, wy = window_grid(n)
    ix = np.clip(np.floor((wx - x[0] + 0.5 * dx) / dx).astype(int), 0, len(x) - 1)
    iy = np.clip(np.floor((wy - y[0] + 0.5 * dy) / dy).astype(int), 0, len(y) - 1)
    grid = P[iy, ix]
    out = shape_of(grid, s, flat[k], CENTRE + d[k])
    out["spacing"] = float(dx)
    return out, (s, grid)


def describe(c):
    return (f"peak {c['peak']:.3f}, aspect {c['aspect']:.2f}, major {c['major']:.4f}, "
            f"minor {c['minor']:.4f} ({c['major'] / c['spacing']:.1f} x "
            f"{c['minor'] / c['spacing']:.1f} spacings), angle {c['angle']:.0f} deg"
            + (", open" if c["open"] else "")
            + (f", crowding {c['crowding']:.2f}" if "crowding" in c else ""))
