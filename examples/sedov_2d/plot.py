#!/usr/bin/python3
"""sedov_2d: the cylindrical (nu = 2) Sedov-Taylor blast in the last snapshot vs the exact solution.

    /usr/bin/python3 examples/sedov_2d/plot.py OUTPUT_DIR [--out PNG] [--basename snapshot]

Scene: unit periodic box, rho0 = 1, P0 = 1e-5, E = 1 (thermal) put into the particles within
1.5 lattice spacings of the centre (0.5, 0.5), gamma = Hydro:gamma (5/3 by default).
Exact: R(t) = xi0 (E t^2 / rho0)^(1/4) with xi0 = 1.1538 for gamma = 5/3 (examples/common/sedov.py).

Measured shock radius: the particle densities are averaged in 200 annuli of width 0.0025 out
to r = 0.5 (bins with no particle are skipped); R_shock is the centre of the annulus with the
largest mean density, refined by the vertex of a parabola through it and its two neighbours
(clamped to that annulus). Prints `R_shock = `, `R_exact = `, `rel_error = ` (R_shock/R_exact - 1)
and `L1_rho = ` (mean |rho - rho_exact| over particles with r < 1.2 R_exact). The same
estimator applied to the exact density at the particles' radii is printed as the floor of
rel_error that binning and lattice sampling alone give (about -1% at 128^2, t = 0.1).
Saves OUTPUT_DIR/sedov_2d.png (or --out) and sedov_2d.json beside the PNG.
Panels: density (particles as dots, binned mean, exact), TimeBin map (dt = 2^bin ticks),
pressure and radial velocity.
"""

import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import sedov  # noqa: E402
import vpmhd_snap  # noqa: E402

E_BLAST = 1.0
RHO0 = 1.0
P0 = 1e-5
NU = 2
N_BINS = 200
R_MAX = 0.5


def gamma_of(snap, default=5.0 / 3.0):
    for key in ("Hydro:gamma", "Scene:gamma", "EoS:gamma"):
        if key in snap["params"]:
            try:
                return float(snap["params"][key])
            except ValueError:
                pass
    return default


def polar(snap):
    """r and v_r about the box centre (minimum image in the periodic box)."""
    box = np.asarray(snap["BoxSize"][:2], dtype=float)
    c = 0.5 * box
    d = snap["Coordinates"][:, :2] - c
    d -= box * np.round(d / box)
    r = np.hypot(d[:, 0], d[:, 1])
    vr = np.zeros_like(r)
    if "Velocities" in snap:
        v = snap["Velocities"][:, :2]
        np.divide(d[:, 0] * v[:, 0] + d[:, 1] * v[:, 1], r, out=vr, where=r > 0)
    return r, vr


def binned_mean(r, q, n_bins=N_BINS, r_max=R_MAX):
    """Bin centres, mean of q in each annulus (nan where empty), counts."""
    edges = np.linspace(0.0, r_max, n_bins + 1)
    idx = np.digitize(r, edges) - 1
    ok = (idx >= 0) & (idx < n_bins)
    cnt = np.bincount(idx[ok], minlength=n_bins)
    tot = np.bincount(idx[ok], weights=q[ok], minlength=n_bins)
    mean = np.full(n_bins, np.nan)
    mean[cnt > 0] = tot[cnt > 0] / cnt[cnt > 0]
    return 0.5 * (edges[1:] + edges[:-1]), mean, cnt


