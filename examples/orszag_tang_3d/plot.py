#!/usr/bin/python3
"""orszag_tang_3d: slices of the 3D Orszag-Tang vortex at x = 0, y = 0 and z = 0 (the paper's
Figures 6 and 7), with the peak pressure on z = 0 and the magnetic energy.

    /usr/bin/python3 examples/orszag_tang_3d/plot.py OUTPUT_DIR [OUTPUT_DIR2 ...]
        [--labels a,b] [--times 2.0,4.0] [--slab 0.5] [--cmap NAME] [--out PNG]

One row per (run, time): P on x = 0, P on y = 0, P on z = 0, rho on z = 0 and |B|^2/2 on z = 0.
Each requested time (default: each run's last snapshot) uses the run's snapshot nearest to it.
A plane's slice is the slab of particles whose periodic distance from it is at most --slab
lattice spacings (default 0.5: a slab one spacing thick; the spacing is the mean Volume^(1/3)).
The limit is widened by 5%, so that on the initial lattice, whose layers sit exactly half a
spacing either side of each plane, both neighbouring layers are taken. Where the slab holds
under 3/4 of the particles a uniform distribution would put in it (near z = 0, where
v_z = eps_p sin(2 pi z) carries them away), it is widened until it holds that many, with a note
on stderr. The slab's particles are drawn with tripcolor on their two in-plane coordinates (with
periodic images; particles at the same in-plane position are averaged). Colour scales are
shared, for each requested time, by all runs, and by the three P slices.

Prints, for each run and (snapshot) time t,
    Pmax_z0[label,t] = ...   the largest gas pressure among the particles of the z = 0 slice
    Emag[label,t] = ...      sum over all particles of 0.5 |B|^2 Volume
and writes them to orszag_tang_3d.json next to the PNG.
"""

import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "common"))
import maps  # noqa: E402
import vpmhd_snap  # noqa: E402

SLAB_TOLERANCE = 1.05
AXES = "xyz"
# (column title, field, plane axis): the in-plane coordinates are the other two axes, in order.
COLUMNS = [("P", "P", 0), ("P", "P", 1), ("P", "P", 2), (r"$\rho$", "rho", 2),
           (r"$|B|^2/2$", "B2", 2)]


def fields_of(snap):
    """Positions (wrapped into the box), the box, the mapped fields and the volumes."""
    box = np.asarray(snap["BoxSize"], dtype=float)
    pos = snap["Coordinates"] % box
    return pos, box, maps.mhd_fields(snap), snap["Volume"]


def slab(pos, box, axis, half_width):
    """Indices of the particles within half_width (periodic distance) of the plane axis = 0,
    and the half-width used. Where that slab holds fewer than 3/4 of the particles a uniform
    distribution would put in it (particles stream away from the plane, as they do from z = 0
    here, where v_z = eps_p sin(2 pi z) diverges), it is widened to the distance of the
    particle that many away from the plane, so a slice is never empty or sparse."""
    d = np.abs((pos[:, axis] + 0.5 * box[axis]) % box[axis] - 0.5 * box[axis])
    expect = int(np.clip(round(len(d) * 2.0 * half_width / box[axis]), 3, len(d)))
    sel = np.nonzero(d <= half_width)[0]
    if len(sel) < 0.75 * expect:
        half_width = float(np.partition(d, expect - 1)[expect - 1])
        sel = np.nonzero(d <= half_width)[0]
    return sel, half_width


def merge_duplicates(p2, values, box2):
    """Average the values of points at the same in-plane position (a triangulation drops all
    but one of them)."""
    key = np.round(p2 / box2 * 1e9).astype(np.int64)
    _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inv = inv.reshape(-1)
    if len(first) == len(p2):
        return p2, values
    cnt = np.bincount(inv).astype(float)
    return p2[first], {k: np.bincount(inv, weights=v) / cnt for k, v in values.items()}


