#!/usr/bin/python3
"""brio_wu / brio_wu_1d: rho, vx, vy, By, Bx, u and P of the last snapshot of each run against
the reference solution (the paper's Figure 1; t = 0.2, gamma = 2, discontinuity at x = 2).

    /usr/bin/python3 examples/brio_wu/plot.py OUTPUT_DIR [OUTPUT_DIR2 ...] [--labels a,b]
        [--reference CSV] [--zoom] [--out PNG]

Several runs are overlaid (e.g. direct-MFM, direct-MFV, vp-MFM, vp-MFV). 1D runs are drawn
particle by particle; 2D/3D runs as the mean over particles in --bins bins in x.

The reference (CSV `x,rho,vx,vy,vz,Bx,By,Bz,P,u` at t = --ref-time) is --reference, else
OUTPUT_DIR/brio_wu_reference.csv, else it is made there by build/vpmhd_reference. Being a
Riemann problem, it is rescaled self-similarly about x = 2 when a snapshot is not at t = 0.2.

Prints, for each run,
    L1_rho[label] = ...   mean over particles with 1.5 <= x <= 2.5 of |rho - rho_ref(x)|
    L1_By[label] = ...    the same for By
    max_dBx[label] = ...  max over all particles of |Bx - 0.75|
and writes them to brio_wu_errors.json next to the PNG.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "common"))
import vpmhd_snap  # noqa: E402

X0 = 2.0            # initial discontinuity
REF_TIME = 0.2      # time of the reference solution
BX = 0.75           # the constant normal field
GAMMA = 2.0
L1_RANGE = (1.5, 2.5)
REF_NAME = "brio_wu_reference.csv"
# Colours in the paper's order: direct-MFM dark, direct-MFV blue, vp-MFM purple, vp-MFV red.
COLOURS = ["0.3", "tab:blue", "tab:purple", "tab:red", "tab:green", "tab:orange",
           "tab:brown", "tab:cyan", "tab:olive", "tab:pink"]
PANELS = [("rho", r"$\rho$"), ("vx", r"$v_x$"), ("vy", r"$v_y$"), ("By", r"$B_y$"),
          ("Bx", r"$B_x$"), ("u", r"$u$"), ("P", r"$P$")]


def run_label(snap, directory):
    """e.g. 'vp-MFM' from the snapshot's parameters (the directory name when there are none)."""
    hydro = snap["params"].get("Hydro:scheme", "")
    mhd = snap["params"].get("MHD:scheme", "")
    if not hydro and not mhd:
        return os.path.basename(os.path.normpath(directory))
    parts = [p for p in (mhd if mhd != "none" else "", hydro.upper()) if p]
    return "-".join(parts)


def unique_labels(labels, dirs):
    out = []
    for lab, d in zip(labels, dirs):
        if labels.count(lab) > 1:
            lab = f"{lab} ({os.path.basename(os.path.normpath(d))})"
        out.append(lab)
    return out


def gamma_of(snap):
    for key in ("Hydro:gamma", "Scene:gamma"):
        try:
            return float(snap["params"][key])
        except (KeyError, ValueError):
            pass
    return GAMMA


def reference_path(args):
    """The reference CSV: --reference, or OUTPUT_DIR/brio_wu_reference.csv (made if missing)."""
    if args.reference:
        if not os.path.isfile(args.reference):
            raise FileNotFoundError(f"--reference {args.reference}: no such file")
        return args.reference
    cand = os.path.join(args.output_dirs[0], REF_NAME)
    if os.path.isfile(cand):
        return cand
    tool = os.path.normpath(os.path.join(HERE, "..", "..", "build", "vpmhd_reference"))
    if not os.access(tool, os.X_OK):
        print(f"warning: no reference ({cand} missing, no {tool})", file=sys.stderr)
        return None
    for target in (cand, os.path.join(tempfile.gettempdir(), REF_NAME)):
        try:
            subprocess.run([tool, "brio_wu", target], check=True, stdout=subprocess.DEVNULL,
                           timeout=120)
            if os.path.isfile(target):
                return target
        except (OSError, subprocess.SubprocessError) as exc:
            print(f"warning: {tool} brio_wu {target} failed: {exc}", file=sys.stderr)
    return None


