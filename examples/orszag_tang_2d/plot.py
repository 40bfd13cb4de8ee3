#!/usr/bin/python3
"""orszag_tang_2d: maps of rho, P and |B|^2/2 for each run (row) at the requested times (the
paper's Figures 2, 3 and 5), the central vortex pressure and the point-symmetry error.

    /usr/bin/python3 examples/orszag_tang_2d/plot.py OUTPUT_DIR [OUTPUT_DIR2 ...]
        [--labels a,b] [--times 0.5,1.0] [--fields rho,P,B2] [--out PNG] [--reference REF.h5]

Each requested time uses the run's snapshot nearest to it. Maps are drawn with tripcolor on
the particle positions; colour scales are shared down each column, so runs compare directly.

Prints, for each run and (snapshot) time t,
    P_center[label,t] = ...  mean gas pressure of the particles within r < 0.03 of (0.5, 0.5)
                             (the paper's "central vortex pressure")
    centre[label,t] = ...    the peak P within r < 0.02 and the shape of the half-peak region
                             (examples/common/centre.py): a mesh code's centre at t = 1 is a
                             sheet (aspect about 2), a spike is round and a few spacings across
    sym[label,t] = ...       point-symmetry error: the density binned (bin mean) on a 128^2
                             grid g, mean |g - rot180(g)| / mean g over bins filled in both
and writes them to orszag_tang_errors.json next to the PNG. With --reference (a vpmhd_reference
HDF5 file, docs/reference.md) it also draws P on [0.35, 0.65]^2 for every run at the reference's
time beside the reference's own map, one colour scale, into PNG's name + "_centre.png".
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
import centre  # noqa: E402
import maps  # noqa: E402
import vpmhd_snap  # noqa: E402

CENTER = (0.5, 0.5)
R_CENTER = 0.03
SYM_GRID = 128
FIELD_TEX = {"rho": r"$\rho$", "P": r"$P_{\rm gas}$", "B2": r"$|B|^2/2$"}


def fields_of(snap):
    """Positions (wrapped into the box) and the mapped fields."""
    box = np.asarray(snap["BoxSize"], dtype=float)
    pos = snap["Coordinates"][:, :2] % box[:2]
    return pos, box[:2], maps.mhd_fields(snap)


def central_pressure(pos, box, P):
    d = pos - np.array(CENTER)
    d = (d + 0.5 * box) % box - 0.5 * box  # nearest image
    sel = np.hypot(d[:, 0], d[:, 1]) < R_CENTER
    return (float(np.mean(P[sel])) if np.any(sel) else float("nan")), int(np.count_nonzero(sel))


def symmetry_error(pos, box, rho, n=SYM_GRID):
    """mean |g - rot180(g)| / mean g of the bin-mean density on an n x n grid."""
    ix = np.clip((pos[:, 0] / box[0] * n).astype(int), 0, n - 1)
    iy = np.clip((pos[:, 1] / box[1] * n).astype(int), 0, n - 1)
    flat = ix * n + iy
    cnt = np.bincount(flat, minlength=n * n).astype(float)
    tot = np.bincount(flat, weights=rho, minlength=n * n)
    with np.errstate(invalid="ignore", divide="ignore"):
        g = (tot / cnt).reshape(n, n)
    r = g[::-1, ::-1]
    ok = np.isfinite(g) & np.isfinite(r)
    if not np.any(ok):
        return float("nan")
    return float(np.mean(np.abs(g[ok] - r[ok])) / np.mean(g[ok]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("output_dirs", nargs="+", metavar="OUTPUT_DIR")
    ap.add_argument("--labels", help="comma-separated run labels (default: from the parameters)")
    ap.add_argument("--times", default="0.5,1.0", help="comma-separated times (default 0.5,1.0)")
    ap.add_argument("--fields", default="rho,P,B2",
                    help="comma-separated columns out of rho,P,B2 (default all three)")
    ap.add_argument("--cmap", default="viridis", help="matplotlib colour map")
    ap.add_argument("--out", help="PNG to write (default OUTPUT_DIR/orszag_tang_2d.png)")
    ap.add_argument("--basename", default="snapshot", help="snapshot base name")
    ap.add_argument("--reference", help="vpmhd_reference HDF5 file for the zoomed centre maps")
    args = ap.parse_args(argv)

    times = [float(t) for t in args.times.split(",") if t.strip()]
    fields = [f.strip() for f in args.fields.split(",") if f.strip()]
    bad = [f for f in fields if f not in FIELD_TEX]
    if bad or not fields or not times:
        print(f"bad --fields {args.fields!r} (allowed rho,P,B2) or --times {args.times!r}",
              file=sys.stderr)
        return 2
    labels = args.labels.split(",") if args.labels else None
    if labels is not None and len(labels) != len(args.output_dirs):
        print(f"--labels has {len(labels)} names for {len(args.output_dirs)} runs",
              file=sys.stderr)
        return 2

    # Load the snapshot nearest each requested time for every run.
    runs = []
    for d in args.output_dirs:
        files = vpmhd_snap.snapshots(d, args.basename)
        if not files:
            print(f"{d}: no {args.basename}_NNNN.hdf5 snapshots", file=sys.stderr)
            return 1
        runs.append((d, [vpmhd_snap.load(f) for f in maps.nearest_snapshots(d, files, times)]))
    if labels is None:
        labels = maps.unique_labels([maps.run_label(p[0], d) for d, p in runs], args.output_dirs)

    # Numbers, and the data for the maps.
    results = {}
    map_rows = []  # [run][time] -> (triangulation, {field: values}, time)
    for (d, picks), label in zip(runs, labels):
        results[label] = {}
        row = []
        for s in picks:
            t = s["Time"]
            pos, box, q = fields_of(s)
            pc, npc = central_pressure(pos, box, q["P"])
            sym = symmetry_error(pos, box, q["rho"])
            key = f"{t:.4g}"
            results[label][key] = {"time": t, "P_center": pc, "n_center": npc, "sym": sym,
                                   "N": int(len(pos)), "snapshot": s["path"],
                                   "rho_max": float(np.max(q["rho"])),
                                   "B2_max": float(np.max(q["B2"]))}
            print(f"P_center[{label},{key}] = {pc:.6g}")
            print(f"sym[{label},{key}] = {sym:.6e}")
            c, _ = centre.particle_centre(s)
            results[label][key]["centre"] = c
            print(f"centre[{label},{key}] = {centre.describe(c)}")
            tri, gq = maps.periodic_triangulation(pos, box, {f: q[f] for f in fields})
            row.append((tri, gq, t, box))
        map_rows.append(row)

    # Colour scales shared down each (time, field) column.
    ncol = len(times) * len(fields)
    nrow = len(runs)
    lims = {}
    for j in range(len(times)):
        for f in fields:
            vals = np.concatenate([map_rows[i][j][1][f] for i in range(nrow)])
            lims[(j, f)] = (float(np.min(vals)), float(np.max(vals)))

    size = 2.6
    fig, axes = plt.subplots(nrow, ncol, figsize=(size * ncol + 0.4, size * nrow + 1.1),
                             squeeze=False, layout="constrained")
    for i in range(nrow):
        for j in range(len(times)):
            tri, q, t, box = map_rows[i][j]
            for m, f in enumerate(fields):
                ax = axes[i, j * len(fields) + m]
                vmin, vmax = lims[(j, f)]
                pc = maps.draw_map(ax, tri, q[f], args.cmap, vmin, vmax)
                maps.frame_box(ax, box)
                ax.set_title(f"{FIELD_TEX[f]}  t = {t:.3g}", fontsize=9)
                if m == 0 and j == 0:
                    ax.set_ylabel(labels[i], fontsize=10)
                if i == nrow - 1:
                    cb = fig.colorbar(pc, ax=axes[:, j * len(fields) + m], location="bottom",
                                      shrink=0.9, aspect=15, pad=0.01)
                    cb.ax.tick_params(labelsize=7)
    fig.suptitle("Orszag-Tang vortex (2D)")
    out = args.out or os.path.join(args.output_dirs[0], "orszag_tang_2d.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    jpath = os.path.join(os.path.dirname(os.path.abspath(out)), "orszag_tang_errors.json")
    with open(jpath, "w") as fh:
        json.dump({"r_center": R_CENTER, "sym_grid": SYM_GRID, "runs": results}, fh, indent=2)
    print(f"wrote {jpath}")
    if args.reference:
        centre_maps([(d, vpmhd_snap.snapshots(d, args.basename)) for d in args.output_dirs], labels,
                    args.reference, os.path.splitext(out)[0] + "_centre.png", args.cmap)
    return 0


def centre_maps(runs, labels, ref_path, out, cmap):
    """P on the centre window, the reference first, then each run at the reference's time."""
    import h5py
    with h5py.File(ref_path, "r") as f:
        ref = {k: f[k][()] for k in ("x", "y", "P")}
        t_ref = float(f.attrs["time"])
    c, (s, grid) = centre.mesh_centre(ref)
    panels = [(f"mesh {len(ref['x'])}$^2$", c, grid)]
    print(f"centre[reference,{t_ref:.4g}] = {centre.describe(c)}")
    for (d, files), label in zip(runs, labels):
        snap = vpmhd_snap.load(maps.nearest_snapshots(d, files, [t_ref])[0])
        c, (_, grid) = centre.particle_centre(snap)
        panels.append((f"{label} (t = {snap['Time']:.3g})", c, grid))
    vmax = max(float(np.max(g)) for _, _, g in panels)
    fig, axes = plt.subplots(1, len(panels), figsize=(3.0 * len(panels), 3.4), squeeze=False,
                             layout="constrained")
    ext = (s[0], s[-1], s[0], s[-1])
    for ax, (title, c, grid) in zip(axes[0], panels):
        im = ax.imshow(grid, origin="lower", extent=ext, cmap=cmap, vmin=0, vmax=vmax)
        if np.min(grid) < 0.5 * c["peak"]:
            ax.contour(s, s, grid, levels=[0.5 * c["peak"]], colors="w", linewidths=0.8)
        ax.set_title(f"{title}\npeak {c['peak']:.3f}, aspect {c['aspect']:.2f}", fontsize=8)
        ax.tick_params(labelsize=7)
    fig.colorbar(im, ax=axes[0].tolist(), shrink=0.8, label="P (white: half the peak)")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    sys.exit(main())
