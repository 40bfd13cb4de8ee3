#!/usr/bin/python3
"""Benchmark (not a test): cost per particle update of every scheme on the same machine, in one
run, with ratios to pure hydro, strong-scaling efficiency, and the GIZMO bar (GIZMO's public
code, -O3, one core of this machine kind, orszag_tang_2d 128^2 from t=0 to 0.2: MFM with
Powell+Dedner 59.6 s at 12.7 us per update, MFM with constrained gradients 82.0 s at 17.6 us;
direct is compared with the first, cg and vp with the second; the target is a quarter of
GIZMO's time and at most 3 us per update).

usage: bench.py [--binary build/vpmhd] [--threads 1,2] [--quick] [--out bench.json]
"""
import argparse, json, os, re, subprocess, sys, tempfile

GIZMO_S = {"direct": 59.6, "cg": 82.0, "vp": 82.0}
GIZMO_US = {"direct": 12.7, "cg": 17.6, "vp": 17.6}
GIZMO_NAME = {"direct": "MFM", "cg": "MFM+CG", "vp": "MFM+CG"}

def run(binary, scene, sets, threads):
    with tempfile.TemporaryDirectory() as d:
        cmd = [binary, "run", "--scene", scene, "--quiet", "--threads", str(threads),
               "--set", f"Snapshots.directory={d}", "--set", "Snapshots.times=[]",
               "--set", "Snapshots.write_initial=false", "--set", "Snapshots.write_final=false"]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        rows = [l.split(",") for l in open(os.path.join(d, "statistics.csv")).read().strip().splitlines()[1:]]
        last = open(os.path.join(d, "timesteps.txt")).read().strip().splitlines()[-1]
        bpp = int(re.search(r"(\d+) B/particle", last).group(1))
        # Step time only: the run's start-up (cells, first two evaluations) is excluded.
        wall = sum(float(r[14]) for r in rows) / 1e3
        updates = sum(int(r[3]) for r in rows)
        return {"steps": len(rows), "updates": updates, "wall_s": wall, "us_per_update": 1e6 * wall / updates,
                "bytes_per_particle": bpp, "t_end": float(rows[-1][1])}

def main():
    ap = argparse.ArgumentParser()
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--binary", default=os.path.join(here, "..", "..", "build", "vpmhd"))
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--quick", action="store_true", help="fewer steps, no 3D")
    ap.add_argument("--out", default="bench.json")
    a = ap.parse_args()
    threads = [int(t) for t in a.threads.split(",")]
    s2, s3 = (5, 2) if a.quick else (10, 4)
    configs = [("gresho_2d", 128, "none", "mfm", s2)]
    for scheme in ["none", "direct", "cg", "vp", "ep"]:
        for hydro in ["mfm", "mfv"]:
            configs.append(("orszag_tang_2d", 256, scheme, hydro, s2))
    if not a.quick:
        for scheme in ["direct", "cg", "vp", "ep"]:
            configs.append(("orszag_tang_3d", 64, scheme, "mfm", s3))
    rows = []
    for scene, res, scheme, hydro, steps in configs:
        for t in threads:
            r = run(a.binary, scene, [f"Scene.resolution={res}", f"MHD.scheme={scheme}", f"Hydro.scheme={hydro}",
                                      f"TimeIntegration.max_steps={steps}"], t)
            r.update(scene=scene, resolution=res, scheme=scheme, hydro=hydro, threads=t,
                     per_core_updates_per_s=r["updates"] / r["wall_s"] / t)
            rows.append(r)
            print(f"{scene:15s} {res:4d} {scheme:6s} {hydro} threads={t}: {r['us_per_update']:.3f} us/update, "
                  f"{r['per_core_updates_per_s']:.4g} updates/s/core, {r['bytes_per_particle']} B/particle", flush=True)
    # The GIZMO comparison: the whole run to t = 0.2 at 128^2 on one core.
    # With the scene's global steps and with individual steps (GIZMO's runs used individual steps).
    gizmo = []
    for scheme in ["direct", "cg", "vp"]:
        for global_step in ("true", "false"):
            r = run(a.binary, "orszag_tang_2d", ["Scene.resolution=128", f"MHD.scheme={scheme}",
                                                 "TimeIntegration.time_end=0.2",
                                                 f"TimeIntegration.global_step={global_step}"], 1)
            r.update(scheme=scheme, global_step=global_step == "true", gizmo_s=GIZMO_S[scheme],
                     gizmo_us=GIZMO_US[scheme])
            r["ratio_to_gizmo"] = r["wall_s"] / r["gizmo_s"]
            r["update_ratio_to_gizmo"] = r["us_per_update"] / r["gizmo_us"]
            gizmo.append(r)
            steps = "global" if global_step == "true" else "individual"
            print(f"orszag_tang_2d 128^2 to t=0.2, {scheme}, {steps} steps, 1 thread: {r['wall_s']:.2f} s in "
                  f"{r['steps']} steps ({r['us_per_update']:.2f} us/update) vs GIZMO {GIZMO_NAME[scheme]} "
                  f"{r['gizmo_s']} s ({r['gizmo_us']} us/update): time ratio {r['ratio_to_gizmo']:.2f} (target <= 0.25), "
                  f"per-update ratio {r['update_ratio_to_gizmo']:.2f} (target: <= 3 us/update)", flush=True)
    print("\nratios within this run:")
    for t in threads:
        base = next(r for r in rows if r["threads"] == t and r["scene"] == "orszag_tang_2d" and r["scheme"] == "none"
                    and r["hydro"] == "mfm")
        for r in rows:
            if r["threads"] == t and r["scene"] == "orszag_tang_2d" and r["scheme"] != "none":
                r["cost_vs_hydro"] = r["us_per_update"] / base["us_per_update"]
                print(f"  threads={t} {r['scheme']}-{r['hydro']}: {r['cost_vs_hydro']:.2f}x pure hydro (mfm) per update")
        direct = {r["hydro"]: r for r in rows if r["threads"] == t and r["scene"] == "orszag_tang_2d" and r["scheme"] == "direct"}
        for r in rows:
            if r["threads"] == t and r["scene"] == "orszag_tang_2d" and r["scheme"] in ("vp", "ep"):
                print(f"  threads={t} {r['scheme']}-{r['hydro']}: {r['us_per_update'] / direct[r['hydro']]['us_per_update']:.2f}x direct")
    if len(threads) > 1:
        t1, tn = threads[0], threads[-1]
        print(f"\nstrong scaling {t1} -> {tn} threads (efficiency = speed-up / {tn // t1}):")
        for r in rows:
            if r["threads"] != tn:
                continue
            r1 = next(q for q in rows if q["threads"] == t1 and q["scene"] == r["scene"] and q["scheme"] == r["scheme"]
                      and q["hydro"] == r["hydro"])
            r["efficiency"] = (r1["wall_s"] / r["wall_s"]) / (tn / t1)
            print(f"  {r['scene']} {r['scheme']}-{r['hydro']}: {r['efficiency']:.2f}")
    with open(a.out + ".tmp", "w") as f:
        json.dump({"rows": rows, "gizmo": gizmo}, f, indent=1)
    os.replace(a.out + ".tmp", a.out)
    print("wrote", a.out)

if __name__ == "__main__":
    sys.exit(main())