def peak_radius(centres, mean):
    """Radius of the maximum of the binned profile (parabolic sub-bin refinement)."""
    good = np.isfinite(mean)
    if not np.any(good):
        return float("nan"), -1
    k = int(np.nanargmax(mean))
    R = float(centres[k])
    if 0 < k < len(mean) - 1 and np.all(np.isfinite(mean[k - 1:k + 2])):
        y0, y1, y2 = mean[k - 1], mean[k], mean[k + 1]
        den = y0 - 2.0 * y1 + y2
        if den < 0:
            dr = centres[1] - centres[0]
            R += float(np.clip(0.5 * (y0 - y2) / den, -0.5, 0.5)) * dr
    return R, k


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("output_dir")
    ap.add_argument("--out", help="PNG to write (default OUTPUT_DIR/sedov_2d.png)")
    ap.add_argument("--basename", default="snapshot", help="snapshot base name")
    args = ap.parse_args(argv)

    files = vpmhd_snap.snapshots(args.output_dir, args.basename)
    if not files:
        print(f"{args.output_dir}: no {args.basename}_NNNN.hdf5 snapshots", file=sys.stderr)
        return 1
    s = vpmhd_snap.load(files[-1])
    t = s["Time"]
    gamma = gamma_of(s)
    r, vr = polar(s)
    rho = s["Density"]
    P = s.get("Pressure")
    n = len(r)

    centres, mean, _ = binned_mean(r, rho)
    R_meas, kpk = peak_radius(centres, mean)
    xi0 = sedov.xi0(gamma, NU)
    if t > 0:
        R_ex = sedov.shock_radius(t, E_BLAST, RHO0, gamma, NU)
        rel = R_meas / R_ex - 1.0
        rho_ex, _, _ = sedov.profile(r, t, E_BLAST, RHO0, gamma, NU, P0=P0)
        sel = r < 1.2 * R_ex
        l1 = float(np.mean(np.abs(rho[sel] - rho_ex[sel]))) if np.any(sel) else float("nan")
        # the same estimator on the exact density at the particles' radii: its bias (binning,
        # lattice sampling) is the floor of rel_error
        R_floor = peak_radius(*binned_mean(r, rho_ex)[:2])[0]
        rel_floor = R_floor / R_ex - 1.0
    else:
        R_ex, rel, l1, R_floor, rel_floor = 0.0, float("nan"), float("nan"), float("nan"), float("nan")
    print(f"R_shock = {R_meas:.6f}")
    print(f"R_exact = {R_ex:.6f}")
    print(f"rel_error = {rel:+.4e}")
    print(f"L1_rho = {l1:.4e}")
    print(f"estimator on the exact profile: R = {R_floor:.6f} (rel_error floor {rel_floor:+.4e})")
    print(f"t = {t:g}  N = {n}  gamma = {gamma:.6g}  xi0 = {xi0:.5f}  snapshot = {files[-1]}")

    tb = s.get("TimeBin")
    fig, axes = plt.subplots(2, 2, figsize=(12, 10))
    rr = np.linspace(0.0, R_MAX, 4001)
    ex = sedov.profile(rr, t, E_BLAST, RHO0, gamma, NU, P0=P0) if t > 0 else None
    rmax_plot = min(R_MAX, max(1.5 * R_ex, 0.1)) if t > 0 else R_MAX

    ax = axes[0, 0]
    ax.plot(r, rho, ".", ms=1.0, color="tab:red", alpha=0.4, label="vpmhd particles")
    ax.plot(centres, mean, "-", color="tab:blue", lw=1.0, label=f"annulus mean ({N_BINS} bins)")
    if ex is not None:
        ax.plot(rr, ex[0], "k-", lw=1.0, label="exact")
        ax.axvline(R_ex, color="k", ls=":", lw=0.8)
    ax.axvline(R_meas, color="tab:blue", ls="--", lw=0.8)
    ax.set_xlim(0, rmax_plot)
    ax.set_xlabel("r")
    ax.set_ylabel(r"$\rho$")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"R_shock = {R_meas:.4f}, R_exact = {R_ex:.4f}, rel. error = {rel:+.2%}")

    ax = axes[0, 1]
    pos = s["Coordinates"]
    if tb is not None:
        tb = np.asarray(tb).astype(int)
        lo, hi = int(tb.min()), int(tb.max())
        cmap = plt.get_cmap("viridis", max(hi - lo + 1, 1))
        side = 4.4 * 72.0 / np.sqrt(max(n, 1))  # marker side (points) ~ the lattice spacing
        im = ax.scatter(pos[:, 0], pos[:, 1], c=tb, s=max(0.1, side**2), marker="s",
                        cmap=cmap, vmin=lo - 0.5, vmax=hi + 0.5, linewidths=0)
        cb = fig.colorbar(im, ax=ax, shrink=0.85)
        cb.set_label("TimeBin (dt = 2^bin ticks)")
        if hi > lo:
            cb.set_ticks(np.arange(lo, hi + 1, max(1, (hi - lo) // 10)))
        ax.set_title(f"time bins {lo}..{hi}")
    else:
        ax.text(0.5, 0.5, "no TimeBin dataset", ha="center", va="center", transform=ax.transAxes)
    if t > 0:
        c = 0.5 * s["BoxSize"][:2]
        ax.add_patch(plt.Circle(c, R_ex, fill=False, color="r", lw=0.8, ls=":"))
    ax.set_xlim(0, s["BoxSize"][0])
    ax.set_ylim(0, s["BoxSize"][1])
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")

    ax = axes[1, 0]
    if P is not None:
        ax.plot(r, P, ".", ms=1.0, color="tab:red", alpha=0.4, label="vpmhd")
        if ex is not None:
            ax.plot(rr, ex[2], "k-", lw=1.0, label="exact")
        ax.set_xlim(0, rmax_plot)
        ax.set_xlabel("r")
        ax.set_ylabel("P")
        ax.legend(loc="upper left", fontsize=8)
    else:
        ax.set_axis_off()

    ax = axes[1, 1]
    ax.plot(r, vr, ".", ms=1.0, color="tab:red", alpha=0.4, label="vpmhd")
    if ex is not None:
        ax.plot(rr, ex[1], "k-", lw=1.0, label="exact")
    ax.set_xlim(0, rmax_plot)
    ax.set_xlabel("r")
    ax.set_ylabel(r"$v_r$")
    ax.legend(loc="upper left", fontsize=8)

    scheme = " ".join(s["params"].get(k, "") for k in ("Hydro:scheme", "MHD:scheme")).strip()
    fig.suptitle(f"sedov_2d  t = {t:.4g}  N = {n}  gamma = {gamma:.4g}  {scheme}")
    fig.tight_layout()
    out = args.out or os.path.join(args.output_dir, "sedov_2d.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")

    summary = {
        "snapshot": files[-1], "time": t, "N": n, "gamma": gamma, "nu": NU,
        "E": E_BLAST, "rho0": RHO0, "P0": P0, "xi0": xi0, "alpha": sedov.alpha(gamma, NU),
        "R_shock": R_meas, "R_exact": R_ex, "rel_error": rel, "L1_rho": l1,
        "R_estimator_on_exact": R_floor, "rel_error_floor": rel_floor,
        "peak_bin": kpk, "n_bins": N_BINS, "r_max_bins": R_MAX,
        "rho_peak_binned": float(mean[kpk]) if kpk >= 0 else None,
        "rho_peak_particles": float(np.max(rho)) if n else None,
        "rho_shock_exact": RHO0 * (gamma + 1.0) / (gamma - 1.0),
    }
    if tb is not None:
        vals, cnts = np.unique(tb, return_counts=True)
        summary["time_bins"] = {str(int(v)): int(c) for v, c in zip(vals, cnts)}
    jpath = os.path.join(os.path.dirname(os.path.abspath(out)), "sedov_2d.json")
    with open(jpath, "w") as fh:
        json.dump(summary, fh, indent=2, default=float)
    print(f"wrote {jpath}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