def load_reference(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.asarray(data[name], dtype=float) for name in data.dtype.names}


def ref_at(ref, key, x, t, ref_time):
    """The reference at positions x and time t (self-similar in (x - 2) / t)."""
    if ref is None:
        return np.full_like(np.asarray(x, dtype=float), np.nan)
    x = np.asarray(x, dtype=float)
    if t > 0:
        xs = X0 + (x - X0) * (ref_time / t)
    else:  # the initial discontinuity: the outermost reference states
        xs = np.where(x < X0, ref["x"][0], ref["x"][-1])
    return np.interp(xs, ref["x"], ref[key])


def quantities(snap):
    x = snap["Coordinates"][:, 0]
    rho = snap["Density"]
    v = snap["Velocities"]
    B = snap["MagneticField"] if "MagneticField" in snap else np.zeros_like(v)
    gamma = gamma_of(snap)
    u = snap["InternalEnergy"] if "InternalEnergy" in snap else None
    P = snap["Pressure"] if "Pressure" in snap else (gamma - 1.0) * rho * u
    if u is None:
        u = P / ((gamma - 1.0) * rho)
    return x, {"rho": rho, "vx": v[:, 0], "vy": v[:, 1], "By": B[:, 1], "Bx": B[:, 0],
               "u": u, "P": P}


