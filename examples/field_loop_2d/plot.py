#!/usr/bin/python3
"""field_loop_2d: |B| maps of the advected Gardiner & Stone (2005) field loop and its magnetic
energy decay.

    /usr/bin/python3 examples/field_loop_2d/plot.py OUTPUT_DIR [OUTPUT_DIR2 ...]
        [--labels a,b] [--cmap NAME] [--out PNG]

The loop (A_z = A0 (R - r) inside R = 0.3, A0 = 1e-3) starts at (1, 0.5) in the periodic box
[0,2)x[0,1) and is carried by v = (2, 1), so at time t its centre is ((1 + 2t) mod 2,
(0.5 + t) mod 1): back at (1, 0.5) after one period (t = 1) and two (t = 2).

One row per run: |B| at t = 0 and at the last snapshot (tripcolor on the particle positions with
their periodic images; the dashed circle is the analytic loop edge r = R at that time; the colour
scale is shared by every map), and one shared panel of E_mag(t) / E_mag,analytic from each run's
statistics.csv, E_mag,analytic = 0.5 A0^2 pi R^2 (the continuum loop's energy).

Prints, for each run,
    Emag_fraction[label] = ...           last e_mag in statistics.csv / E_mag,analytic
    Emag_fraction_vs_first[label] = ...  last e_mag / the first row's e_mag (the discretised
                                         initial loop, so the decay the scheme itself causes)
    centre_offset[label] = ...           distance (periodic) of the |B|^2-weighted centre of the
                                         last snapshot from the analytic centre at its time
and writes them to field_loop_2d.json next to the PNG.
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

A0 = 1e-3
R_LOOP = 0.3
CENTER0 = np.array([1.0, 0.5])
VELOCITY = np.array([2.0, 1.0])
EMAG_ANALYTIC = 0.5 * A0 ** 2 * np.pi * R_LOOP ** 2


def analytic_centre(t, box):
    return (CENTER0 + VELOCITY * t) % box


def map_data(snap):
    """Positions (wrapped into the box), |B|, the box and sum 0.5 |B|^2 V."""
    box = np.asarray(snap["BoxSize"], dtype=float)[:2]
    pos = snap["Coordinates"][:, :2] % box
    B = snap["MagneticField"]
    b2 = np.sum(B * B, axis=1)
    emag = float(np.sum(0.5 * b2 * snap["Volume"])) if "Volume" in snap else float("nan")
    return pos, box, np.sqrt(b2), emag


def weighted_centre(pos, box, w):
    """Periodic (circular-mean) centre of the weights w."""
    ang = 2.0 * np.pi * pos / box
    c = np.arctan2(np.sum(w[:, None] * np.sin(ang), axis=0),
                   np.sum(w[:, None] * np.cos(ang), axis=0))
    return (c / (2.0 * np.pi) * box) % box


def periodic_distance(a, b, box):
    d = (a - b + 0.5 * box) % box - 0.5 * box
    return float(np.hypot(d[0], d[1]))


def draw_loop_edge(ax, centre, box):
    """The analytic loop edge r = R around centre, with its periodic images."""
    phi = np.linspace(0.0, 2.0 * np.pi, 200)
    for sx in (-1, 0, 1):
        for sy in (-1, 0, 1):
            cx, cy = centre + np.array([sx, sy]) * box
            if -R_LOOP < cx < box[0] + R_LOOP and -R_LOOP < cy < box[1] + R_LOOP:
                ax.plot(cx + R_LOOP * np.cos(phi), cy + R_LOOP * np.sin(phi), "w--", lw=0.7)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("output_dirs", nargs="+", metavar="OUTPUT_DIR")
    ap.add_argument("--labels", help="comma-separated run labels (default: from the parameters)")
    ap.add_argument("--cmap", default="viridis", help="matplotlib colour map")
    ap.add_argument("--out", help="PNG to write (default OUTPUT_DIR/field_loop_2d.png)")
    ap.add_argument("--basename", default="snapshot", help="snapshot base name")
    args = ap.parse_args(argv)

    labels = args.labels.split(",") if args.labels else None
    if labels is not None and len(labels) != len(args.output_dirs):
        print(f"--labels has {len(labels)} names for {len(args.output_dirs)} runs",
              file=sys.stderr)
        return 2

    # The first (t = 0) and last snapshot of every run, and its statistics.csv.
    runs = []
    for d in args.output_dirs:
        files = vpmhd_snap.snapshots(d, args.basename)
        if not files:
            print(f"{d}: no {args.basename}_NNNN.hdf5 snapshots", file=sys.stderr)
            return 1
        fields = ["Coordinates", "MagneticField", "Volume"]
        first = vpmhd_snap.load(files[0], fields=fields)
        last = vpmhd_snap.load(files[-1], fields=fields)
        if first["Time"] != 0.0:
            print(f"# {d}: first snapshot is at t = {first['Time']:g}, not 0", file=sys.stderr)
        try:
            stats = vpmhd_snap.read_statistics(d)
            if "e_mag" not in stats or len(stats["e_mag"]) == 0:
                raise ValueError("no e_mag rows")
        except (OSError, ValueError) as e:
            print(f"# {d}: no usable statistics.csv ({e}); no E_mag curve", file=sys.stderr)
            stats = None
        runs.append((d, first, last, stats))
    if labels is None:
        labels = maps.unique_labels([maps.run_label(r[1], r[0]) for r in runs], args.output_dirs)

    # Numbers, and the data for the maps.
    results = {}
    map_rows = []  # [run] -> [(triangulation, |B| with ghosts, time, box), ...] for first, last
    for (d, first, last, stats), label in zip(runs, labels):
        row = []
        for s in (first, last):
            pos, box, bmag, _ = map_data(s)
            spacing = float(np.mean(np.sqrt(s["Volume"])))
            tri, gb = maps.periodic_triangulation(pos, box, {"B": bmag},
                                                  margin=np.maximum(0.04, 3.0 * spacing / box))
            row.append((tri, gb["B"], s["Time"], box))
        map_rows.append(row)
        pos, box, bmag, emag_last_snap = map_data(last)
        centre = weighted_centre(pos, box, bmag ** 2)
        expect = analytic_centre(last["Time"], box)
        offset = periodic_distance(centre, expect, box)
        r = {"snapshot_first": first["path"], "snapshot_last": last["path"],
             "time_last": last["Time"], "N": int(len(pos)),
             "Emag_snapshot_first": map_data(first)[3], "Emag_snapshot_last": emag_last_snap,
             "centre_last": centre.tolist(), "centre_analytic": expect.tolist(),
             "centre_offset": offset, "Bmax_first": float(np.max(map_data(first)[2])),
             "Bmax_last": float(np.max(bmag))}
        if stats is not None:
            e = stats["e_mag"]
            r.update({"stats_time_last": float(stats["time"][-1]),
                      "Emag_first": float(e[0]), "Emag_last": float(e[-1]),
                      "Emag_fraction": float(e[-1] / EMAG_ANALYTIC),
                      "Emag_fraction_vs_first": float(e[-1] / e[0]) if e[0] else float("nan")})
            print(f"Emag_fraction[{label}] = {r['Emag_fraction']:.8g}")
            print(f"Emag_fraction_vs_first[{label}] = {r['Emag_fraction_vs_first']:.8g}")
        print(f"centre_offset[{label}] = {offset:.6g}")
        results[label] = r

    # Figure: per run two maps, then one E_mag panel spanning all rows.
    nrow = len(runs)
    vmax = max(float(np.max(m[1])) for row in map_rows for m in row)
    fig = plt.figure(figsize=(11.5, max(3.2, 2.3 * nrow + 0.9)), layout="constrained")
    gs = fig.add_gridspec(nrow, 3, width_ratios=[1.0, 1.0, 0.85])
    pcs = []
    map_axes = []
    for i in range(nrow):
        for j in range(2):
            ax = fig.add_subplot(gs[i, j])
            tri, b, t, box = map_rows[i][j]
            pc = maps.draw_map(ax, tri, b, args.cmap, 0.0, vmax)
            draw_loop_edge(ax, analytic_centre(t, box), box)
            pcs.append(pc)
            map_axes.append(ax)
            maps.frame_box(ax, box)
            ax.set_title(f"|B|  t = {t:.3g}", fontsize=9)
            if j == 0:
                ax.set_ylabel(labels[i], fontsize=10)
    cb = fig.colorbar(pcs[0], ax=map_axes, location="bottom", shrink=0.6, aspect=30, pad=0.01)
    cb.set_label("|B|", fontsize=8)
    cb.ax.tick_params(labelsize=7)

    ax = fig.add_subplot(gs[:, 2])
    for (d, first, last, stats), label in zip(runs, labels):
        if stats is not None:
            ax.plot(stats["time"], stats["e_mag"] / EMAG_ANALYTIC, lw=1.3, label=label)
    ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
    ax.set_xlabel("t")
    ax.set_ylabel(r"$E_{\rm mag}/E_{\rm mag,analytic}$")
    ax.set_title(r"$E_{\rm mag,analytic} = \frac{1}{2}A_0^2\pi R^2$"
                 f" = {EMAG_ANALYTIC:.4g}", fontsize=9)
    ax.set_ylim(bottom=0.0, top=max(1.05, ax.get_ylim()[1]))
    ax.grid(alpha=0.3)
    if any(r[3] is not None for r in runs):
        ax.legend(fontsize=8)

    fig.suptitle("Field loop advection (2D), v = (2, 1)")
    out = args.out or os.path.join(args.output_dirs[0], "field_loop_2d.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    jpath = os.path.join(os.path.dirname(os.path.abspath(out)), "field_loop_2d.json")
    with open(jpath, "w") as fh:
        json.dump({"A0": A0, "R": R_LOOP, "Emag_analytic": EMAG_ANALYTIC, "runs": results}, fh,
                  indent=2)
    print(f"wrote {jpath}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
