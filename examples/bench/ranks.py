#!/usr/bin/python3
"""Ranks against threads on one node: 1 rank x 2 threads and 2 ranks x 1 thread on the same scene,
the step time of each, their ratio, the communication share (the run's own account in
timesteps.txt, and send/recv tasks from a dumped step), the halo traffic, and whether the two
runs' snapshots are bitwise equal. A benchmark, not a test: run it on an otherwise idle machine.

  /usr/bin/python3 examples/bench/ranks.py --vpmhd build/vpmhd [--scene orszag_tang_2d --res 256 --steps 20]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "common"))
import task_timeline  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--vpmhd", required=True)
ap.add_argument("--scene", default="orszag_tang_2d")
ap.add_argument("--res", type=int, default=256)
ap.add_argument("--steps", type=int, default=20)
ap.add_argument("--scheme", default="vp")
ap.add_argument("--mpirun", default="mpirun")
ap.add_argument("--out", default=None)
a = ap.parse_args()
work = a.out or tempfile.mkdtemp(prefix="vpmhd_ranks_")
dump_step = max(2, a.steps // 2)


def run(ranks, threads):
    d = os.path.join(work, f"r{ranks}t{threads}")
    cmd = [] if ranks == 1 else [a.mpirun, "--oversubscribe", "-np", str(ranks)] + \
        (["--allow-run-as-root"] if os.geteuid() == 0 else [])
    cmd += [a.vpmhd, "run", "--scene", a.scene, "--quiet", "--overwrite", "--threads", str(threads),
            "--dump-tasks", str(dump_step), "--set", f"Scene.resolution={a.res}", "--set",
            f"TimeIntegration.max_steps={a.steps}", "--set", f"MHD.scheme={a.scheme}", "--set",
            "Snapshots.write_initial=false", "--set", f'Snapshots.directory="{d}"']
    subprocess.run(cmd, check=True)
    log = open(os.path.join(d, "timesteps.txt")).read()
    rows = [l.split() for l in log.splitlines() if l and l[0].isdigit()]
    step_ms = np.array([float(r[6]) for r in rows])
    fin = re.search(r"# finished: .* in ([0-9.e+]+) s: .*\(([0-9.]+) us per update\)", log)
    comm = re.search(r"communication ([0-9.]+) % of the wall time on the busiest rank.*halo copies ([0-9.]+) per own "
                     r"particle, at most (\d+) peers; halo tasks sent (\d+) B in (\d+) messages", log)
    stem = os.path.join(d, f"tasks_step_{dump_step:06d}")
    m = task_timeline.analyse(task_timeline.load_tasks(stem + ".csv"), task_timeline.load_deps(stem + "_deps.csv"),
                              ranks * threads)
    return {"dir": d, "wall_s": float(fin.group(1)), "us_per_update": float(fin.group(2)),
            "median_step_ms": float(np.median(step_ms[1:])), "comm": comm.groups() if comm else None,
            "send_fraction": m["send_fraction"], "recv_wait_ms": m["recv_wait_ms"], "span_ms": m["span_ms"],
            "busy_fraction": m["busy_fraction"]}


def identical(d1, d2):
    f1 = sorted(f for f in os.listdir(d1) if f.endswith(".hdf5"))[-1]
    with h5py.File(os.path.join(d1, f1)) as x, h5py.File(os.path.join(d2, f1)) as y:
        gx, gy = x["PartType0"], y["PartType0"]
        ix, iy = np.argsort(gx["ParticleIDs"][:]), np.argsort(gy["ParticleIDs"][:])
        return all(np.array_equal(gx[k][:][ix], gy[k][:][iy]) for k in gx)


t = run(1, 2)
r = run(2, 1)
print(f"{a.scene} {a.res}, {a.scheme}, {a.steps} steps (dumped step {dump_step}); this machine, {os.cpu_count()} cores")
print(f"{'layout':<22}{'wall s':>9}{'us/update':>11}{'median step ms':>16}{'busy':>7}")
for name, x in (("1 rank x 2 threads", t), ("2 ranks x 1 thread", r)):
    print(f"{name:<22}{x['wall_s']:>9.2f}{x['us_per_update']:>11.2f}{x['median_step_ms']:>16.1f}"
          f"{100 * x['busy_fraction']:>6.0f}%")
print(f"ratio (2 ranks / 1 rank), median step: {r['median_step_ms'] / t['median_step_ms']:.3f}")
if r["comm"]:
    share, halo, peers, b, msgs = r["comm"]
    print(f"2 ranks: communication {share} % of the wall time on the busiest rank (exchanges between steps, the "
          f"end-of-step collective, packing); halo copies {halo} per own particle; {peers} peer(s); "
          f"{int(b) / 1e6:.2f} MB in {msgs} messages per step (in-step halo tasks)")
print(f"2 ranks, dumped step: send tasks {100 * r['send_fraction']:.1f} % of ranks x span "
      f"({r['span_ms']:.1f} ms); cells waiting for messages {r['recv_wait_ms']:.1f} ms summed")
print(f"snapshots bitwise identical: {identical(t['dir'], r['dir'])}")
