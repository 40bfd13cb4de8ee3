#!/usr/bin/python3
"""mri_2d_netflux: the growth rate of the m = 4 channel mode per scheme against linear ideal-MRI
theory (q Omega / 2 = 0.75 for B0 = sqrt(15)/(8 pi m), m = 4).

    /usr/bin/python3 examples/mri_2d/growth.py [--vpmhd BIN] [--schemes vp,direct,cg]
        [--resolution 64] [--layers 0] [--eps 1e-4] [--fit 0.25,1.0] [--out DIR] [--threads N]
        [--set Section.key=value ...]

Each scheme runs the scene seeded with the growing eigenmode only (Scene.perturbation = 0,
Scene.eps_p = EPS: its radial velocity amplitude), snapshots every 0.25; --layers L > 0 runs a
radially narrow box of L lattice layers (the channel mode does not depend on x). The rate is the
least-squares slope of ln |sum V B_x exp(-i k y)| over the --fit window (it ends at t = 1: on the
perfect lattice a grid-scale mode grows from round-off and reaches the channel mode near t = 1.5,
docs/shearing_box.md). Prints, per scheme,
    rate[scheme] = ... theory ... (error %) wall ... s
and writes growth.json and growth.png (ln amplitude against t, with the theory slope) to DIR.
"""

import argparse
import json
import os
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import mri_common as mc  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def run(vpmhd, scheme, args, directory):
    times = [0.25 * i for i in range(1, int(round(args.fit[1] / 0.25)) + 1)]
    sets = [f"MHD.scheme={scheme}", f"Scene.resolution={args.resolution}", f"Scene.slab_layers={args.layers}",
            "Scene.perturbation=0", f"Scene.eps_p={args.eps}", f"TimeIntegration.time_end={args.fit[1]}",
            f"Snapshots.directory={directory}", "Snapshots.times=[" + ",".join(f"{t:g}" for t in times) + "]"]
    cmd = [vpmhd, "run", "--scene", "mri_2d_netflux", "--quiet", "--overwrite"]
    if args.threads > 0:  # vpmhd's --threads takes a positive count; without it Runtime.threads (0: all cores)
        cmd += ["--threads", str(args.threads)]
    for s in sets + args.set:
        cmd += ["--set", s]
    t0 = time.time()
    subprocess.run(cmd, check=True)
    return time.time() - t0


def amplitudes(directory):
    t, a = [], []
    for f in mc.vpmhd_snap.snapshots(directory):
        s = mc.vpmhd_snap.load(f, fields=["Coordinates", "MagneticField", "Volume"])
        t.append(s["Time"])
        a.append(mc.channel_amplitude(s))
    return np.array(t), np.array(a)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vpmhd", default=os.path.join(HERE, "..", "..", "build", "vpmhd"))
    ap.add_argument("--schemes", default="vp,direct,cg")
    ap.add_argument("--resolution", type=int, default=64)
    ap.add_argument("--layers", type=int, default=0)
    ap.add_argument("--eps", type=float, default=1e-4)
    ap.add_argument("--fit", default="0.25,1.0")
    ap.add_argument("--threads", type=int, default=0, help="threads per run (default 0: all cores)")
    ap.add_argument("--out", default="output/mri_growth")
    ap.add_argument("--set", action="append", default=[], help="a parameter for every run, as vpmhd --set takes it")
    args = ap.parse_args(argv)
    args.fit = [float(v) for v in args.fit.split(",")]
    os.makedirs(args.out, exist_ok=True)
    theory = mc.theory_rate(8.0 * np.pi)
    result = {"theory": theory, "resolution": args.resolution, "layers": args.layers, "fit": args.fit}
    fig, ax = plt.subplots(figsize=(6, 4))
    for scheme in args.schemes.split(","):
        d = os.path.join(args.out, scheme)
        wall = run(args.vpmhd, scheme, args, d)
        t, a = amplitudes(d)
        sel = (t >= args.fit[0] - 1e-9) & (t <= args.fit[1] + 1e-9)
        rate = mc.fitted_rate(t[sel], a[sel])
        err = 100.0 * (rate / theory - 1.0)
        print(f"rate[{scheme}] = {rate:.4f} theory {theory:.4f} ({err:+.1f} %) wall {wall:.1f} s")
        result[scheme] = {"rate": rate, "error_percent": err, "wall_s": wall}
        ax.plot(t, np.log(a / a[0]), "o-", ms=3, label=f"{scheme}: {rate:.3f}")
    tt = np.linspace(0, args.fit[1], 2)
    ax.plot(tt, theory * tt, "k--", label=f"linear theory {theory:.3f}")
    ax.set_xlabel("t")
    ax.set_ylabel(r"$\ln |\hat B_x(k_z = 8\pi)| / |\hat B_x(0)|$")
    box = f"{args.resolution}x{args.layers}" if args.layers else f"{args.resolution}^2"
    ax.set_title(f"mri_2d_netflux, m = 4 channel mode, {box}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "growth.png"), dpi=120)
    with open(os.path.join(args.out, "growth.json"), "w") as fh:
        json.dump(result, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
