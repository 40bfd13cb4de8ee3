#!/usr/bin/python3
"""gresho_2d: the Gresho-Chan vortex (a stationary solution) in the last snapshot.

    /usr/bin/python3 examples/gresho_2d/plot.py OUTPUT_DIR [--out PNG] [--basename snapshot]

Unit box, vortex centred at the box centre (0.5, 0.5), rho = 1,
  v_phi = 5r (r < 0.2), 2 - 5r (0.2 <= r < 0.4), 0 (r >= 0.4),
  P = 5 + 12.5 r^2, 9 + 12.5 r^2 - 20 r + 4 ln(5r), 3 + 4 ln 2 on the same ranges.
Prints `L1_vphi = ...` (mean |v_phi - exact| over particles with r < 0.5) and
`dL/L0 = ...` (relative change of the total angular momentum about the centre since the
first snapshot). Saves OUTPUT_DIR/gresho_2d.png unless --out is given.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.tri import Triangulation  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import vpmhd_snap  # noqa: E402


def vphi_exact(r):
    r = np.asarray(r, dtype=float)
    return np.where(r < 0.2, 5.0 * r, np.where(r < 0.4, 2.0 - 5.0 * r, 0.0))


def pressure_exact(r):
    r = np.asarray(r, dtype=float)
    rs = np.maximum(r, 1e-300)  # log(5r) only used for 0.2 <= r < 0.4
    return np.where(r < 0.2, 5.0 + 12.5 * r**2,
                    np.where(r < 0.4, 9.0 + 12.5 * r**2 - 20.0 * r + 4.0 * np.log(5.0 * rs),
                             3.0 + 4.0 * np.log(2.0)))


def polar(snap):
    """r, v_phi, and the z angular momentum per particle about the box centre."""
    c = 0.5 * np.asarray(snap["BoxSize"][:2], dtype=float)
    pos = snap["Coordinates"]
    vel = snap["Velocities"]
    dx, dy = pos[:, 0] - c[0], pos[:, 1] - c[1]
    r = np.hypot(dx, dy)
    lz = dx * vel[:, 1] - dy * vel[:, 0]
    vphi = np.divide(lz, r, out=np.zeros_like(r), where=r > 0)
    return r, vphi, lz


def angular_momentum(snap):
    _, _, lz = polar(snap)
    return float(np.sum(snap["Masses"] * lz))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("output_dir")
    ap.add_argument("--out", help="PNG to write (default OUTPUT_DIR/gresho_2d.png)")
    ap.add_argument("--basename", default="snapshot", help="snapshot base name")
    args = ap.parse_args(argv)

    files = vpmhd_snap.snapshots(args.output_dir, args.basename)
    if not files:
        print(f"{args.output_dir}: no {args.basename}_NNNN.hdf5 snapshots", file=sys.stderr)
        return 1

    need = ["Coordinates", "Velocities", "Masses"]
    times, moms = [], []
    for f in files:
        s = vpmhd_snap.load(f, fields=need)
        times.append(s["Time"])
        moms.append(angular_momentum(s))
    L0, L1 = moms[0], moms[-1]
    dL = (L1 - L0) / L0 if L0 != 0 else float("nan")

    s = vpmhd_snap.load(files[-1])
    t = s["Time"]
    r, vphi, _ = polar(s)
    inner = r < 0.5
    l1 = float(np.mean(np.abs(vphi[inner] - vphi_exact(r[inner]))))
    print(f"L1_vphi = {l1:.6e}")
    print(f"dL/L0 = {dL:.6e}")
    print(f"t = {t:g}  N = {len(r)}  snapshot = {files[-1]}")

    fig, axes = plt.subplots(2, 2, figsize=(11, 9))
    rr = np.linspace(0.0, 0.75, 1501)

    ax = axes[0, 0]
    ax.plot(r, vphi, ".", ms=1.0, color="tab:red", alpha=0.5, label="vpmhd")
    ax.plot(rr, vphi_exact(rr), "k-", lw=1.0, label="exact")
    ax.set_xlim(0, 0.75)
    ax.set_xlabel("r")
    ax.set_ylabel(r"$v_\phi$")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(rf"$L_1(v_\phi)$ (r < 0.5) = {l1:.3e}")

    ax = axes[0, 1]
    if "Pressure" in s:
        ax.plot(r, s["Pressure"], ".", ms=1.0, color="tab:blue", alpha=0.5, label="vpmhd")
        ax.plot(rr, pressure_exact(rr), "k-", lw=1.0, label="exact")
        ax.set_xlim(0, 0.75)
        ax.set_xlabel("r")
        ax.set_ylabel("P")
        ax.legend(loc="lower right", fontsize=8)
    else:
        ax.set_axis_off()

    ax = axes[1, 0]
    pos = s["Coordinates"]
    speed = np.linalg.norm(s["Velocities"][:, :2], axis=1)
    vmax = max(1.0, float(np.max(speed))) if len(speed) else 1.0
    try:
        tri = Triangulation(pos[:, 0], pos[:, 1])
        im = ax.tripcolor(tri, speed, shading="gouraud", cmap="viridis", vmin=0, vmax=vmax)
    except (ValueError, RuntimeError):
        im = ax.scatter(pos[:, 0], pos[:, 1], c=speed, s=2, cmap="viridis", vmin=0, vmax=vmax)
    box = s["BoxSize"]
    ax.set_xlim(0, box[0])
    ax.set_ylim(0, box[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title(r"$|v|$")
    fig.colorbar(im, ax=ax, shrink=0.85)

    ax = axes[1, 1]
    rel = (np.array(moms) - L0) / L0 if L0 != 0 else np.zeros(len(moms))
    ax.plot(times, rel, "o-", ms=3)
    ax.set_xlabel("t")
    ax.set_ylabel(r"$(L_z - L_{z,0}) / L_{z,0}$")
    ax.set_title(f"angular momentum: dL/L0 = {dL:.3e}")
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))

    scheme = " ".join(s["params"].get(k, "") for k in ("Hydro:scheme", "MHD:scheme")).strip()
    fig.suptitle(f"gresho_2d  t = {t:.4g}  N = {len(r)}  {scheme}")
    fig.tight_layout()
    out = args.out or os.path.join(args.output_dir, "gresho_2d.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
