#!/usr/bin/python3
"""kill -9 trials (docs/user_guide.md, "Restarts"): a run is killed with SIGKILL at the places
where a kill does the most harm (VPMHD_KILL_AT, src/core/failpoint.hpp) and at seeded random
moments, recovered the way a user would (`vpmhd restart DIR` when a checkpoint exists, else the
run again with --overwrite), killed again, and so on until it ends. Each time:
  - after a kill, no file under a final name is truncated: every snapshot reads in full, every
    checkpoint passes `vpmhd info` (its checksum), restart/latest names a checkpoint that exists;
  - at the end, the snapshots and statistics rows (but the wall-clock column) are bitwise those
    of an uninterrupted run, and no temporary is left.
Exit status 0 when every trial holds; the summary line counts trials and kills."""
import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

SETS = [
    "Scene.resolution=24", "MHD.scheme=vp", "TimeIntegration.global_step=false",
    "TimeIntegration.time_end=0.3", "Snapshots.times=[0.05, 0.1, 0.15, 0.2, 0.25]",
    "Restarts.enabled=true", "Restarts.delta_steps=7", "Statistics.progress=false",
]
WALL_COLUMN = 14  # statistics.csv's wall_ms


def command(args, out):
    sets = SETS + [f"Snapshots.directory={out}"]
    return [args.vpmhd, "run", "--scene", "orszag_tang_2d", "--quiet"] + \
        sum((["--set", s] for s in sets), [])


