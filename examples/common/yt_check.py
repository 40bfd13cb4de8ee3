#!/usr/bin/python3
"""Check that yt (4.x, gadget_hdf5 frontend) reads a vpmhd snapshot: load it and draw a
SlicePlot of ("gas", "density") along z.

    /usr/bin/python3 examples/common/yt_check.py SNAPSHOT OUT.png

Code units are loaded as cgs (unit_base length 1 cm, velocity 1 cm/s, mass 1 g). The
bounding box comes from /Header BoxSize; for 1D and 2D snapshots (z = 0) the z range is a
slab [-Lx/2, Lx/2] containing z = 0 (in 1D likewise in y). Exits non-zero on failure.
Needs yt (Debian: apt-get install python3-yt).
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    snap, out = argv
    try:
        import h5py
        import numpy as np
        import yt
    except ImportError as e:
        print(f"yt_check: {e} (install python3-yt)", file=sys.stderr)
        return 2
    try:
        with h5py.File(snap, "r") as f:
            header = f["Header"].attrs
            box = np.atleast_1d(np.asarray(header["BoxSize"], dtype=float))
            if box.size == 1:
                box = np.repeat(box, 3)
            dim = int(header.get("Dimension", 3))
        lx = float(box[0])
        bbox = [[0.0, lx], [0.0, float(box[1])], [0.0, float(box[2])]]
        if dim < 3:  # particles sit at z = 0: a slab that contains it
            bbox[2] = [-0.5 * lx, 0.5 * lx]
        if dim < 2:
            bbox[1] = [-0.5 * lx, 0.5 * lx]
        yt.set_log_level(40)
        ds = yt.load(
            snap,
            unit_base={"length": (1.0, "cm"), "velocity": (1.0, "cm/s"), "mass": (1.0, "g")},
            bounding_box=bbox,
        )
        ad = ds.all_data()
        rho = ad["gas", "density"]
        n = len(rho)
        print(f"yt: {type(ds).__name__}  N = {n}  t = {float(ds.current_time):g}  "
              f"density in [{float(rho.min()):.4g}, {float(rho.max()):.4g}] {rho.units}")
        if n == 0:
            raise RuntimeError("no gas particles")
        centre = [0.5 * lx, 0.5 * float(box[1]), 0.0 if dim < 3 else 0.5 * float(box[2])]
        if dim < 2:
            centre[1] = 0.0
        p = yt.SlicePlot(ds, "z", ("gas", "density"), center=centre)
        saved = p.save(out)
        if not os.path.isfile(out):
            raise RuntimeError(f"SlicePlot.save wrote {saved}, not {out}")
        print(f"wrote {out}")
    except Exception as e:  # noqa: BLE001 -- any failure is a failed check
        print(f"yt_check: {snap}: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
