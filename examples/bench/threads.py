#!/usr/bin/python3
"""Benchmark (not a test): 1 -> 2 thread efficiency of whole runs (start-up and snapshots
included, as a user times them), for each scheme and both schedulers (Runtime.scheduler), on
orszag_tang_2d at 128^2 to t = 0.2 and 256^2 to t = 0.05. The runs of one repetition follow each
other (one thread, two on owner_queues, two on flow_graph), so machine drift between
repetitions does not enter a ratio. Efficiency = T1 / (2 T2), from the fastest run of each
configuration; the target is 0.95.

usage: threads.py [--vpmhd build/vpmhd] [--schemes direct,cg,vp] [--reps 3] [--out threads.json]
"""
import argparse, json, os, statistics, subprocess, tempfile, time

SIZES = [(128, 0.2), (256, 0.05)]
CONFIGS = [(1, "owner_queues"), (2, "owner_queues"), (2, "flow_graph")]


def wall(binary, res, t_end, scheme, threads, scheduler):
    with tempfile.TemporaryDirectory() as d:
        cmd = [binary, "run", "--scene", "orszag_tang_2d", "--quiet", "--threads", str(threads),
               "--set", f"Scene.resolution={res}", "--set", f"MHD.scheme={scheme}",
               "--set", f"TimeIntegration.time_end={t_end}", "--set", f"Runtime.scheduler={scheduler}",
               "--set", f"Snapshots.directory={d}/run"]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        return time.perf_counter() - t0


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("--vpmhd", default=os.path.join(here, "..", "..", "build", "vpmhd"))
    ap.add_argument("--schemes", default="direct,cg,vp")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--out", default="threads.json")
    a = ap.parse_args()
    rows = []
    for rep in range(a.reps):
        for res, t_end in SIZES:
            for scheme in a.schemes.split(","):
                w = {f"{t}T {s}": wall(a.vpmhd, res, t_end, scheme, t, s) for t, s in CONFIGS}
                rows.append({"rep": rep + 1, "resolution": res, "scheme": scheme, "wall_s": w,
                             "efficiency_owner_queues": w["1T owner_queues"] / (2 * w["2T owner_queues"]),
                             "efficiency_flow_graph": w["1T owner_queues"] / (2 * w["2T flow_graph"]),
                             "flow_graph_over_owner_queues": w["2T flow_graph"] / w["2T owner_queues"]})
                r = rows[-1]
                print(f"rep {rep + 1} {res}^2 {scheme:6s} 1T {w['1T owner_queues']:6.2f} s, 2T owner_queues "
                      f"{w['2T owner_queues']:6.2f} s (efficiency {r['efficiency_owner_queues']:.3f}), 2T flow_graph "
                      f"{w['2T flow_graph']:6.2f} s ({r['efficiency_flow_graph']:.3f}); "
                      f"flow_graph / owner_queues {r['flow_graph_over_owner_queues']:.3f}", flush=True)
    # The machine's second core is at times taken by others (a 2-thread run then loses a third of
    # its speed, both schedulers alike): the fastest run of each configuration is the measurement,
    # the median shows the spread.
    print("\nbest of the repetitions (target efficiency 0.95), median in brackets:")
    for res, _ in SIZES:
        for scheme in a.schemes.split(","):
            sel = [r for r in rows if r["resolution"] == res and r["scheme"] == scheme]
            best = {c: min(r["wall_s"][c] for r in sel) for c in sel[0]["wall_s"]}
            med = {k: statistics.median(r[k] for r in sel) for k in ("efficiency_owner_queues", "efficiency_flow_graph")}
            print(f"{res}^2 {scheme:6s} 1T {best['1T owner_queues']:.2f} s; owner_queues {best['2T owner_queues']:.2f} s, "
                  f"efficiency {best['1T owner_queues'] / (2 * best['2T owner_queues']):.3f} "
                  f"({med['efficiency_owner_queues']:.3f}); flow_graph {best['2T flow_graph']:.2f} s, "
                  f"{best['1T owner_queues'] / (2 * best['2T flow_graph']):.3f} ({med['efficiency_flow_graph']:.3f}); "
                  f"flow_graph / owner_queues {best['2T flow_graph'] / best['2T owner_queues']:.3f}")
    with open(a.out + ".tmp", "w") as f:
        json.dump(rows, f, indent=1)
    os.replace(a.out + ".tmp", a.out)


if __name__ == "__main__":
    main()
