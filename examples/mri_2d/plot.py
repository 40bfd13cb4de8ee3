#!/usr/bin/python3
"""mri_2d: the paper's Figures 10 and 11 (B1 = B_x and B2 = B_z maps, one row per run, at
t = 10, 16, 18), the magnetic energy each run gains against time with the linear-theory slope
2 s = q Omega = 1.5, and the boundary noise of B2.

    /usr/bin/python3 examples/mri_2d/plot.py OUTPUT_DIR [OUTPUT_DIR2 ...] [--labels cg,vp]
        [--times 10,16,18] [--out PREFIX]

Writes PREFIX_B1.png, PREFIX_B2.png and PREFIX_energy.png (PREFIX defaults to mri_2d in the
first directory) and prints, for each run and map time t,
    noise[label,t] = ...   rms of B_z within two smoothing lengths of the x boundary over its
                           rms in the interior (the paper's B2 noise; 1 when there is none)
The code's x-y plane is the paper's x-z plane and the code's B_z its azimuthal B2
(docs/shearing_box.md).
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import mri_common as mc  # noqa: E402

sys.path.insert(0, os.path.join(mc.HERE, "..", "common"))
import maps  # noqa: E402

vpmhd_snap = mc.vpmhd_snap


def field_maps(runs, labels, times, comp, name, path):
    fig, axes = plt.subplots(len(runs), len(times), figsize=(3.2 * len(times), 3.0 * len(runs)), squeeze=False)
    for r, (d, lab) in enumerate(zip(runs, labels)):
        files = maps.nearest_snapshots(d, vpmhd_snap.snapshots(d), times)
        for c, f in enumerate(files):
            s = vpmhd_snap.load(f)
            pos = s["Coordinates"][:, :2] % s["BoxSize"][:2]
            tri, v = maps.periodic_triangulation(pos, s["BoxSize"][:2], {"B": s["MagneticField"][:, comp]})
            lim = np.max(np.abs(v["B"])) or 1.0
            ax = axes[r][c]
            m = maps.draw_map(ax, tri, v["B"], "RdBu_r", -lim, lim)
            maps.frame_box(ax, s["BoxSize"][:2])
            ax.set_title(f"{lab}  {name}  t = {s['Time']:g}", fontsize=9)
            fig.colorbar(m, ax=ax, fraction=0.046)
            if comp == 2:
                print(f"noise[{lab},{s['Time']:g}] = {mc.boundary_noise(s):.3f}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def energy_plot(runs, labels, path):
    """The magnetic energy gained since t = 0 (the initial field's own energy apart), with the
    linear-theory slope 2 s = 1.5 drawn through the first run at half its end time."""
    fig, ax = plt.subplots(figsize=(6, 4))
    for d, lab in zip(runs, labels):
        st = vpmhd_snap.read_statistics(d)
        de = st["e_mag"] - st["e_mag"][0]
        ok = de > 0
        ax.semilogy(st["time"][ok], de[ok], label=lab)
    st = vpmhd_snap.read_statistics(runs[0])
    t, de = st["time"], st["e_mag"] - st["e_mag"][0]
    k = int(np.argmin(np.abs(t - 0.5 * t[-1])))
    tt = np.linspace(0.25 * t[-1], t[-1], 20)
    ax.semilogy(tt, de[k] * np.exp(2 * mc.theory_rate(8 * np.pi) * (tt - t[k])), "k--", lw=0.8,
                label="linear theory, 2s = 1.5")
    ax.set_ylim(1e-3 * np.max(de), 3 * np.max(de))
    ax.set_xlabel("t")
    ax.set_ylabel(r"$E_{\rm mag}(t) - E_{\rm mag}(0)$")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--labels", default="")
    ap.add_argument("--times", default="10,16,18")
    ap.add_argument("--out", default="")
    args = ap.parse_args(argv)
    labels = args.labels.split(",") if args.labels else [os.path.basename(os.path.normpath(d)) for d in args.runs]
    times = [float(t) for t in args.times.split(",")]
    prefix = args.out or os.path.join(args.runs[0], "mri_2d")
    field_maps(args.runs, labels, times, 0, "B1", prefix + "_B1.png")
    field_maps(args.runs, labels, times, 2, "B2", prefix + "_B2.png")
    energy_plot(args.runs, labels, prefix + "_energy.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
