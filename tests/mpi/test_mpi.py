#!/usr/bin/python3
"""Runs on several ranks against one rank (ctest label `mpi`, docs/parallel.md).

Each case runs vpmhd without mpirun on one rank and two threads, and under mpirun on 2 and 3
ranks of one thread each, then asserts:
  identity      orszag_tang_2d 64^2, 20 individual steps, one MHD scheme, MFM and MFV: every
                snapshot dataset bitwise equal after sorting by ParticleIDs, statistics.csv equal
                but for its wall-clock column, the same datasets and types (the snapshot layout);
  conservation  sedov_2d 48^2, 60 steps of strongly mixed bins (the limiter wakes particles):
                mass, momentum and energy over 3 ranks conserved to round-off, as on one rank;
  migration     a uniform flow at an angle, 100 steps on 16 top cells: particles travel several
                cells (so they change rank), every ParticleID exists exactly once, results equal,
                also when METIS repartitions on the measured costs at every rebuild it may;
  restart       checkpoints per rank: a 2-rank run killed (SIGKILL) after its second checkpoint and
                restarted on 2 ranks ends bitwise as the uninterrupted 1-rank run; a restart on
                another rank count is refused with exit status 2;
  ics           an IC file (a vpmhd snapshot with its rows shuffled) read in parts, each rank its own
                rows: 10 individual steps on 3 ranks bitwise the 1-rank run; a defect in the last
                rank's rows, positions and IDs repeated across parts, two defects in two passes
                over different parts, and a read error in one part only give on 3 ranks the exit
                status and the one error line one rank gives (and no hang);
  errors        a bad parameter under mpirun: exit status 2 and one error line, not one per rank;
                a task that fails inside a step ends the job with the rank named, without a hang.
"""
import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("case")
ap.add_argument("--vpmhd", required=True)
ap.add_argument("--mpirun", default="mpirun")
ap.add_argument("--scheme", default="vp")
args = ap.parse_args()

work = tempfile.mkdtemp(prefix="vpmhd_mpi_")
failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


def mpirun(np_):
    cmd = [args.mpirun, "--oversubscribe", "-np", str(np_)]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd


def run(name, ranks, sets, threads=None, env=None, expect=0):
    out = os.path.join(work, name)
    scene = [s.split("=", 1)[1] for s in sets if s.startswith("Scene.name=")][0]
    sets = [s for s in sets if not s.startswith("Scene.name=")]
    cmd = ([] if ranks == 1 else mpirun(ranks)) + [args.vpmhd, "run", "--scene", scene, "--quiet", "--overwrite"]
    cmd += ["--threads", str(threads if threads else (2 if ranks == 1 else 1))]
    for s in sets + [f'Snapshots.directory="{out}"']:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=env)
    if (p.returncode == 0) != (expect == 0):
        print(p.stdout[-2000:], p.stderr[-2000:])
    check((p.returncode == 0) == (expect == 0), f"{name}: exit status {p.returncode}")
    return out


def snapshots(d):
    return sorted(f for f in os.listdir(d) if f.startswith("snapshot_") and f.endswith(".hdf5"))


def same_snapshot(a, b, what):
    with h5py.File(a) as fa, h5py.File(b) as fb:
        ga, gb = fa["PartType0"], fb["PartType0"]
        check(sorted(ga) == sorted(gb), f"{what}: the same datasets")
        ia, ib = np.argsort(ga["ParticleIDs"][:]), np.argsort(gb["ParticleIDs"][:])
        differ = []
        for k in ga:
            if k not in gb:
                continue
            x, y = ga[k][:], gb[k][:]
            if x.dtype != y.dtype or x.shape != y.shape or not np.array_equal(x[ia], y[ib], equal_nan=True):
                differ.append(k)
        check(not differ, f"{what}: {len(ga)} datasets bitwise equal after sorting by ParticleIDs" +
              (f" (differ: {differ})" if differ else ""))
        check(fa["Header"].attrs["NumPart_Total"][0] == fb["Header"].attrs["NumPart_Total"][0],
              f"{what}: the same particle count in the header")


