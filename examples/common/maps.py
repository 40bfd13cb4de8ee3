"""Helpers shared by the map plots (orszag_tang_2d, orszag_tang_3d, field_loop_2d): run labels,
snapshot picking, the mapped MHD fields, periodic ghost copies of particles for a triangulation
that covers the whole box, and tripcolor drawing on a box-framed axis.

Import it the way the plot scripts import vpmhd_snap (examples/common on sys.path):
    import maps
"""

import os
import sys

import matplotlib.tri as mtri
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vpmhd_snap  # noqa: E402

GAMMA = 5.0 / 3.0


def run_label(snap, directory):
    """e.g. 'vp-MFM' from the snapshot's parameters (the directory name when there are none)."""
    hydro = snap["params"].get("Hydro:scheme", "")
    mhd = snap["params"].get("MHD:scheme", "")
    if not hydro and not mhd:
        return os.path.basename(os.path.normpath(directory))
    return "-".join(p for p in (mhd if mhd != "none" else "", hydro.upper()) if p)


def unique_labels(labels, dirs):
    return [f"{lab} ({os.path.basename(os.path.normpath(d))})" if labels.count(lab) > 1 else lab
            for lab, d in zip(labels, dirs)]


def gamma_of(snap):
    try:
        return float(snap["params"]["Hydro:gamma"])
    except (KeyError, ValueError):
        return GAMMA


def snapshot_times(files):
    return np.array([vpmhd_snap.load(f, fields=[])["Time"] for f in files])


def nearest_snapshots(directory, files, times):
    """The file nearest each requested time (a note on stderr where it is not at that time)."""
    tsnap = snapshot_times(files)
    picks = []
    for t in times:
        k = int(np.argmin(np.abs(tsnap - t)))
        if abs(tsnap[k] - t) > 1e-3 * max(1.0, abs(t)):
            print(f"# {directory}: no snapshot at t = {t:g}; using t = {tsnap[k]:g}",
                  file=sys.stderr)
        picks.append(files[k])
    return picks


def mhd_fields(snap):
    """{'rho', 'P', 'B2' = |B|^2/2} per particle (P from the internal energy where the snapshot
    has no Pressure, B = 0 where it has no MagneticField)."""
    rho = snap["Density"]
    if "Pressure" in snap:
        P = snap["Pressure"]
    else:
        P = (gamma_of(snap) - 1.0) * rho * snap["InternalEnergy"]
    B = snap["MagneticField"] if "MagneticField" in snap else np.zeros((len(rho), 3))
    return {"rho": rho, "P": P, "B2": 0.5 * np.sum(B * B, axis=1)}


def with_periodic_ghosts(pos, box, values, margin=0.04):
    """Positions and values plus the periodic images within margin*box outside the box, so
    that a triangulation covers the whole box (clipped to it by the axis limits)."""
    m = margin * box
    pts, idx = [pos], [np.arange(len(pos))]
    for sx in (-1, 0, 1):
        for sy in (-1, 0, 1):
            if sx == 0 and sy == 0:
                continue
            shifted = pos + np.array([sx, sy]) * box
            sel = np.nonzero((shifted[:, 0] > -m[0]) & (shifted[:, 0] < box[0] + m[0])
                             & (shifted[:, 1] > -m[1]) & (shifted[:, 1] < box[1] + m[1]))[0]
            pts.append(shifted[sel])
            idx.append(sel)
    idx = np.concatenate(idx)
    return np.concatenate(pts), {k: v[idx] for k, v in values.items()}


def periodic_triangulation(pos, box, values, margin=0.04):
    """Triangulation of pos with its periodic ghosts, and {name: values with ghosts}."""
    gpos, gvalues = with_periodic_ghosts(pos, box, values, margin=margin)
    return mtri.Triangulation(gpos[:, 0], gpos[:, 1]), gvalues


def frame_box(ax, box):
    """Axis limits [0, box], equal aspect, no ticks."""
    ax.set_xlim(0, box[0])
    ax.set_ylim(0, box[1])
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def draw_map(ax, tri, values, cmap, vmin, vmax):
    """Gouraud tripcolor of values on tri (rasterized); the mappable, for a colour bar."""
    return ax.tripcolor(tri, values, shading="gouraud", cmap=cmap, vmin=vmin, vmax=vmax,
                        rasterized=True)
