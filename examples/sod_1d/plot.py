#!/usr/bin/python3
"""sod_1d: density, velocity, pressure and internal energy of the last snapshot against the
exact solution (two non-interacting Riemann problems in the periodic box [0, 2]).

    /usr/bin/python3 examples/sod_1d/plot.py OUTPUT_DIR [--out PNG] [--basename snapshot]

Prints `L1_rho = ...`: the mean over particles with 0.5 <= x <= 1.5 of |rho - rho_exact|.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import exact_riemann  # noqa: E402
import vpmhd_snap  # noqa: E402


def gamma_of(snap, default=exact_riemann.SOD_GAMMA):
    for key in ("Hydro:gamma", "Scene:gamma", "EoS:gamma", "Hydro:adiabatic_index"):
        if key in snap["params"]:
            try:
                return float(snap["params"][key])
            except ValueError:
                pass
    return default


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("output_dir")
    ap.add_argument("--out", help="PNG to write (default OUTPUT_DIR/sod_1d.png)")
    ap.add_argument("--basename", default="snapshot", help="snapshot base name")
    args = ap.parse_args(argv)

    files = vpmhd_snap.snapshots(args.output_dir, args.basename)
    if not files:
        print(f"{args.output_dir}: no {args.basename}_NNNN.hdf5 snapshots", file=sys.stderr)
        return 1
    s = vpmhd_snap.load(files[-1])
    t = s["Time"]
    box = float(s["BoxSize"][0])
    gamma = gamma_of(s)

    x = s["Coordinates"][:, 0]
    rho = s["Density"]
    vx = s["Velocities"][:, 0]
    u = s["InternalEnergy"] if "InternalEnergy" in s else None
    P = s["Pressure"] if "Pressure" in s else (gamma - 1.0) * rho * u
    if u is None:
        u = P / ((gamma - 1.0) * rho)

    # Exact solution at the particles (for L1) and on a fine grid (for the lines).
    rho_p, _, _ = exact_riemann.sod_periodic(x, t, gamma=gamma, box=box)
    sel = (x >= 0.25 * box) & (x <= 0.75 * box)  # [0.5, 1.5] for the default box
    l1 = float(np.mean(np.abs(rho[sel] - rho_p[sel]))) if np.any(sel) else float("nan")
    print(f"L1_rho = {l1:.6e}")
    print(f"t = {t:g}  N = {len(x)}  snapshot = {files[-1]}")

    xe = np.linspace(0.0, box, 4001)
    re_, ve, pe = exact_riemann.sod_periodic(xe, t, gamma=gamma, box=box)
    ue = pe / ((gamma - 1.0) * re_)

    order = np.argsort(x)
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    panels = [(rho, re_, r"$\rho$"), (vx, ve, r"$v_x$"), (P, pe, r"$P$"), (u, ue, r"$u$")]
    for ax, (val, exact, label) in zip(axes.flat, panels):
        ax.plot(xe, exact, "k-", lw=1.0, label="exact")
        ax.plot(x[order], val[order], ".", ms=2.5, color="tab:red", label="vpmhd")
        ax.set_ylabel(label)
        ax.axvspan(0.25 * box, 0.75 * box, color="0.9", zorder=-1)
    for ax in axes[1]:
        ax.set_xlabel("x")
    axes[0, 0].legend(loc="best", fontsize=8)
    scheme = " ".join(s["params"].get(k, "") for k in ("Hydro:scheme", "MHD:scheme")).strip()
    fig.suptitle(f"sod_1d  t = {t:.4g}  N = {len(x)}  {scheme}   "
                 f"L1(rho) on [{0.25 * box:g}, {0.75 * box:g}] = {l1:.3e}")
    fig.tight_layout()
    out = args.out or os.path.join(args.output_dir, "sod_1d.png")
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