def stats_rows(d):
    rows = list(csv.reader(open(os.path.join(d, "statistics.csv"))))
    wall = rows[0].index("wall_ms")
    return [r[:wall] + r[wall + 1:] for r in rows]


def compare_runs(base, other, what):
    sa, sb = snapshots(base), snapshots(other)
    check(sa == sb and len(sa) > 0, f"{what}: the same snapshots {sa}")
    for s in sa:
        if s in sb:
            same_snapshot(os.path.join(base, s), os.path.join(other, s), f"{what} {s}")
    check(stats_rows(base) == stats_rows(other), f"{what}: statistics.csv equal but for wall_ms")


def header_line(d, ranks, threads):
    line = f"# ranks: {ranks}, threads per rank: {threads}"
    check(line in open(os.path.join(d, "timesteps.txt")).read(), f"{d}: timesteps.txt says '{line}'")


if args.case == "identity":
    for hydro in ("mfm", "mfv"):
        sets = ["Scene.name=orszag_tang_2d", "Scene.resolution=64", "TimeIntegration.max_steps=20",
                "TimeIntegration.global_step=false", f"MHD.scheme={args.scheme}", f"Hydro.scheme={hydro}"]
        tag = f"{args.scheme}-{hydro}"
        base = run(f"{tag}-r1t2", 1, sets)
        for ranks in (2, 3):
            other = run(f"{tag}-r{ranks}t1", ranks, sets)
            compare_runs(base, other, f"{tag}: {ranks} ranks x 1 thread against 1 rank x 2 threads")
            header_line(other, ranks, 1)
        # The bins did mix: otherwise this would not test individual steps.
        bins = [tuple(l.split()[3:5]) for l in open(os.path.join(base, "timesteps.txt")) if l[0].isdigit()]
        check(any(a != b for a, b in bins), f"{tag}: steps with more than one bin active ({len(bins)} steps)")
    if args.scheme == "vp":  # the compensated sums: each rank folds its own particles' sums
        sets = ["Scene.name=orszag_tang_2d", "Scene.resolution=64", "TimeIntegration.max_steps=20",
                "MHD.scheme=vp", "Hydro.scheme=mfv", "Runtime.order_independent_sums=true"]
        base = run("vp-sums-r1t2", 1, sets)
        compare_runs(base, run("vp-sums-r2t1", 2, sets), "vp-mfv, order-independent sums: 2 ranks against 1")

elif args.case == "conservation":
    sets = ["Scene.name=sedov_2d", "Scene.resolution=48", "TimeIntegration.max_steps=60"]
    base = run("sedov-r1t2", 1, sets)
    other = run("sedov-r3t1", 3, sets)
    rows = list(csv.DictReader(open(os.path.join(other, "statistics.csv"))))
    m = np.array([float(r["mass"]) for r in rows])
    e = np.array([float(r["e_total"]) for r in rows])
    p = np.array([[float(r[f"momentum_{c}"]) for c in "xy"] for r in rows])
    # Each step adds and removes every face exchange exactly; what remains is the rounding of
    # sums of ~2300 terms of size ~1: a few 1e-16 per step, 60 steps.
    check(np.max(np.abs(m - m[0])) / m[0] <= 1e-14, f"mass over 3 ranks: drift {np.max(np.abs(m - m[0])) / m[0]:.2e}")
    check(np.max(np.abs(e - e[0])) / e[0] <= 1e-13, f"energy over 3 ranks: drift {np.max(np.abs(e - e[0])) / e[0]:.2e}")
    check(np.max(np.abs(p)) <= 1e-14, f"momentum over 3 ranks: max |p| {np.max(np.abs(p)):.2e} (starts at 0)")
    bins = [int(l.split()[4]) - int(l.split()[3]) for l in open(os.path.join(other, "timesteps.txt")) if l[0].isdigit()]
    check(max(bins) >= 3, f"sedov: up to {max(bins)} bins apart in one step")
    compare_runs(base, other, "sedov: 3 ranks against 1")

