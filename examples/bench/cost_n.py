#!/usr/bin/python3
"""Benchmark (not a test): cost per particle update against the particle number, one thread,
orszag_tang_2d from 32^2 to 1024^2 and orszag_tang_3d from 16^3 to 128^3, for the given MHD
schemes (MFM), with the memory per particle both as the run's own estimate (timesteps.txt,
"B/particle") and as the process's peak resident size over N. Steps only: the start-up (cells,
first evaluations) is excluded from the time per update, as in bench.py.

  /usr/bin/python3 examples/bench/cost_n.py [--vpmhd build/vpmhd] [--schemes direct,vp] [--quick]
      [--out cost_n.json]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))


def run(vpmhd, scene, res, scheme, steps):
    with tempfile.TemporaryDirectory() as d:
        cmd = [vpmhd, "run", "--scene", scene, "--quiet", "--threads", "1", "--set", f"Scene.resolution={res}",
               "--set", f"MHD.scheme={scheme}", "--set", f"TimeIntegration.max_steps={steps}",
               "--set", f"Snapshots.directory={d}", "--set", "Snapshots.times=[]",
               "--set", "Snapshots.write_initial=false", "--set", "Snapshots.write_final=false"]
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
        _, status, usage = os.wait4(proc.pid, 0)
        if status != 0:
            sys.exit(f"{' '.join(cmd)}: exit status {status}")
        rows = [l.split(",") for l in open(os.path.join(d, "statistics.csv")).read().strip().splitlines()[1:]]
        last = open(os.path.join(d, "timesteps.txt")).read().strip().splitlines()[-1]
        bpp = int(re.search(r"(\d+) B/particle", last).group(1))
        n = res ** (2 if scene.endswith("2d") else 3)
        wall = sum(float(r[14]) for r in rows) / 1e3
        updates = sum(int(r[3]) for r in rows)
        return {"scene": scene, "resolution": res, "particles": n, "scheme": scheme, "steps": len(rows),
                "us_per_update": 1e6 * wall / updates, "bytes_per_particle": bpp,
                "peak_rss_bytes_per_particle": usage.ru_maxrss * 1024.0 / n}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vpmhd", default=os.path.join(here, "..", "..", "build", "vpmhd"))
    ap.add_argument("--schemes", default="direct,vp")
    ap.add_argument("--quick", action="store_true", help="up to 256^2 and 32^3")
    ap.add_argument("--out", default="cost_n.json")
    a = ap.parse_args()
    sizes = [("orszag_tang_2d", r) for r in (32, 64, 128, 256, 512, 1024)]
    sizes += [("orszag_tang_3d", r) for r in (16, 32, 64, 128)]
    if a.quick:
        sizes = [s for s in sizes if s[1] <= (256 if s[0].endswith("2d") else 32)]
    out = []
    print(f"{'scene':16} {'N':>9} {'scheme':7} {'steps':>5} {'us/update':>10} {'B/particle':>10} {'peak RSS B/particle':>20}")
    for scene, res in sizes:
        n = res ** (2 if scene.endswith("2d") else 3)
        steps = max(2, min(20, int(2e6 / n)))
        for scheme in a.schemes.split(","):
            r = run(a.vpmhd, scene, res, scheme, steps)
            out.append(r)
            print(f"{scene:16} {n:9d} {scheme:7} {r['steps']:5d} {r['us_per_update']:10.2f} {r['bytes_per_particle']:10d} "
                  f"{r['peak_rss_bytes_per_particle']:20.0f}", flush=True)
    with open(a.out + ".tmp", "w") as fh:
        json.dump(out, fh, indent=1)
    os.replace(a.out + ".tmp", a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
