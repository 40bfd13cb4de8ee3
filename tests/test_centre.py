#!/usr/bin/python3
"""The Orszag-Tang centre diagnostic (examples/common/centre.py) on fields whose answer is known:
an elliptical Gaussian hot spot, P = 0.1 + 0.4 exp(-(u/a)^2 - (v/b)^2) with its major axis at
135 degrees, sampled on particles (a jittered 256^2 lattice) and on a 512^2 mesh. Its half-peak
region (P >= 0.25) is the ellipse (u/a)^2 + (v/b)^2 <= ln(8/3), of aspect a/b and full major
axis 2a sqrt(ln(8/3)); a round spot must read as round. Exit status 0 when every check holds."""

import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples", "common"))
import centre  # noqa: E402

A, B, ANGLE = 0.06, 0.025, 135.0


def spot(x, y, a, b):
    c, s = math.cos(math.radians(ANGLE)), math.sin(math.radians(ANGLE))
    u = (x - 0.5) * c + (y - 0.5) * s
    v = -(x - 0.5) * s + (y - 0.5) * c
    return 0.1 + 0.4 * np.exp(-(u / a) ** 2 - (v / b) ** 2)


def particles(n, a, b, seed=3, extra=0):
    """The spot on a jittered n^2 lattice, with `extra` more particles inside one spacing of the
    centre."""
    g = (np.arange(n) + 0.5) / n
    x, y = np.meshgrid(g, g, indexing="xy")
    rng = np.random.default_rng(seed)
    pos = np.stack([x.ravel(), y.ravel()], axis=1) + rng.uniform(-0.2, 0.2, (n * n, 2)) / n
    if extra:
        pos = np.vstack([pos, 0.5 + rng.uniform(-0.7, 0.7, (extra, 2)) / n])
    snap = {"BoxSize": np.array([1.0, 1.0, 1.0]), "Coordinates": np.c_[pos, np.zeros(len(pos))],
            "Pressure": spot(pos[:, 0], pos[:, 1], a, b)}
    return centre.particle_centre(snap)[0]


def mesh(n, a, b):
    g = (np.arange(n) + 0.5) / n
    x, y = np.meshgrid(g, g, indexing="xy")
    return centre.mesh_centre({"x": g, "y": g, "P": spot(x, y, a, b)})[0]


def main():
    failures = []

    def check(name, value, lo, hi):
        ok = lo <= value <= hi
        print(f"{'ok  ' if ok else 'FAIL'} {name} = {value:.4f} (allowed [{lo:.4f}, {hi:.4f}])")
        if not ok:
            failures.append(name)

    major = 2 * A * math.sqrt(math.log(8 / 3))
    # Sampling by the nearest particle moves the region's edge by up to half a spacing: the
    # minor semi-axis is 6.3 spacings at 256^2, hence the 10 % on the aspect; the mesh at 512^2
    # (12.6 cells) is held to 4 %.
    for label, c, tol in (("particles 256^2", particles(256, A, B), 0.10), ("mesh 512^2", mesh(512, A, B), 0.04)):
        check(f"{label}: peak", c["peak"], 0.49, 0.5)
        check(f"{label}: aspect", c["aspect"], (1 - tol) * A / B, (1 + tol) * A / B)
        check(f"{label}: major axis", c["major"], (1 - tol) * major, (1 + tol) * major)
        check(f"{label}: |angle - 135| mod 180", abs((c["angle"] - ANGLE + 90) % 180 - 90), 0, 3)
        check(f"{label}: closed region", float(c["open"]), 0, 0)
    r = particles(256, 0.03, 0.03)
    check("round spot, particles 256^2: aspect", r["aspect"], 1.0, 1.1)
    # The centre is a corner of the lattice: 12 points lie within 2 spacings of it and the four
    # at 2.12 spacings can be moved inside by the +-0.2 jitter, so 12 to 16 points, 0.95 to 1.27
    # of the 4 pi a uniform distribution puts there.
    check("jittered lattice, particles 256^2: crowding", r["crowding"], 12 / (4 * math.pi), 16 / (4 * math.pi))
    check("lattice with 20 points added at the centre: crowding - jittered lattice's",
          particles(256, 0.03, 0.03, extra=20)["crowding"] - r["crowding"], 20 / (4 * math.pi) - 1e-12, 20 / (4 * math.pi) + 1e-12)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