elif args.case == "migration":
    sets = ["Scene.name=uniform", "Scene.resolution=32", "Scene.velocity=[1.3, 0.7]", "Runtime.task_size=64",
            "TimeIntegration.max_steps=100", "TimeIntegration.time_end=100"]
    base = run("flow-r1t2", 1, sets)
    other = run("flow-r3t1", 3, sets)
    compare_runs(base, other, "uniform flow: 3 ranks against 1")
    moved = run("flow-r3t1-rebalanced", 3, sets + ["Runtime.rebalance_every=10", "Runtime.rebalance_threshold=0"])
    compare_runs(base, moved, "uniform flow, repartitioned: 3 ranks against 1")
    log = open(os.path.join(moved, "timesteps.txt")).read()
    n = int(log.split("repartitions ")[1].split(";")[0]) if "repartitions " in log else 0
    check(n >= 2, f"METIS repartitioned {n} times in 100 steps")
    with h5py.File(os.path.join(other, snapshots(other)[-1])) as f:
        ids = f["PartType0/ParticleIDs"][:]
        t = f["Header"].attrs["Time"]
    check(len(ids) == 1024 and len(np.unique(ids)) == 1024, f"every ParticleID once: {len(np.unique(ids))} of {len(ids)}")
    # 16 top cells of width 1/4: the flow carries every particle across 3 of them along x.
    check(1.3 * t > 3 * 0.25, f"particles travelled {1.3 * t:.2f} along x, 3 cells or more")

elif args.case == "restart":
    sets = ["Scene.name=orszag_tang_2d", "Scene.resolution=64", "TimeIntegration.max_steps=40",
            "TimeIntegration.global_step=false", "MHD.scheme=vp", "Restarts.enabled=true", "Restarts.delta_steps=10"]
    base = run("ckpt-r1t2", 1, sets)
    env = dict(os.environ, VPMHD_KILL_AT="step:25")
    cut = run("ckpt-r2t1", 2, sets, env=env, expect=1)
    parts = sorted(os.listdir(os.path.join(cut, "restart")))
    check("checkpoint_0002.h5" in parts and "checkpoint_0002.h5.rank1" in parts,
          f"a checkpoint part per rank: {parts}")
    p = subprocess.run([args.vpmhd, "restart", cut, "--quiet"], capture_output=True, text=True, timeout=120)
    check(p.returncode == 2 and "written by 2 ranks" in p.stderr,
          f"restart on 1 rank of a 2-rank checkpoint: exit {p.returncode}, {p.stderr.strip()[:120]}")
    p = subprocess.run(mpirun(2) + [args.vpmhd, "restart", cut, "--quiet", "--threads", "1"], capture_output=True,
                       text=True, timeout=600)
    if p.returncode:
        print(p.stdout[-2000:], p.stderr[-2000:])
    check(p.returncode == 0, f"restart on 2 ranks: exit status {p.returncode}")
    compare_runs(base, cut, "killed at step 25, restarted from step 20 on 2 ranks, against 1 rank uninterrupted")