def binned(x, q, edges):
    """Bin means of each array in q over x bins (NaN in empty bins)."""
    idx = np.clip(np.digitize(x, edges) - 1, 0, len(edges) - 2)
    cnt = np.bincount(idx, minlength=len(edges) - 1).astype(float)
    cnt[cnt == 0] = np.nan
    return {k: np.bincount(idx, weights=v, minlength=len(edges) - 1) / cnt for k, v in q.items()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("output_dirs", nargs="+", metavar="OUTPUT_DIR")
    ap.add_argument("--labels", help="comma-separated run labels (default: from the parameters)")
    ap.add_argument("--reference", help="reference CSV (default OUTPUT_DIR/" + REF_NAME + ")")
    ap.add_argument("--ref-time", type=float, default=REF_TIME, help="time of the reference")
    ap.add_argument("--zoom", action="store_true", help="show x in [1.5, 2.5] only")
    ap.add_argument("--bins", type=int, default=400, help="x bins for 2D/3D runs")
    ap.add_argument("--out", help="PNG to write (default OUTPUT_DIR/brio_wu[_zoom].png)")
    ap.add_argument("--basename", default="snapshot", help="snapshot base name")
    args = ap.parse_args(argv)

    labels = args.labels.split(",") if args.labels else None
    if labels is not None and len(labels) != len(args.output_dirs):
        print(f"--labels has {len(labels)} names for {len(args.output_dirs)} runs",
              file=sys.stderr)
        return 2

    runs = []
    for d in args.output_dirs:
        files = vpmhd_snap.snapshots(d, args.basename)
        if not files:
            print(f"{d}: no {args.basename}_NNNN.hdf5 snapshots", file=sys.stderr)
            return 1
        runs.append((d, files[-1], vpmhd_snap.load(files[-1])))
    if labels is None:
        labels = unique_labels([run_label(s, d) for d, _, s in runs], args.output_dirs)

    try:
        ref_file = reference_path(args)
    except FileNotFoundError as exc:
        print(exc, file=sys.stderr)
        return 1
    ref = load_reference(ref_file) if ref_file else None

    xlim = L1_RANGE if args.zoom else (0.0, 4.0)
    fig, axes = plt.subplots(2, 4, figsize=(15, 7.2), sharex=True)
    axes_flat = axes.flat
    panel_ax = {key: ax for (key, _), ax in zip(PANELS, axes_flat)}
    legend_ax = axes.flat[len(PANELS)]
    errors = {}
    times = []
    for k, ((d, path, s), label) in enumerate(zip(runs, labels)):
        t = s["Time"]
        times.append(t)
        x, q = quantities(s)
        colour = COLOURS[k % len(COLOURS)]

        sel = (x >= L1_RANGE[0]) & (x <= L1_RANGE[1])
        err = {"time": t, "N": int(len(x)), "dimension": s["Dimension"], "snapshot": path}
        for key in ("rho", "By"):
            qr = ref_at(ref, key, x[sel], t, args.ref_time)
            err[f"L1_{key}"] = float(np.mean(np.abs(q[key][sel] - qr))) if np.any(sel) \
                else float("nan")
        err["max_dBx"] = float(np.max(np.abs(q["Bx"] - BX)))
        errors[label] = err
        for key in ("L1_rho", "L1_By", "max_dBx"):
            print(f"{key}[{label}] = {err[key]:.6e}")
        print(f"# {label}: t = {t:g}  N = {len(x)}  dim = {s['Dimension']}  snapshot = {path}")
        if ref is not None and abs(t - args.ref_time) > 1e-6 * max(1.0, args.ref_time):
            print(f"# {label}: snapshot at t = {t:g}, reference rescaled from t = "
                  f"{args.ref_time:g}", file=sys.stderr)

        if s["Dimension"] >= 2:
            box = float(s["BoxSize"][0])
            edges = np.linspace(0.0, box, args.bins + 1)
            xp, qp = 0.5 * (edges[1:] + edges[:-1]), binned(x, q, edges)
            style = dict(ls="-", lw=1.0, marker=".", ms=2.0)
        else:
            order = np.argsort(x)
            xp, qp = x[order], {key: val[order] for key, val in q.items()}
            style = dict(ls="-", lw=0.8, marker=".", ms=2.0)
        if args.zoom:  # plot only the window, so that the y ranges fit it
            win = (xp >= xlim[0] - 0.05) & (xp <= xlim[1] + 0.05)
            xp, qp = xp[win], {key: val[win] for key, val in qp.items()}
        for key, ax in panel_ax.items():
            ax.plot(xp, qp[key], color=colour, label=label, **style)

    if ref is not None:
        # Draw the reference at the first run's time (all runs are normally at t = 0.2).
        t_ref = times[0]
        xe = np.linspace(xlim[0], xlim[1], 8001)
        for key, ax in panel_ax.items():
            ax.plot(xe, ref_at(ref, key, xe, t_ref, args.ref_time), "k--", lw=1.0,
                    label="reference", zorder=10)

    for (key, tex), ax in zip(PANELS, axes.flat):
        ax.set_ylabel(tex)
        ax.set_xlim(*xlim)
        if not args.zoom:
            ax.axvspan(*L1_RANGE, color="0.93", zorder=-1)
    for ax in axes[1]:
        ax.set_xlabel("x")
    axes[0, -1].tick_params(labelbottom=True)  # above the legend panel
    axes[0, -1].set_xlabel("x")

    # The eighth panel: legend and the error numbers.
    legend_ax.axis("off")
    handles, hlabels = axes.flat[0].get_legend_handles_labels()
    legend_ax.legend(handles, hlabels, loc="upper left", fontsize=9, frameon=False)
    lines = [f"L1 on [{L1_RANGE[0]:g}, {L1_RANGE[1]:g}]:   rho      By     max|Bx-0.75|"]
    for label, e in errors.items():
        lines.append(f"{label:>14s}  {e['L1_rho']:.2e}  {e['L1_By']:.2e}  {e['max_dBx']:.2e}")
    legend_ax.text(0.0, 0.0, "\n".join(lines), transform=legend_ax.transAxes, fontsize=7.5,
                   family="monospace", va="bottom")

    tstr = ", ".join(sorted({f"{t:.4g}" for t in times}))
    fig.suptitle(f"Brio-Wu shock tube  t = {tstr}" + ("   (zoom)" if args.zoom else "")
                 + ("" if ref is not None else "   [no reference]"))
    fig.tight_layout()
    out = args.out or os.path.join(args.output_dirs[0],
                                   "brio_wu_zoom.png" if args.zoom else "brio_wu.png")
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")
    jpath = os.path.join(os.path.dirname(os.path.abspath(out)), "brio_wu_errors.json")
    with open(jpath, "w") as fh:
        json.dump({"reference": ref_file, "l1_range": list(L1_RANGE), "runs": errors}, fh,
                  indent=2)
    print(f"wrote {jpath}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