def plane_slice(pos, box, q, axis, half_width, spacing):
    """Triangulation, field values (with ghosts), the in-plane box, the in-plane axes, the
    number of particles and the slab half-width used, for the plane axis = 0."""
    sel, used = slab(pos, box, axis, half_width)
    inplane = [a for a in range(3) if a != axis]
    box2 = box[inplane]
    p2, v2 = merge_duplicates(pos[np.ix_(sel, inplane)], {k: v[sel] for k, v in q.items()}, box2)
    tri, gv = maps.periodic_triangulation(p2, box2, v2,
                                          margin=np.maximum(0.04, 3.0 * spacing / box2))
    return tri, gv, box2, inplane, len(sel), used


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("output_dirs", nargs="+", metavar="OUTPUT_DIR")
    ap.add_argument("--labels", help="comma-separated run labels (default: from the parameters)")
    ap.add_argument("--times", help="comma-separated times (default: the last snapshot)")
    ap.add_argument("--slab", type=float, default=0.5,
                    help="slice half-width in lattice spacings (default 0.5)")
    ap.add_argument("--cmap", default="viridis", help="matplotlib colour map")
    ap.add_argument("--out", help="PNG to write (default OUTPUT_DIR/orszag_tang_3d.png)")
    ap.add_argument("--basename", default="snapshot", help="snapshot base name")
    args = ap.parse_args(argv)

    times = None
    if args.times:
        try:
            times = [float(t) for t in args.times.split(",") if t.strip()]
        except ValueError:
            times = []
        if not times:
            print(f"bad --times {args.times!r}", file=sys.stderr)
            return 2
    if not args.slab > 0:
        print(f"bad --slab {args.slab!r} (must be > 0)", file=sys.stderr)
        return 2
    labels = args.labels.split(",") if args.labels else None
    if labels is not None and len(labels) != len(args.output_dirs):
        print(f"--labels has {len(labels)} names for {len(args.output_dirs)} runs",
              file=sys.stderr)
        return 2

    # The snapshot nearest each requested time (or the last one) for every run.
    runs = []
    for d in args.output_dirs:
        files = vpmhd_snap.snapshots(d, args.basename)
        if not files:
            print(f"{d}: no {args.basename}_NNNN.hdf5 snapshots", file=sys.stderr)
            return 1
        if times is None:
            picks = [files[-1]]
        else:
            picks = maps.nearest_snapshots(d, files, times)
        runs.append((d, [vpmhd_snap.load(f) for f in picks]))
    if labels is None:
        labels = maps.unique_labels([maps.run_label(p[0], d) for d, p in runs], args.output_dirs)

    # Numbers, and the slices.
    results = {}
    rows = []  # (label, time index, time, [(tri, values, box2, inplane) per column])
    for (d, snaps), label in zip(runs, labels):
        results[label] = {}
        for j, s in enumerate(snaps):
            t = s["Time"]
            if s["Dimension"] != 3:
                print(f"# {s['path']}: Dimension = {s['Dimension']}, not 3", file=sys.stderr)
            pos, box, q, vol = fields_of(s)
            h = float(np.mean(np.cbrt(vol)))
            half = args.slab * h * SLAB_TOLERANCE
            slices = {a: plane_slice(pos, box, q, a, half, h) for a in range(3)}
            sel_z0, _ = slab(pos, box, 2, half)
            pmax = float(np.max(q["P"][sel_z0])) if len(sel_z0) else float("nan")
            emag = float(np.sum(q["B2"] * vol))
            key = f"{t:.4g}"
            results[label][key] = {"time": t, "snapshot": s["path"], "N": int(len(pos)),
                                   "spacing": h, "slab_half_width": half,
                                   "n_slice": {AXES[a]: int(slices[a][4]) for a in range(3)},
                                   "slice_half_width": {AXES[a]: slices[a][5] for a in range(3)},
                                   "Pmax_z0": pmax, "Emag": emag,
                                   "rho_max": float(np.max(q["rho"])),
                                   "P_max": float(np.max(q["P"]))}
            print(f"Pmax_z0[{label},{key}] = {pmax:.6g}")
            print(f"Emag[{label},{key}] = {emag:.6g}")
            for a in range(3):
                if slices[a][5] > half:
                    print(f"# {s['path']}: slice {AXES[a]} = 0 widened to |d| <= "
                          f"{slices[a][5]:.4g} (from {half:.4g}): too few particles in it",
                          file=sys.stderr)
            rows.append((label, j, t, [slices[a] for a in range(3)]))

    # Colour limits shared, per requested time, by every run (and by the three P slices).
    lims = {}
    for label, j, t, sl in rows:
        for _, f, axis in COLUMNS:
            v = sl[axis][1][f]
            if len(v) == 0:
                continue
            lo, hi = lims.get((j, f), (np.inf, -np.inf))
            lims[(j, f)] = (min(lo, float(np.min(v))), max(hi, float(np.max(v))))

    ncol, nrow = len(COLUMNS), len(rows)
    size = 2.5
    fig, axes = plt.subplots(nrow, ncol, figsize=(size * ncol + 0.4, (size + 0.5) * nrow + 0.6),
                             squeeze=False, layout="constrained")
    for i, (label, j, t, sl) in enumerate(rows):
        for m, (tex, f, axis) in enumerate(COLUMNS):
            ax = axes[i, m]
            tri, v, box2, inplane, n, _ = sl[axis]
            ax.set_title(f"{tex} on {AXES[axis]} = 0,  t = {t:.3g}", fontsize=8)
            maps.frame_box(ax, box2)
            ax.set_xlabel(AXES[inplane[0]], fontsize=8, labelpad=1)
            if m == 0:
                ax.set_ylabel(f"{label}\n{AXES[inplane[1]]}", fontsize=9)
            else:
                ax.set_ylabel(AXES[inplane[1]], fontsize=8, labelpad=1)
            if n < 3:
                ax.text(0.5, 0.5, "no particles", ha="center", va="center",
                        transform=ax.transAxes)
                continue
            vmin, vmax = lims[(j, f)]
            scale = max(abs(vmin), abs(vmax), 1e-300)
            if vmax - vmin <= 1e-9 * scale:  # uniform to round-off (rho at t = 0): centred
                pad = scale * 1e-3
                vmin, vmax = vmin - pad, vmax + pad
            pc = maps.draw_map(ax, tri, v[f], args.cmap, vmin, vmax)
            cb = fig.colorbar(pc, ax=ax, location="bottom", shrink=0.85, aspect=18, pad=0.02)
            cb.ax.tick_params(labelsize=6)
            cb.ax.xaxis.get_offset_text().set_fontsize(6)
    fig.suptitle("Orszag-Tang vortex (3D): slices at x = 0, y = 0, z = 0")
    out = args.out or os.path.join(args.output_dirs[0], "orszag_tang_3d.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    jpath = os.path.join(os.path.dirname(os.path.abspath(out)), "orszag_tang_3d.json")
    with open(jpath, "w") as fh:
        json.dump({"slab_spacings": args.slab, "slab_tolerance": SLAB_TOLERANCE,
                   "runs": results}, fh, indent=2)
    print(f"wrote {jpath}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