elif args.case == "ics":
    first = run("ic-source", 1, ["Scene.name=orszag_tang_2d", "Scene.resolution=32", "MHD.scheme=vp",
                                 "TimeIntegration.max_steps=1", "Snapshots.times=[0.0]"])
    rng = np.random.default_rng(7)

    def ic_with(name, change=None):
        path = os.path.join(work, name + ".hdf5")
        with h5py.File(os.path.join(first, "snapshot_0000.hdf5")) as src, h5py.File(path, "w") as dst:
            src.copy("Header", dst)
            order = rng.permutation(src["Header"].attrs["NumPart_Total"][0])
            g = dst.create_group("PartType0")
            for k in ("Coordinates", "Velocities", "Masses", "Density", "InternalEnergy", "MagneticField",
                      "VectorPotential", "ParticleIDs"):
                g[k] = src["PartType0/" + k][:][order]
            if change:
                change(g)
        return path

    sets = ["Scene.name=ic_file", "MHD.scheme=vp", "TimeIntegration.global_step=false", "TimeIntegration.max_steps=10",
            "TimeIntegration.time_end=0.5"]
    good = ic_with("good")
    base = run("ic-r1t2", 1, sets + [f'Scene.ic_file="{good}"'])
    other = run("ic-r3t1", 3, sets + [f'Scene.ic_file="{good}"'])
    compare_runs(base, other, "IC file read in parts: 3 ranks against 1")

    def set_row(name, k, v):
        def f(g):
            a = g[name][:]
            a[k] = v(a)
            g[name][...] = a
        return f

    def two_defects(g):  # a sign on rank 0's rows, a non-finite value on the last rank's
        m = g["Masses"][:]
        m[1], m[-1] = -1.0, np.nan
        g["Masses"][...] = m

    big = 2**53 + 1  # not a double: the message must print it exactly

    def big_ids(g):
        ids = np.arange(big, big + len(g["ParticleIDs"]), dtype=np.uint64)
        ids[-2] = ids[1]
        del g["ParticleIDs"]
        g["ParticleIDs"] = ids

    def beyond_int64(g):  # a read error in the last rank's rows only
        ids = g["ParticleIDs"][:].astype(np.uint64)
        ids[-1] = 2**63 + 5
        del g["ParticleIDs"]
        g["ParticleIDs"] = ids

    defects = {"negative density in the last rank's rows": set_row("Density", -3, lambda a: -1.0),
               "a position repeated across parts": set_row("Coordinates", -1, lambda a: a[0]),
               "an ID repeated across parts": set_row("ParticleIDs", -2, lambda a: a[1]),
               "a negative mass before a non-finite one": two_defects,
               "a repeated ID above 2^53": big_ids,
               "an ID beyond int64 in the last rank's rows": beyond_int64}
    for what, change in defects.items():
        path = ic_with(what.replace(" ", "_").replace("'", ""), change)
        out = []
        for ranks in (1, 3):
            cmd = ([] if ranks == 1 else mpirun(3)) + [args.vpmhd, "run", "--scene", "ic_file", "--quiet", "--threads", "1"]
            for s_ in sets[1:] + [f'Scene.ic_file="{path}"', f'Snapshots.directory="{os.path.join(work, "bad")}"']:
                cmd += ["--set", s_]
            try:
                p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
                out.append((p.returncode, [l for l in p.stderr.splitlines() if "Scene.ic_file" in l]))
            except subprocess.TimeoutExpired:
                out.append((None, ["hung"]))
        check(out[0][0] == 2 and out[1][0] == 2, f"{what}: exit status {out[0][0]} on 1 rank, {out[1][0]} on 3")
        check(len(out[1][1]) == 1 and out[1][1] == out[0][1],
              f"{what}: the same one line on 3 ranks as on 1: {out[1][1]} / {out[0][1]}")
        if what == "a repeated ID above 2^53":
            check(str(big + 1) in out[0][1][0], f"{what}: the ID printed exactly ({big + 1})")

elif args.case == "errors":
    cmd = mpirun(2) + [args.vpmhd, "run", "--scene", "orszag_tang_2d", "--set", "Hydro.scheme=sph"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    lines = [l for l in p.stderr.splitlines() if "Hydro.scheme" in l]
    check(p.returncode == 2, f"bad parameter under mpirun: exit status {p.returncode}")
    check(len(lines) == 1, f"one error line, not one per rank: {lines}")
    # A failure inside a step's task ends the job instead of leaving the other ranks waiting.
    cmd = mpirun(2) + [args.vpmhd, "run", "--scene", "orszag_tang_2d", "--quiet", "--threads", "1", "--set",
                       "Scene.resolution=32", "--set", "Kernel.h_max_iterations=1", "--set",
                       f'Snapshots.directory="{os.path.join(work, "fails")}"']
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        ended, rc, err = True, p.returncode, p.stderr
    except subprocess.TimeoutExpired:
        ended, rc, err = False, None, ""
    check(ended and rc != 0, f"a task failing under mpirun ends the job: exit status {rc}")
    check("did not converge" in err and "rank " in err, "the failing rank names itself and the failure")
else:
    sys.exit(f"unknown case {args.case}")

shutil.rmtree(work, ignore_errors=True)
sys.exit(1 if failures else 0)
