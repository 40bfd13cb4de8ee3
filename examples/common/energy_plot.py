#!/usr/bin/python3
"""Energies and div B against time from statistics.csv, one line per run.

    /usr/bin/python3 examples/common/energy_plot.py OUTPUT_DIR [OUTPUT_DIR2 ...] [--labels a,b]
        [--out PNG]

Panels: e_kin, e_therm, e_mag, the relative change of e_total ((E - E0) / |E0|), and the max
and mean of h|div B|/|B| (log scale). Prints, for each run,
    dE_rel_end[label] = ...    (e_total(end) - e_total(0)) / |e_total(0)|
    dE_rel_max[label] = ...    max over the run of |e_total - e_total(0)| / |e_total(0)|
    divb_max_max[label] = ...  largest divb_max of the run
    divb_mean_end[label] = ... divb_mean of the last row
    wall_s[label] = ...        summed wall_ms / 1000
"""

import argparse
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vpmhd_snap  # noqa: E402

COLOURS = ["0.3", "tab:blue", "tab:purple", "tab:red", "tab:green", "tab:orange",
           "tab:brown", "tab:cyan", "tab:olive", "tab:pink"]


def _scheme_from_yaml(path):
    """{'Hydro': 'mfm', 'MHD': 'vp'} from used_parameters.yml (a minimal reader)."""
    found, section = {}, None
    with open(path) as fh:
        for line in fh:
            line = line.split("#", 1)[0].rstrip()
            if not line:
                continue
            m = re.match(r"^(\w+):\s*$", line)
            if m:
                section = m.group(1)
                continue
            m = re.match(r"^\s+scheme:\s*(\S+)", line)
            if m and section in ("Hydro", "MHD"):
                found[section] = m.group(1).strip("\"'")
    return found


def run_label(directory):
    """e.g. 'vp-MFM', from used_parameters.yml or the first snapshot (else the folder name)."""
    schemes = {}
    yml = os.path.join(directory, "used_parameters.yml")
    try:
        if os.path.isfile(yml):
            schemes = _scheme_from_yaml(yml)
        else:
            files = vpmhd_snap.snapshots(directory)
            if files:
                p = vpmhd_snap.load(files[0], fields=[])["params"]
                schemes = {"Hydro": p.get("Hydro:scheme", ""), "MHD": p.get("MHD:scheme", "")}
    except (OSError, ValueError, KeyError):
        schemes = {}
    hydro, mhd = schemes.get("Hydro", ""), schemes.get("MHD", "")
    if not hydro and not mhd:
        return os.path.basename(os.path.normpath(directory))
    return "-".join(p for p in (mhd if mhd != "none" else "", hydro.upper()) if p)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("output_dirs", nargs="+", metavar="OUTPUT_DIR")
    ap.add_argument("--labels", help="comma-separated run labels (default: from the parameters)")
    ap.add_argument("--out", help="PNG to write (default OUTPUT_DIR/energy.png)")
    args = ap.parse_args(argv)

    labels = args.labels.split(",") if args.labels else None
    if labels is not None and len(labels) != len(args.output_dirs):
        print(f"--labels has {len(labels)} names for {len(args.output_dirs)} runs",
              file=sys.stderr)
        return 2
    runs = []
    for d in args.output_dirs:
        path = d if os.path.isfile(d) else os.path.join(d, "statistics.csv")
        if not os.path.isfile(path):
            print(f"{d}: no statistics.csv", file=sys.stderr)
            return 1
        try:
            st = vpmhd_snap.read_statistics(path)
        except ValueError as exc:
            print(f"{path}: {exc}", file=sys.stderr)
            return 1
        if "time" not in st or len(st["time"]) == 0:
            print(f"{path}: no rows", file=sys.stderr)
            return 1
        runs.append((d, st))
    if labels is None:
        labels = [run_label(d if os.path.isdir(d) else os.path.dirname(d)) for d, _ in runs]
        labels = [f"{lab} ({os.path.basename(os.path.normpath(d))})" if labels.count(lab) > 1
                  else lab for lab, (d, _) in zip(labels, runs)]

    fig, axes = plt.subplots(2, 3, figsize=(14, 7.5), sharex=True)
    ax_kin, ax_th, ax_mag, ax_tot, ax_dmax, ax_dmean = axes.flat
    log_used = {ax_dmax: False, ax_dmean: False}
    for k, ((d, st), label) in enumerate(zip(runs, labels)):
        c = COLOURS[k % len(COLOURS)]
        t = st["time"]
        kw = dict(color=c, lw=1.2, label=label)
        for ax, col in ((ax_kin, "e_kin"), (ax_th, "e_therm"), (ax_mag, "e_mag")):
            if col in st:
                ax.plot(t, st[col], **kw)
        e = st["e_total"]
        e0 = e[0] if e[0] != 0 else 1.0
        rel = (e - e[0]) / abs(e0)
        ax_tot.plot(t, rel, **kw)
        for ax, col in ((ax_dmax, "divb_max"), (ax_dmean, "divb_mean")):
            if col not in st:
                continue
            y = np.asarray(st[col], dtype=float)
            pos = y > 0
            if np.any(pos):
                ax.plot(t[pos], y[pos], **kw)
                log_used[ax] = True
        wall = float(np.sum(st["wall_ms"])) / 1000.0 if "wall_ms" in st else float("nan")
        nums = {
            "dE_rel_end": float(rel[-1]),
            "dE_rel_max": float(np.max(np.abs(rel))),
            "divb_max_max": float(np.max(st["divb_max"])) if "divb_max" in st else float("nan"),
            "divb_mean_end": float(st["divb_mean"][-1]) if "divb_mean" in st else float("nan"),
            "wall_s": wall,
        }
        for key, v in nums.items():
            print(f"{key}[{label}] = {v:.6e}")
        print(f"# {label}: {len(t)} rows, t = {t[0]:g} .. {t[-1]:g}, dir = {d}")

    for ax, title in ((ax_kin, r"$E_{\rm kin}$"), (ax_th, r"$E_{\rm therm}$"),
                      (ax_mag, r"$E_{\rm mag}$"),
                      (ax_tot, r"$(E_{\rm tot} - E_{\rm tot,0}) / |E_{\rm tot,0}|$"),
                      (ax_dmax, r"max $h|\nabla\cdot B|/|B|$"),
                      (ax_dmean, r"mean $h|\nabla\cdot B|/|B|$")):
        ax.set_title(title, fontsize=10)
    for ax, used in log_used.items():
        if used:
            ax.set_yscale("log")
        else:
            ax.text(0.5, 0.5, "div B = 0 (or not recorded)", transform=ax.transAxes,
                    ha="center", va="center", color="0.4")
    ax_tot.axhline(0.0, color="k", lw=0.6)
    for ax in axes[1]:
        ax.set_xlabel("t")
    ax_kin.legend(loc="best", fontsize=8)
    fig.tight_layout()
    first = args.output_dirs[0]
    out = args.out or os.path.join(first if os.path.isdir(first) else os.path.dirname(first),
                                   "energy.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