def launch(cmd, kill_at=None, threads=1):
    env = dict(os.environ)
    env.pop("VPMHD_KILL_AT", None)
    if kill_at:
        env["VPMHD_KILL_AT"] = kill_at
    return subprocess.Popen(cmd + ["--threads", str(threads)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def has_checkpoint(out):
    return os.path.isfile(os.path.join(out, "restart", "latest"))


def next_command(args, out):
    """How a user continues: from the checkpoint if there is one, else from the start."""
    if has_checkpoint(out):
        return [args.vpmhd, "restart", out, "--quiet"]
    return command(args, out) + ["--overwrite"]


def final_files_whole(args, out):
    """Every file under a final name is complete; returns the problems found."""
    bad = []
    for root, _, files in os.walk(out):
        for f in files:
            path = os.path.join(root, f)
            if f.endswith(".hdf5"):
                try:
                    with h5py.File(path, "r") as h:
                        for d in h["PartType0"].values():
                            d[()]
                except Exception as e:  # noqa: BLE001 - any failure to read is the finding
                    bad.append(f"{path}: unreadable ({e})")
            elif f.endswith(".h5"):
                r = subprocess.run([args.vpmhd, "info", path], capture_output=True, text=True)
                if r.returncode != 0:
                    bad.append(f"{path}: vpmhd info exit {r.returncode}: {r.stderr.strip()}")
    latest = os.path.join(out, "restart", "latest")
    if os.path.isfile(latest):
        name = open(latest).read().strip()
        if not os.path.isfile(os.path.join(out, "restart", name)):
            bad.append(f"{latest} names {name}, which does not exist")
    return bad


def snapshot_data(path):
    with h5py.File(path, "r") as h:
        data = {k: v[()] for k, v in h["PartType0"].items()}
        data["Header/Time"] = np.array(h["Header"].attrs["Time"])
    return data


def stats_rows(out):
    rows = []
    for line in open(os.path.join(out, "statistics.csv")):
        cols = line.rstrip("\n").split(",")
        rows.append(cols[:WALL_COLUMN] + cols[WALL_COLUMN + 1:])
    return rows


def compare(ref, out):
    """Differences between a recovered run and the uninterrupted one (empty: bitwise equal)."""
    diffs = []
    names = sorted(f for f in os.listdir(ref) if f.endswith(".hdf5"))
    got = sorted(f for f in os.listdir(out) if f.endswith(".hdf5"))
    if names != got:
        return [f"snapshots {got} instead of {names}"]
    for n in names:
        a, b = snapshot_data(os.path.join(ref, n)), snapshot_data(os.path.join(out, n))
        for k in a:
            if k not in b or a[k].dtype != b[k].dtype or not np.array_equal(a[k], b[k]):
                diffs.append(f"{n}: {k} differs")
    if stats_rows(ref) != stats_rows(out):
        diffs.append("statistics.csv rows differ")
    for root, _, files in os.walk(out):
        diffs += [f"temporary left: {os.path.join(root, f)}" for f in files if f.endswith(".tmp")]
    return diffs


def trial(args, ref, out, kills, rng_threads):
    """Runs to the end, killing at each of `kills` in turn (a failpoint 'place:n' or a delay in
    seconds); returns (number of kills that landed, problems)."""
    shutil.rmtree(out, ignore_errors=True)
    cmd, landed, problems = command(args, out), 0, []
    for k in kills + [None]:
        threads = rng_threads()
        p = launch(cmd, kill_at=k if isinstance(k, str) else None, threads=threads)
        if isinstance(k, float):
            time.sleep(k)
            p.send_signal(signal.SIGKILL)
        _, err = p.communicate(timeout=300)
        if p.returncode == -signal.SIGKILL:
            landed += 1
            problems += [f"after kill {k}: {b}" for b in final_files_whole(args, out)]
        elif p.returncode != 0:
            return landed, problems + [f"{' '.join(cmd[:3])} (kill {k}) exit {p.returncode}: {err.decode().strip()}"]
        else:
            break  # the run ended before the kill
        cmd = next_command(args, out)
    return landed, problems + compare(ref, out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vpmhd", required=True)
    ap.add_argument("--work", required=True, help="scratch directory (emptied)")
    ap.add_argument("--timed", type=int, default=4, help="trials killed at random moments")
    ap.add_argument("--seed", type=int, default=12)
    args = ap.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    ref = os.path.join(args.work, "uninterrupted")
    t0 = time.time()
    p = launch(command(args, ref))
    _, err = p.communicate(timeout=300)
    if p.returncode != 0:
        sys.exit(f"kill_trials: the uninterrupted run failed: {err.decode().strip()}")
    wall = time.time() - t0
    rng = random.Random(args.seed)
    threads = lambda: rng.choice([1, 2])  # noqa: E731 - the restarts alternate thread counts
    trials = [
        ["start:1"],                     # before the first step: no checkpoint, run again
        ["step:3"],                      # mid-step before the first checkpoint
        ["step:20"],                     # mid-step between checkpoints
        ["snapshot:2"],                  # half-written snapshot (the first after the initial one)
        ["checkpoint:2"],                # half-written checkpoint
        ["publish:2"],                   # checkpoint renamed, restart/latest not yet updated
        ["step:9", "checkpoint:1", "snapshot:2", "publish:1", "step:5"],  # killed again and again
    ]
    trials += [[rng.uniform(0.05, 1.0) * wall for _ in range(rng.randint(1, 3))] for _ in range(args.timed)]
    total_kills, failed = 0, 0
    for n, kills in enumerate(trials):
        landed, problems = trial(args, ref, os.path.join(args.work, f"trial{n}"), kills, threads)
        armed = sum(isinstance(k, str) for k in kills)
        if landed < armed:  # a place never reached tests nothing
            problems.append(f"only {landed} of the {armed} failpoint kills landed")
        total_kills += landed
        status = "identical" if not problems else "FAILED"
        failed += bool(problems)
        print(f"trial {n}: kills {['%.3fs' % k if isinstance(k, float) else k for k in kills]}, "
              f"{landed} landed: {status}")
        for pr in problems:
            print("   ", pr)
    print(f"kill_trials: {len(trials)} trials, {total_kills} kills landed, {failed} failed "
          f"(uninterrupted run {wall:.2f} s)")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
