#!/usr/bin/python3
"""Speed against accuracy, and stability, for every magnetic scheme.

    /usr/bin/python3 examples/verify/verify.py [--quick] [--out DIR] [--jobs N]
        [--vpmhd BIN] [--reference-bin BIN] [--references DIR] [--charts DIR]
        [--only SUBSTR] [--max-run-seconds S] [--analyse-only]
    /usr/bin/python3 examples/verify/verify.py --check FILE.json

Runs {direct, cg, vp, ep} x {mfm, mfv} on brio_wu (2D), orszag_tang_2d, field_loop_2d,
mhd_blast_2d and orszag_tang_3d at several resolutions (the accuracy matrix) and a set of
stress cases (the stability map: Orszag-Tang to t = 4 in 2D and 3D, the MHD blast over plasma
beta 2 -> 2e-4, the field loop over 10 crossings, a Sedov blast in a uniform field), each with
`vpmhd run --scene S --set ...` into OUT/runs/<run id>/, then writes OUT/verify.json and the
charts. A run whose directory holds `run.json` (written when it ends, with its exit status) is
not run again, so an interrupted driver resumes; --analyse-only runs nothing.

Errors (per run and per analysed time):
  L1_rho, L1_P, L1_B  sum_i V_i |q_i - q_ref(x_i)| / sum_i V_i / mean(q_ref): the reference
                      (vpmhd_reference, docs/reference.md) interpolated bilinearly, periodically
                      to the particle positions, V_i = m_i / rho_i
  max_dBx             max |Bx - 0.75| (Brio-Wu)
  P_centre_kernel     Orszag-Tang t = 1: Shepard kernel estimate of P at (0.5, 0.5) with the
                      cubic spline of support H = SmoothingLength of the nearest particle
  P_centre_peak       the largest P of the particles within r < 0.02 of the centre
  centre, centre_reference   Orszag-Tang: the peak and the half-peak region's aspect ratio and
                      axes (examples/common/centre.py) of the run and of its reference
  sym                 max_i |rho_i - rho_j(i)| / max rho, j(i) the particle nearest the point
                      mirror of x_i (about the box centre; the blast centre for mhd_blast_2d)
  divb_mean, divb_max h|div B|/|B| from statistics.csv (last row; *_peak: largest over the run)
  energy_error        |e_total(last) - e_total(first row)| / |e_total(first row)|
  emag_ratio          e_mag(last) / e_mag(first row) (field loop)
Cost: wall_s (the driver's clock around the process), cpu_s (the child's user + system time),
updates and us_per_update from timesteps.txt's final line; at an analysed time before the end,
wall and updates are the cumulative statistics.csv wall_ms and active up to that time.
Stability: t_survived (time_end when the run finished, else the time of the last statistics
row), floored_fraction (statistics.csv `floored` when present, else the last snapshot's
particles with InternalEnergy <= Hydro.u_floor), fallbacks (statistics.csv `fallbacks` summed,
else timesteps.txt's final line), t_sym_break (first snapshot with sym > 1e-2), outcome.

--check FILE exits 0 only when FILE has every field each run should have and all are finite.
"""

import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(HERE, "..", "common"))
import vpmhd_snap  # noqa: E402
import centre as ot_centre  # noqa: E402

MHD_SCHEMES = ["direct", "cg", "vp", "ep"]
HYDRO_SCHEMES = ["mfm", "mfv"]
SYM_BREAK = 1e-2
FLOOR_WARN = 0.01
P_AMBIENT_BLAST = 0.1

# ----------------------------------------------------------------------------------------------
# The run matrix.


def run_id(case, res, mhd, hydro):
    return f"{case}_r{res}_{mhd}_{hydro}"


def make_run(case, scene, res, mhd, hydro, t_end, times, sets=None, evals=(), group="accuracy",
             ref=None, stability=None, cost=None, extra=False):
    """One vpmhd run. evals: list of (time, reference key or None) to analyse."""
    return {"id": run_id(case, res, mhd, hydro), "case": case, "scene": scene,
            "resolution": res, "mhd": mhd, "hydro": hydro, "time_end": t_end,
            "snapshot_times": sorted(set(times)), "sets": dict(sets or {}),
            "evals": [list(e) for e in evals], "group": group, "stability": stability,
            "cost_estimate": cost if cost is not None else 0.0, "extra": extra}


def est_updates(scene, res, t_end, B0=1.0):
    """A rough particle-update count (for ordering the runs cheapest first)."""
    if scene == "brio_wu":
        n, steps = 4 * res * max(2, res // 4), 4.0 * res * t_end / 0.2 * 1.0
    elif scene == "orszag_tang_2d":
        n, steps = res * res, 7.0 * res * t_end
    elif scene == "orszag_tang_3d":
        n, steps = res ** 3 * 2.5, 7.0 * res * t_end
    elif scene == "field_loop_2d":
        n, steps = 2 * res * res, 115.0 * res * t_end / 10.0
    elif scene == "mhd_blast_2d":
        n, steps = 1.5 * res * res, 0.6 * res * (1.0 + B0 / 3.0) * t_end / 0.2 * 10
    else:  # sedov_2d
        n, steps = res * res, 2.0 * res
    return n * steps


def matrix(quick):
    runs = []
    combos = [(m, h) for h in HYDRO_SCHEMES for m in MHD_SCHEMES]
    if quick:
        for mhd in ("direct", "vp"):
            for res in (16, 32):
                # brio_wu's box is 0.25 wide: below 32 the kernel does not fit in it.
                runs.append(make_run("brio_wu", "brio_wu", {16: 32, 32: 48}[res], mhd, "mfm",
                                     0.2, [0.2], evals=[(0.2, "brio_wu_t0.2")]))
                runs.append(make_run("orszag_tang_2d", "orszag_tang_2d", res, mhd, "mfm", 0.1,
                                     [0.05, 0.1], evals=[(0.1, "orszag_tang_2d_t0.1")],
                                     stability="orszag_tang_2d" if res == 32 else None))
        for r in runs:
            r["cost_estimate"] = est_updates(r["scene"], r["resolution"], r["time_end"])
        return runs

    # Accuracy (and, for the res-32 Orszag-Tang runs to t = 4, stability). Reduced to fit a
    # shared 2-core machine in about 35 minutes: three resolutions everywhere, the fourth
    # (Brio-Wu 128) and some MFV and cg/ep runs only where noted; "extra" runs go last.
    for mhd, hydro in combos:
        main_pair = mhd in ("direct", "vp")
        for res in (32, 48, 64, 128):
            if res == 128 and (hydro == "mfv" or not main_pair):
                continue
            runs.append(make_run("brio_wu", "brio_wu", res, mhd, hydro, 0.2, [0.2],
                                 evals=[(0.2, "brio_wu_t0.2")], extra=res == 128))
        for res in (32, 48, 64):
            if res == 64 and hydro == "mfv" and not main_pair:
                continue
            t_end = 4.0 if res == 32 else 1.0
            times = [0.25 * k for k in range(1, int(round(t_end / 0.25)) + 1)]
            runs.append(make_run("orszag_tang_2d", "orszag_tang_2d", res, mhd, hydro, t_end,
                                 times, evals=[(0.5, "orszag_tang_2d_t0.5"),
                                               (1.0, "orszag_tang_2d_t1")],
                                 stability="orszag_tang_2d" if res == 32 else None))
        for res in (16, 24, 32):
            if res == 32 and not main_pair:
                continue
            runs.append(make_run("field_loop_2d", "field_loop_2d", res, mhd, hydro, 2.0,
                                 [1.0, 2.0], evals=[(2.0, "field_loop_2d_t2")]))
        for res in (24, 32, 48):
            runs.append(make_run("mhd_blast_2d", "mhd_blast_2d", res, mhd, hydro, 0.2,
                                 [0.1, 0.2], sets={"Scene.B0": 1.0},
                                 evals=[(0.2, "mhd_blast_2d_t0.2")]))
        if hydro == "mfm" and main_pair:
            for res in (10, 12, 16):
                runs.append(make_run("orszag_tang_3d", "orszag_tang_3d", res, mhd, hydro, 0.5,
                                     [0.5], evals=[(0.5, None)]))
    # Stability.
    for mhd, hydro in combos:
        main_pair = mhd in ("direct", "vp")
        for B0 in (math.sqrt(0.1), 1.0, math.sqrt(10.0), 10.0, math.sqrt(1000.0)):
            beta = 2 * P_AMBIENT_BLAST / B0 ** 2
            case = f"blast_beta{beta:.0e}".replace("e-0", "e-").replace("e+0", "e")
            if abs(B0 - 1.0) < 1e-12:  # the accuracy run at res 32 serves
                continue
            if B0 > 30 and hydro == "mfv":
                continue
            r = make_run(case, "mhd_blast_2d", 32, mhd, hydro, 0.2, [0.05, 0.1, 0.15, 0.2],
                         sets={"Scene.B0": B0}, group="stability", stability=case)
            r["cost_estimate"] = est_updates("mhd_blast_2d", 32, 0.2, B0)
            runs.append(r)
        runs.append(make_run("field_loop_x10", "field_loop_2d", 16, mhd, hydro, 10.0,
                             [1.0 * k for k in range(1, 11)], group="stability",
                             stability="field_loop_x10"))
        runs.append(make_run("sedov_B", "sedov_2d", 64, mhd, hydro, 0.1,
                             [0.02, 0.04, 0.06, 0.08, 0.1], sets={"MHD.B0": [0.1, 0.0, 0.0]},
                             group="stability", stability="sedov_B"))
        if hydro == "mfm" and main_pair:
            runs.append(make_run("orszag_tang_3d_t4", "orszag_tang_3d", 16, mhd, hydro, 4.0,
                                 [0.5 * k for k in range(1, 9)], group="stability",
                                 stability="orszag_tang_3d_t4"))
            # Extras, last: Orszag-Tang 2D at 128^2 and 3D at 32^3 (to t = 1 only: 32^3 to
            # t = 4 costs about 3e7 updates per scheme, more than this budget).
            runs.append(make_run("orszag_tang_2d", "orszag_tang_2d", 128, mhd, hydro, 1.0,
                                 [0.25, 0.5, 0.75, 1.0],
                                 evals=[(0.5, "orszag_tang_2d_t0.5"),
                                        (1.0, "orszag_tang_2d_t1")], extra=True))
            runs.append(make_run("orszag_tang_3d_32", "orszag_tang_3d", 32, mhd, hydro, 1.0,
                                 [0.25, 0.5, 0.75, 1.0], group="stability",
                                 stability="orszag_tang_3d_32", extra=True))
    for r in runs:
        if not r["cost_estimate"]:
            r["cost_estimate"] = est_updates(r["scene"], r["resolution"], r["time_end"])
    # The blast at B0 = 1, res 32 is also a stability case.
    for r in runs:
        if r["case"] == "mhd_blast_2d" and r["resolution"] == 32:
            r["stability"] = "blast_beta2e-1"
    return runs


# ----------------------------------------------------------------------------------------------
# Running.


def yaml_value(v):
    if isinstance(v, (list, tuple)):
        return "[" + ",".join(yaml_value(x) for x in v) + "]"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def command_of(run, vpmhd, directory, threads):
    cmd = [vpmhd, "run", "--scene", run["scene"], "--quiet", "--threads", str(threads),
           "--set", f"Scene.resolution={run['resolution']}",
           "--set", f"MHD.scheme={run['mhd']}", "--set", f"Hydro.scheme={run['hydro']}",
           "--set", f"TimeIntegration.time_end={yaml_value(run['time_end'])}",
           "--set", f"Snapshots.times={yaml_value(run['snapshot_times'])}",
           "--set", f"Snapshots.directory={directory}"]
    for k, v in run["sets"].items():
        cmd += ["--set", f"{k}={yaml_value(v)}"]
    return cmd


def run_one(run, out, vpmhd, threads, max_seconds):
    d = os.path.join(out, "runs", run["id"])
    marker = os.path.join(d, "run.json")
    if os.path.isfile(marker):
        with open(marker) as fh:
            return json.load(fh)
    if os.path.isdir(d):
        shutil.rmtree(d)
    os.makedirs(d)
    cmd = command_of(run, vpmhd, d, threads)
    t0 = time.time()
    with open(os.path.join(d, "stdout.txt"), "w") as so, \
            open(os.path.join(d, "stderr.txt"), "w") as se:
        proc = subprocess.Popen(cmd, stdout=so, stderr=se, cwd=ROOT)
        timed_out = False
        while True:
            pid, status, ru = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if time.time() - t0 > max_seconds:
                proc.kill()
                pid, status, ru = os.wait4(proc.pid, 0)
                timed_out = True
                break
            time.sleep(0.05)
    rc = os.waitstatus_to_exitcode(status)
    info = {"command": " ".join(cmd), "rc": rc, "timed_out": timed_out,
            "wall_s": time.time() - t0, "cpu_s": ru.ru_utime + ru.ru_stime}
    with open(marker + ".tmp", "w") as fh:
        json.dump(info, fh, indent=1)
    os.replace(marker + ".tmp", marker)
    return info


def run_all(runs, out, vpmhd, jobs, threads, max_seconds, log):
    todo = sorted(runs, key=lambda r: (r.get("extra", False), r["cost_estimate"]))
    if jobs <= 1:
        for k, r in enumerate(todo):
            info = run_one(r, out, vpmhd, threads, max_seconds)
            log(f"[{k + 1}/{len(todo)}] {r['id']}: rc {info['rc']}"
                f"{' (timed out)' if info['timed_out'] else ''}  {info['wall_s']:.1f} s")
        return
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(max_workers=jobs) as ex:
        futs = [(r, ex.submit(run_one, r, out, vpmhd, threads, max_seconds)) for r in todo]
        for k, (r, f) in enumerate(futs):
            info = f.result()
            log(f"[{k + 1}/{len(todo)}] {r['id']}: rc {info['rc']}  {info['wall_s']:.1f} s")


# ----------------------------------------------------------------------------------------------
# References.


def reference_jobs(quick):
    """key -> (scene, time, extra arguments)."""
    if quick:
        return {"brio_wu_t0.2": ("brio_wu", 0.2, []),
                "orszag_tang_2d_t0.1": ("orszag_tang_2d", 0.1, [])}
    return {"brio_wu_t0.2": ("brio_wu", 0.2, []),
            "orszag_tang_2d_t0.5": ("orszag_tang_2d", 0.5, []),
            "orszag_tang_2d_t1": ("orszag_tang_2d", 1.0, []),
            "field_loop_2d_t2": ("field_loop_2d", 2.0, []),
            "mhd_blast_2d_t0.2": ("mhd_blast_2d", 0.2, ["--B0", "1"])}


def find_references(quick, ref_dir, ref_bin, log):
    """key -> path of the reference file (made in ref_dir when quick; the best cached else)."""
    found = {}
    for key, (scene, t, extra) in reference_jobs(quick).items():
        if quick:
            path = os.path.join(ref_dir, f"{scene}_r64_t{t:g}.h5")
            if not os.path.isfile(path):
                cmd = [ref_bin, scene, "--resolution", "64", "--time", f"{t:g}",
                       "--out", path] + extra
                subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, timeout=300)
            found[key] = path
            continue
        best = None
        for res in (1024, 512, 256, 128):
            p = os.path.join(ref_dir, f"{scene}_r{res}_t{t:g}.h5")
            if os.path.isfile(p):
                best = p
                break
        if best is None:
            log(f"warning: no reference {scene} t={t:g} in {ref_dir} "
                "(examples/verify/make_references.sh makes them)")
        found[key] = best
    return found


_REF_CACHE = {}


def load_reference(path):
    if path not in _REF_CACHE:
        import h5py
        with h5py.File(path, "r") as f:
            ref = {k: f[k][()] for k in ("x", "y", "rho", "P", "Bx", "By", "Bz")}
            ref["Lx"] = float(f.attrs["Lx"])
            ref["Ly"] = float(f.attrs["Ly"])
            ref["time"] = float(f.attrs["time"])
            ref["resolution"] = int(f.attrs["resolution"])
        ref["B"] = np.sqrt(ref["Bx"] ** 2 + ref["By"] ** 2 + ref["Bz"] ** 2)
        _REF_CACHE[path] = ref
    return _REF_CACHE[path]


_CENTRE_CACHE = {}


def reference_centre(path):
    """The mesh reference's centre (examples/common/centre.py), once per file."""
    if path not in _CENTRE_CACHE:
        _CENTRE_CACHE[path] = ot_centre.mesh_centre(load_reference(path))[0]
    return dict(_CENTRE_CACHE[path])


def bilinear_periodic(field, Lx, Ly, px, py):
    """Cell-centred field (ny, nx) on a periodic (0,Lx)x(0,Ly) grid, at points (px, py)."""
    ny, nx = field.shape
    fx = (np.asarray(px) / Lx * nx - 0.5) % nx
    fy = (np.asarray(py) / Ly * ny - 0.5) % ny
    i0 = np.floor(fx).astype(int)
    j0 = np.floor(fy).astype(int)
    ax, ay = fx - i0, fy - j0
    i0 %= nx
    j0 %= ny
    i1, j1 = (i0 + 1) % nx, (j0 + 1) % ny
    return ((1 - ax) * (1 - ay) * field[j0, i0] + ax * (1 - ay) * field[j0, i1]
            + (1 - ax) * ay * field[j1, i0] + ax * ay * field[j1, i1])


# ----------------------------------------------------------------------------------------------
# Snapshot measures.


def gamma_of(snap, default=5.0 / 3.0):
    try:
        return float(snap["params"]["Hydro:gamma"])
    except (KeyError, ValueError):
        return default


def prims(snap):
    rho = snap["Density"]
    P = snap["Pressure"] if "Pressure" in snap else \
        (gamma_of(snap) - 1.0) * rho * snap["InternalEnergy"]
    B = snap["MagneticField"] if "MagneticField" in snap else np.zeros((len(rho), 3))
    V = snap["Masses"] / rho if "Masses" in snap else np.full(len(rho), 1.0 / len(rho))
    return rho, P, B, V


def box_of(snap):
    full = snap["header"].get("BoxSizeFull")
    if full is not None:
        return np.asarray(full, dtype=float).ravel()[:3]
    return np.asarray(snap["BoxSize"], dtype=float)


def nearest_periodic(pos, box, query):
    """Index of the particle nearest each query point (periodic box), grid search, numpy only."""
    pos = np.asarray(pos, dtype=float)
    query = np.asarray(query, dtype=float)
    dim = pos.shape[1]
    n = len(pos)
    ncell = np.maximum(1, np.floor(box / (box.prod() / n * 2.0) ** (1.0 / dim)).astype(int))
    cs = box / ncell
    c = np.floor((pos % box) / cs).astype(int) % ncell
    flat = np.ravel_multi_index(tuple(c.T), tuple(ncell))
    order = np.argsort(flat, kind="stable")
    counts = np.bincount(flat, minlength=int(ncell.prod()))
    start = np.concatenate([[0], np.cumsum(counts)[:-1]])
    kmax = int(counts.max())
    table = np.full((int(ncell.prod()), kmax), -1, dtype=np.int64)
    rank = np.arange(n) - start[flat[order]]
    table[flat[order], rank] = order
    qc = np.floor((query % box) / cs).astype(int) % ncell
    best = np.full(len(query), -1, dtype=np.int64)
    bestd = np.full(len(query), np.inf)
    reach = 1
    while True:
        offs = np.array(np.meshgrid(*[np.arange(-reach, reach + 1)] * dim,
                                    indexing="ij")).reshape(dim, -1).T
        for o in offs:
            cells = np.ravel_multi_index(tuple(((qc + o) % ncell).T), tuple(ncell))
            cand = table[cells]  # (nq, kmax)
            ok = cand >= 0
            d = pos[np.where(ok, cand, 0)] - query[:, None, :]
            d -= box * np.round(d / box)
            r2 = np.where(ok, np.einsum("ijk,ijk->ij", d, d), np.inf)
            k = np.argmin(r2, axis=1)
            rr = r2[np.arange(len(query)), k]
            better = rr < bestd
            best[better] = cand[np.arange(len(query)), k][better]
            bestd[better] = rr[better]
        # Exact once the nearest found lies within the searched reach.
        if np.all(np.sqrt(bestd) <= reach * cs.min()) or reach >= int(ncell.max()):
            return best
        reach += 1


def symmetry_error(snap, centre):
    """max |rho_i - rho_j(i)| / max rho, j(i) nearest the point mirror of x_i about centre."""
    box = box_of(snap)
    dim = snap["Dimension"]
    pos = snap["Coordinates"][:, :dim] % box[:dim]
    mirror = (2.0 * np.asarray(centre[:dim]) - pos) % box[:dim]
    j = nearest_periodic(pos, box[:dim], mirror)
    rho = snap["Density"]
    return float(np.max(np.abs(rho - rho[j])) / np.max(rho))


def cubic_spline(q):
    """Cubic spline of support 1 (q = r/H), 2D normalisation (cancels in a Shepard sum)."""
    w = np.zeros_like(q)
    a = q < 0.5
    b = (q >= 0.5) & (q < 1.0)
    w[a] = 1 - 6 * q[a] ** 2 + 6 * q[a] ** 3
    w[b] = 2 * (1 - q[b]) ** 3
    return w


def centre_pressure(snap, centre=(0.5, 0.5), r_peak=0.02):
    box = box_of(snap)[:2]
    pos = snap["Coordinates"][:, :2]
    rho, P, B, V = prims(snap)
    d = pos - np.asarray(centre)
    d -= box * np.round(d / box)
    r = np.hypot(d[:, 0], d[:, 1])
    H = float(snap["SmoothingLength"][np.argmin(r)])
    w = cubic_spline(r / H) * V
    kern = float(np.sum(w * P) / np.sum(w))
    sel = r < r_peak
    peak = float(np.max(P[sel])) if np.any(sel) else float(P[np.argmin(r)])
    return kern, peak


def l1_errors(snap, ref):
    rho, P, B, V = prims(snap)
    x, y = snap["Coordinates"][:, 0], snap["Coordinates"][:, 1]
    out = {}
    Bm = np.sqrt(np.sum(B ** 2, axis=1))
    for key, q in (("rho", rho), ("P", P), ("B", Bm)):
        qr = bilinear_periodic(ref[key], ref["Lx"], ref["Ly"], x, y)
        out[f"L1_{key}"] = float(np.sum(V * np.abs(q - qr)) / np.sum(V) / np.mean(ref[key]))
    return out


# ----------------------------------------------------------------------------------------------
# Analysis.


def parse_final_line(d):
    path = os.path.join(d, "timesteps.txt")
    if not os.path.isfile(path):
        return {}
    with open(path) as fh:
        lines = [ln for ln in fh if ln.startswith("# finished")]
    if not lines:
        return {}
    ln = lines[-1]
    out = {}
    m = re.search(r"(\d+) steps, (\d+) particle updates in ([0-9.eE+-]+) s", ln)
    if m:
        out["steps"], out["updates"] = int(m.group(1)), int(m.group(2))
        out["engine_s"] = float(m.group(3))
    m = re.search(r"\(([0-9.eE+-]+) us per update\)", ln)
    if m:
        out["us_per_update"] = float(m.group(1))
    m = re.search(r"fallbacks (\d+)", ln)
    if m:
        out["fallbacks_total"] = int(m.group(1))
    return out


def symmetry_centre(run):
    if run["scene"] == "mhd_blast_2d":
        return (0.5, 0.75, 0.0)
    if run["scene"] in ("orszag_tang_2d", "sedov_2d"):
        return (0.5, 0.5, 0.0)
    return None


def finite(x):
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x)


def analyse(run, out, refs):
    d = os.path.join(out, "runs", run["id"])
    res = {k: run[k] for k in ("id", "case", "scene", "resolution", "mhd", "hydro", "time_end",
                               "group", "stability", "sets")}
    res["scheme"] = f"{run['mhd']}-{run['hydro'].upper()}"
    res["evals_requested"] = [[t_eval, ref_key] for t_eval, ref_key in run["evals"]]
    marker = os.path.join(d, "run.json")
    if not os.path.isfile(marker):
        res["status"] = "not run"
        return res
    with open(marker) as fh:
        info = json.load(fh)
    res.update({k: info[k] for k in ("command", "rc", "timed_out", "wall_s", "cpu_s")})
    res.update(parse_final_line(d))
    try:
        st = vpmhd_snap.read_statistics(d)
    except (OSError, ValueError):
        st = {}
    nrow = len(st.get("time", []))
    res["status"] = "ok" if info["rc"] == 0 and nrow else "failed"
    if not nrow:
        return res
    t = st["time"]
    res["t_last"] = float(t[-1])
    res["t_survived"] = float(run["time_end"]) if res["status"] == "ok" else float(t[-1])
    e0 = float(st["e_total"][0])
    res["energy_error"] = float(abs(st["e_total"][-1] - e0) / abs(e0))
    res["divb_mean"] = float(st["divb_mean"][-1])
    res["divb_max"] = float(st["divb_max"][-1])
    res["divb_mean_peak"] = float(np.max(st["divb_mean"]))
    res["divb_max_peak"] = float(np.max(st["divb_max"]))
    if st["e_mag"][0] > 0:
        res["emag_ratio"] = float(st["e_mag"][-1] / st["e_mag"][0])
    wall_cum = np.cumsum(st["wall_ms"]) / 1e3
    upd_cum = np.cumsum(st["active"])
    if "updates" not in res:
        res["updates"] = int(upd_cum[-1])
    if "us_per_update" not in res and upd_cum[-1] > 0:
        res["us_per_update"] = float(wall_cum[-1] / upd_cum[-1] * 1e6)
    snaps = vpmhd_snap.snapshots(d)
    n_part = None
    if snaps:
        last = vpmhd_snap.load(snaps[-1], fields=["Density"])
        n_part = len(last["Density"])
    res["particles"] = n_part
    # Floors and fallbacks.
    if "floored" in st and n_part:
        res["floored_fraction"] = float(st["floored"][-1]) / n_part
        res["floored_fraction_max"] = float(np.max(st["floored"])) / n_part
        res["floored_source"] = "statistics.csv"
    elif snaps:
        s = vpmhd_snap.load(snaps[-1], fields=["InternalEnergy"])
        floor = vpmhd_snap.param(s, "Hydro:u_floor", 1e-12, float)
        res["floored_fraction"] = float(np.mean(s["InternalEnergy"] <= floor * (1 + 1e-9)))
        res["floored_source"] = "last snapshot"
    if "fallbacks" in st:
        res["fallbacks"] = int(np.sum(st["fallbacks"]))
    elif "fallbacks_total" in res:
        res["fallbacks"] = res["fallbacks_total"]
    # Symmetry over the snapshots.
    centre = symmetry_centre(run)
    if centre is not None and snaps:
        series = []
        for p in snaps:
            s = vpmhd_snap.load(p, fields=["Coordinates", "Density"])
            series.append([s["Time"], symmetry_error(s, centre)])
        res["sym_series"] = series
        res["sym"] = series[-1][1]
        brk = [tt for tt, e in series if e > SYM_BREAK]
        res["t_sym_break"] = brk[0] if brk else None
    # Errors at the analysed times.
    evals = {}
    for t_eval, ref_key in run["evals"]:
        ent = {"time": t_eval}
        pick = [p for p in snaps if abs(vpmhd_snap.load(p, fields=["Density"])["Time"] - t_eval)
                < 1e-6 * max(1.0, t_eval)] if snaps else []
        if not pick:
            ent["status"] = "not reached"
            evals[f"{t_eval:g}"] = ent
            continue
        k = int(np.searchsorted(t, t_eval * (1 - 1e-9)))
        k = min(k, nrow - 1)
        ent["wall_s"] = float(wall_cum[k])
        ent["updates"] = int(upd_cum[k])
        # The child's CPU time up to t, shared out over the particle updates (the wall time
        # of a step on a shared machine also counts other jobs).
        ent["cpu_s"] = float(info["cpu_s"] * upd_cum[k] / upd_cum[-1]) if upd_cum[-1] > 0 \
            else float(info["cpu_s"])
        s = vpmhd_snap.load(pick[0])
        if ref_key is not None and refs.get(ref_key):
            ent.update(l1_errors(s, load_reference(refs[ref_key])))
            ent["reference"] = os.path.basename(refs[ref_key])
        if run["scene"] == "brio_wu":
            ent["max_dBx"] = float(np.max(np.abs(s["MagneticField"][:, 0] - 0.75)))
        if run["scene"] == "orszag_tang_2d":
            ent["P_centre_kernel"], ent["P_centre_peak"] = centre_pressure(s)
            if ref_key is not None and refs.get(ref_key):
                ent["centre_reference"] = reference_centre(refs[ref_key])
                ent["P_centre_peak_reference"] = ent["centre_reference"]["peak"]
            ent["centre"] = ot_centre.particle_centre(s)[0]
        if centre is not None:
            ent["sym"] = symmetry_error(s, centre)
        ent["status"] = "ok"
        evals[f"{t_eval:g}"] = ent
    res["evals"] = evals
    return res


def outcome(r):
    """One word per stability run: failed, stalled, floored, asymmetric, ok."""
    if r.get("status") == "not run":
        return "not run"
    if r.get("timed_out"):
        return "stalled"
    if r.get("status") != "ok":
        return "failed"
    if (r.get("floored_fraction") or 0.0) > FLOOR_WARN:
        return "floored"
    if r.get("t_sym_break") is not None:
        return "asymmetric"
    return "ok"


# ----------------------------------------------------------------------------------------------
# The checker.


def required_fields(r, with_reference=True):
    """The fields a run's entry (top) and each of its analysed times (ev) must have, finite."""
    top = ["wall_s", "cpu_s", "updates", "us_per_update", "energy_error", "divb_mean",
           "divb_max", "t_survived", "floored_fraction", "fallbacks"]
    ev = ["wall_s", "cpu_s", "updates"]
    if with_reference:
        ev += ["L1_rho", "L1_P", "L1_B"]
    if r["scene"] == "brio_wu":
        ev.append("max_dBx")
    if r["scene"] == "orszag_tang_2d":
        ev += ["P_centre_kernel", "P_centre_peak", "sym"]
        top.append("sym")
    if r["scene"] == "field_loop_2d":
        top.append("emag_ratio")
    return top, ev


def check(path):
    """Problems found in a verify.json (empty: complete and finite)."""
    try:
        with open(path) as fh:
            data = json.load(fh)
    except (OSError, ValueError) as exc:
        return [f"{path}: {exc}"]
    problems = []
    runs = data.get("runs")
    if not isinstance(runs, list) or not runs:
        return [f"{path}: no runs"]
    for r in runs:
        rid = r.get("id", "?")
        if r.get("status") == "failed" and r.get("group") == "stability":
            # A stability run may fail: that is its result; it needs the time it got to.
            if not finite(r.get("t_survived")):
                problems.append(f"{rid}: failed, t_survived = {r.get('t_survived')!r}")
            continue
        if r.get("status") != "ok":
            problems.append(f"{rid}: status {r.get('status')!r}")
            continue
        top, _ = required_fields(r)
        for k in top:
            if not finite(r.get(k)):
                problems.append(f"{rid}: {k} = {r.get(k)!r}")
        evals = r.get("evals", {})
        for t_eval, ref_key in r.get("evals_requested", []):
            tk = f"{t_eval:g}"
            e = evals.get(tk)
            if e is None or e.get("status") != "ok":
                problems.append(f"{rid} t={tk}: {None if e is None else e.get('status')}")
                continue
            _, ev = required_fields(r, ref_key is not None)
            for k in ev:
                if not finite(e.get(k)):
                    problems.append(f"{rid} t={tk}: {k} = {e.get(k)!r}")
            if r["scene"] == "orszag_tang_2d":
                for part in ("centre", "centre_reference") if ref_key is not None else ("centre",):
                    c = e.get(part) or {}
                    for k in ("peak", "aspect", "major", "minor", "spacing"):
                        if not finite(c.get(k)):
                            problems.append(f"{rid} t={tk}: {part}.{k} = {c.get(k)!r}")
    for key in ("pareto", "stability"):
        if not data.get(key):
            problems.append(f"{path}: no {key!r} section, or an empty one")
    n_expected = data.get("runs_expected")
    if n_expected is not None and n_expected != len(runs):
        problems.append(f"{path}: {len(runs)} runs, {n_expected} expected")
    for c in data.get("charts", []):
        if not os.path.isfile(c):
            problems.append(f"chart {c} missing")
    if not data.get("charts"):
        problems.append(f"{path}: no charts")
    return problems


# ----------------------------------------------------------------------------------------------
# Summaries and charts.

ERR_CASES = [("brio_wu", "0.2", "Brio-Wu t = 0.2"),
             ("orszag_tang_2d", "0.5", "Orszag-Tang t = 0.5"),
             ("orszag_tang_2d", "1", "Orszag-Tang t = 1"),
             ("orszag_tang_2d", "0.1", "Orszag-Tang t = 0.1"),
             ("field_loop_2d", "2", "field loop t = 2"),
             ("mhd_blast_2d", "0.2", "MHD blast t = 0.2")]
# The error charted for each case: the field loop's density is uniform, its |B| is the test.
ERR_METRIC = {"field_loop_2d": "L1_B"}


def metric_of(case):
    return ERR_METRIC.get(case, "L1_rho")


def metric_tex(case):
    return {"L1_rho": r"L1($\rho$) / mean $\rho_{\rm ref}$",
            "L1_B": r"L1($|B|$) / mean $|B|_{\rm ref}$"}[metric_of(case)]


def scheme_key(sch):
    mhd, hydro = sch.split("-")
    return (hydro, MHD_SCHEMES.index(mhd))
COLOURS = {"direct": "0.25", "cg": "tab:green", "vp": "tab:purple", "ep": "tab:orange"}


TIME_AXIS = {"key": "cpu_s"}


def series_of(results, case, tkey, metric=None):
    """scheme -> sorted list of (resolution, seconds (TIME_AXIS), error, updates)."""
    metric = metric or metric_of(case)
    out = {}
    for r in results:
        if r["case"] != case or r.get("status") != "ok":
            continue
        e = r.get("evals", {}).get(tkey)
        if not e or e.get("status") != "ok" or not finite(e.get(metric)):
            continue
        out.setdefault(r["scheme"], []).append((r["resolution"], e[TIME_AXIS["key"]], e[metric],
                                                e["updates"]))
    return {k: sorted(v) for k, v in out.items()}


def fitted_order(pts):
    if len(pts) < 2:
        return None
    n = np.log([p[0] for p in pts])
    e = np.log([p[2] for p in pts])
    return float(-np.polyfit(n, e, 1)[0])


def pareto_summary(results):
    out = {}
    for case, tkey, title in ERR_CASES:
        s = series_of(results, case, tkey)
        if not s:
            continue
        out[f"{case}@{tkey}"] = {
            sch: {"metric": metric_of(case),
                  "points": [{"resolution": p[0], TIME_AXIS["key"]: p[1], "error": p[2],
                              "updates": p[3]} for p in pts], "order": fitted_order(pts)}
            for sch, pts in s.items()}
    return out


def style(scheme):
    mhd, hydro = scheme.split("-")
    st = dict(color=COLOURS.get(mhd, "k"), ls="-" if hydro == "MFM" else "--",
              marker="o" if hydro == "MFM" else "s", ms=4, lw=1.3)
    if mhd == "ep":  # ep coincides with vp in 2D: thin, with crosses, drawn over vp
        st.update(marker="x", ms=6, lw=0.8, zorder=5)
    return st


def log_axes(ax, xs=None):
    from matplotlib.ticker import NullFormatter, ScalarFormatter
    ax.set_xscale("log")
    ax.set_yscale("log")
    if xs:
        ax.set_xticks(sorted(set(xs)))
        ax.xaxis.set_major_formatter(ScalarFormatter())
        ax.xaxis.set_minor_formatter(NullFormatter())
    ax.grid(True, which="both", alpha=0.3)


def charts(results, chart_dir, tag):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    made = []
    cases = [(c, t, title) for c, t, title in ERR_CASES if series_of(results, c, t)]
    if not cases:
        return made
    pareto_cases = [x for x in cases if x[0] in ("brio_wu", "orszag_tang_2d")]
    # Pareto: L1(rho) against wall time.
    if pareto_cases:
        fig, axes = plt.subplots(1, len(pareto_cases), figsize=(4.6 * len(pareto_cases), 4.2),
                                 squeeze=False)
        for ax, (case, tkey, title) in zip(axes[0], pareto_cases):
            for sch, pts in sorted(series_of(results, case, tkey).items(),
                                   key=lambda kv: scheme_key(kv[0])):
                ax.plot([p[1] for p in pts], [p[2] for p in pts], label=sch, **style(sch))
                for p in pts:
                    ax.annotate(str(p[0]), (p[1], p[2]), fontsize=6, xytext=(2, 2),
                                textcoords="offset points")
            log_axes(ax)
            ax.set_xlabel("wall time to t (s, 1 thread)" if TIME_AXIS["key"] == "wall_s" else
                          "CPU time to t (s, 1 thread)")
            ax.set_ylabel(metric_tex(case))
            ax.set_title(title, fontsize=10)
        axes[0][0].legend(fontsize=7)
        fig.suptitle("Speed against accuracy (labels: resolution)", fontsize=11)
        fig.tight_layout()
        p = os.path.join(chart_dir, f"verify_pareto{tag}.png")
        fig.savefig(p, dpi=110)
        plt.close(fig)
        made.append(p)
    # Convergence: L1(rho) against resolution, with the fitted order.
    ncol = min(3, len(cases))
    nrow = (len(cases) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.6 * ncol, 4.0 * nrow), squeeze=False)
    for ax in axes.flat[len(cases):]:
        ax.axis("off")
    for ax, (case, tkey, title) in zip(axes.flat, cases):
        xs = [p[0] for v in series_of(results, case, tkey).values() for p in v]
        for sch, pts in sorted(series_of(results, case, tkey).items(),
                               key=lambda kv: scheme_key(kv[0])):
            o = fitted_order(pts)
            lab = sch + (f"  p = {o:.2f}" if o is not None else "")
            ax.plot([p[0] for p in pts], [p[2] for p in pts], label=lab, **style(sch))
        log_axes(ax, xs)
        ax.set_xlabel("resolution (particles per unit length)")
        ax.set_ylabel(metric_tex(case))
        ax.set_title(title + " (p: fitted order)", fontsize=10)
        ax.legend(fontsize=6)
    fig.tight_layout()
    p = os.path.join(chart_dir, f"verify_convergence{tag}.png")
    fig.savefig(p, dpi=110)
    plt.close(fig)
    made.append(p)
    # Stability map.
    stab = stability_table(results)
    if stab:
        p = os.path.join(chart_dir, f"verify_stability{tag}.png")
        stability_chart(stab, p, plt)
        made.append(p)
    return made


STAB_COLOURS = {"ok": "#4caf50", "asymmetric": "#ffeb3b", "floored": "#ff9800",
                "stalled": "#e57373", "failed": "#b71c1c", "not run": "#e0e0e0"}


def stability_table(results):
    """case -> scheme -> entry."""
    tab = {}
    for r in results:
        if not r.get("stability"):
            continue
        e = {"outcome": outcome(r), "t_survived": r.get("t_survived"),
             "time_end": r["time_end"], "floored_fraction": r.get("floored_fraction"),
             "floored_fraction_max": r.get("floored_fraction_max"),
             "floored_source": r.get("floored_source"), "fallbacks": r.get("fallbacks"), "t_sym_break": r.get("t_sym_break"),
             "sym_last": r.get("sym"), "resolution": r["resolution"], "id": r["id"],
             "wall_s": r.get("wall_s")}
        tab.setdefault(r["stability"], {})[r["scheme"]] = e
    return tab


def case_order(c):
    order = ["orszag_tang_2d", "orszag_tang_3d_t4", "orszag_tang_3d_32", "blast_beta2e0", "blast_beta2e-1",
             "blast_beta2e-2", "blast_beta2e-3", "blast_beta2e-4", "field_loop_x10", "sedov_B"]
    return order.index(c) if c in order else len(order)


def stability_chart(tab, path, plt):
    from matplotlib.patches import Patch
    cases = sorted(tab, key=case_order)
    schemes = sorted({s for c in tab.values() for s in c},
                     key=lambda s: (s.split("-")[1], MHD_SCHEMES.index(s.split("-")[0])))
    fig, ax = plt.subplots(figsize=(1.45 * len(cases) + 2.2, 0.55 * len(schemes) + 1.8))
    for i, sch in enumerate(schemes):
        for j, c in enumerate(cases):
            e = tab[c].get(sch, {"outcome": "not run"})
            ax.add_patch(plt.Rectangle((j, i), 1, 1, color=STAB_COLOURS[e["outcome"]],
                                       ec="white"))
            if e["outcome"] != "not run":
                txt = f"t={e['t_survived']:.3g}"
                if e.get("floored_fraction"):
                    txt += f"\nfl {100 * e['floored_fraction']:.1f}%"
                if e.get("fallbacks"):
                    txt += f"\nfb {e['fallbacks']:.2g}"
                if e.get("t_sym_break") is not None:
                    txt += f"\nsym@{e['t_sym_break']:.3g}"
                ax.text(j + 0.5, i + 0.5, txt, ha="center", va="center", fontsize=6.5)
    ax.set_xlim(0, len(cases))
    ax.set_ylim(0, len(schemes))
    ax.set_xticks(np.arange(len(cases)) + 0.5)
    labels = {"orszag_tang_2d": "OT 2D 32², t 4", "orszag_tang_3d_t4": "OT 3D 16³, t 4",
              "orszag_tang_3d_32": "OT 3D 32³, t 1", "field_loop_x10": "field loop ×10",
              "sedov_B": "Sedov, B = 0.1"}
    for c in cases:
        if c.startswith("blast_beta"):
            labels[c] = "blast β = " + format(float(c[len("blast_beta"):]), "g")
    ax.set_xticklabels([labels.get(c, c) for c in cases], rotation=30, ha="right", fontsize=8)
    ax.set_yticks(np.arange(len(schemes)) + 0.5)
    ax.set_yticklabels(schemes, fontsize=8)
    ax.invert_yaxis()
    ax.legend(handles=[Patch(color=v, label=k) for k, v in STAB_COLOURS.items()],
              loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)
    ax.set_title("Stability map: time survived (t), share on the u floor at the end (fl), "
                 "HLLD->HLL fallbacks (fb), first symmetry break (sym@)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def print_tables(data, log):
    for key, per in data["pareto"].items():
        log(f"\n{key}: error, seconds (resolution)")
        for sch, v in sorted(per.items()):
            pts = "  ".join(f"{p['resolution']}: {p['error']:.3e} {p[TIME_AXIS['key']]:.1f}s"
                            for p in v["points"])
            o = v["order"]
            log(f"  {sch:11s} {pts}" + (f"  order {o:.2f}" if o is not None else ""))
    log(f"\n(time axis: {TIME_AXIS['key']})\nstability: outcome t_survived floored% "
        "fallbacks t_sym_break")
    for c in sorted(data["stability"], key=case_order):
        for sch, e in sorted(data["stability"][c].items()):
            ff = e.get("floored_fraction")
            log(f"  {c:18s} {sch:11s} {e['outcome']:10s} {e.get('t_survived')} "
                f"{'' if ff is None else f'{100 * ff:.2f}%'} {e.get('fallbacks')} "
                f"{e.get('t_sym_break')}")


def fmt(x, spec=".3g"):
    return "–" if x is None else format(x, spec)


def markdown_tables(data):
    """The Pareto, error and stability tables as Markdown (docs/accuracy.md is made from it)."""
    tkey = TIME_AXIS["key"]
    lines = []
    for key, per in data["pareto"].items():
        case, t = key.split("@")
        reso = sorted({p["resolution"] for v in per.values() for p in v["points"]})
        lines += [f"\n#### {case}, t = {t}: {metric_of(case)} / {tkey} (resolution)\n",
                  "| scheme | " + " | ".join(f"res {n}" for n in reso) + " | order |",
                  "|---" * (2 + len(reso)) + "|"]
        for sch, v in sorted(per.items(), key=lambda kv: scheme_key(kv[0])):
            at = {p["resolution"]: p for p in v["points"]}
            cells = [f"{at[n]['error']:.3g} / {at[n][tkey]:.3g} s" if n in at else ""
                     for n in reso]
            lines.append(f"| {sch} | " + " | ".join(cells) + f" | {fmt(v['order'], '.2f')} |")
    lines += ["\n#### Further errors (highest resolution run of each scheme)\n",
              "| case | scheme | res | t | L1 rho | L1 P | L1 \\|B\\| | other | "
              "mean / max h\\|div B\\|/\\|B\\| | energy error | µs/update |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    best = {}
    for r in data["runs"]:
        if r.get("status") == "ok" and r["group"] == "accuracy":
            k = (r["case"], r["scheme"])
            if k not in best or r["resolution"] > best[k]["resolution"]:
                best[k] = r
    for (case, sch), r in sorted(best.items()):
        for tk, e in r.get("evals", {}).items():
            if e.get("status") != "ok":
                continue
            other = []
            if "max_dBx" in e:
                other.append(f"max\\|Bx-0.75\\| {e['max_dBx']:.2g}")
            if "P_centre_kernel" in e and tk == "1":
                other.append(f"P_c {e['P_centre_kernel']:.3f}, peak {e['P_centre_peak']:.3f}"
                             + (f" (reference peak {e['P_centre_peak_reference']:.3f})"
                                if "P_centre_peak_reference" in e else ""))
                if "centre" in e:
                    c = e["centre"]
                    other.append(f"half-peak region aspect {c['aspect']:.2f}, "
                                 f"{c['major'] / c['spacing']:.0f}x{c['minor'] / c['spacing']:.0f} "
                                 "spacings" + (" (open)" if c["open"] else "")
                                 + (f", crowding {c['crowding']:.2f}" if "crowding" in c else "")
                                 + (f" (reference aspect {e['centre_reference']['aspect']:.2f})"
                                    if "centre_reference" in e else ""))
            if "sym" in e:
                other.append(f"sym {e['sym']:.1e}")
            if case == "field_loop_2d" and r.get("emag_ratio") is not None:
                other.append(f"E_mag ratio {r['emag_ratio']:.3f}")
            lines.append(f"| {case} | {sch} | {r['resolution']} | {tk} | {fmt(e.get('L1_rho'))} "
                         f"| {fmt(e.get('L1_P'))} | {fmt(e.get('L1_B'))} | {'; '.join(other)} "
                         f"| {fmt(r.get('divb_mean'), '.2g')} / {fmt(r.get('divb_max'), '.2g')} "
                         f"| {fmt(r.get('energy_error'), '.2g')} "
                         f"| {fmt(r.get('us_per_update'), '.3g')} |")
    lines += ["\n#### Stability\n",
              "| case | scheme | res | outcome | survived to | on floor at end | "
              "fallbacks | symmetry breaks at (last sym) |", "|---|---|---|---|---|---|---|---|"]
    for c in sorted(data["stability"], key=case_order):
        for sch, e in sorted(data["stability"][c].items(),
                             key=lambda kv: (kv[0].split("-")[1],
                                             MHD_SCHEMES.index(kv[0].split("-")[0]))):
            ff, fm = e.get("floored_fraction"), e.get("floored_fraction_max")
            fl = "–" if ff is None else f"{100 * ff:.2f} %" + (
                f" ({100 * fm:.2f} %)" if fm is not None else "")
            sym = e.get("t_sym_break")
            has_sym = e.get("sym_last") is not None
            last = f" ({e['sym_last']:.1e})" if has_sym else ""
            lines.append(f"| {c} | {sch} | {e['resolution']} | {e['outcome']} | "
                         f"{fmt(e.get('t_survived'))} / {e['time_end']:g} | {fl} | "
                         f"{fmt(e.get('fallbacks'), 'd') if e.get('fallbacks') is not None else '–'}"
                         f" | {fmt(sym) if sym is not None else ('none' if has_sym else 'n/a')}"
                         f"{last} |")
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------------------------


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a few small runs (the test suite)")
    ap.add_argument("--out", help="output folder (default output/verify, or a temp dir with "
                    "--quick)")
    ap.add_argument("--jobs", type=int, default=1, help="runs at once (default 1)")
    ap.add_argument("--threads", type=int, default=1, help="threads per run (default 1)")
    ap.add_argument("--vpmhd", default=os.path.join(ROOT, "build", "vpmhd"))
    ap.add_argument("--reference-bin", default=os.path.join(ROOT, "build", "vpmhd_reference"))
    ap.add_argument("--references", help="reference folder (default output/references; "
                    "with --quick OUT/references, made there)")
    ap.add_argument("--charts", help="folder for the PNGs (default docs/, with --quick OUT)")
    ap.add_argument("--only", help="run only ids containing this string")
    ap.add_argument("--max-run-seconds", type=float, default=None,
                    help="kill a run after this long (default 900, quick 120)")
    ap.add_argument("--analyse-only", action="store_true", help="run nothing; analyse")
    ap.add_argument("--time-axis", choices=("cpu", "wall"), default="cpu",
                    help="the charts' time: the run's CPU time (default; on a shared machine "
                    "the wall time counts other jobs) or its wall time")
    ap.add_argument("--check", metavar="FILE", help="check a verify.json and exit")
    args = ap.parse_args(argv)
    TIME_AXIS["key"] = "cpu_s" if args.time_axis == "cpu" else "wall_s"

    if args.check:
        problems = check(args.check)
        for p in problems:
            print(p, file=sys.stderr)
        print(f"{args.check}: {'complete and finite' if not problems else 'INCOMPLETE'}")
        return 0 if not problems else 1

    out = args.out or (tempfile.mkdtemp(prefix="vpmhd_verify_") if args.quick
                       else os.path.join(ROOT, "output", "verify"))
    out = os.path.abspath(out)
    os.makedirs(out, exist_ok=True)
    chart_dir = os.path.abspath(args.charts or (out if args.quick else os.path.join(ROOT, "docs")))
    os.makedirs(chart_dir, exist_ok=True)
    ref_dir = args.references or (os.path.join(out, "references") if args.quick
                                  else os.path.join(ROOT, "output", "references"))
    os.makedirs(ref_dir, exist_ok=True)
    max_s = args.max_run_seconds or (120.0 if args.quick else 900.0)
    logf = open(os.path.join(out, "verify.log"), "a")

    def log(msg):
        print(msg, flush=True)
        logf.write(msg + "\n")
        logf.flush()

    for b in (args.vpmhd,) + ((args.reference_bin,) if args.quick else ()):
        if not os.access(b, os.X_OK):
            log(f"{b}: not an executable (build it: cmake --build build)")
            return 2
    runs = matrix(args.quick)
    if args.only:
        runs = [r for r in runs if args.only in r["id"]]
    t0 = time.time()
    refs = find_references(args.quick, ref_dir, args.reference_bin, log)
    if not args.analyse_only:
        run_all(runs, out, args.vpmhd, args.jobs, args.threads, max_s, log)
    results = [analyse(r, out, refs) for r in runs]
    for r in results:
        ff = r.get("floored_fraction")
        if ff is not None and ff > FLOOR_WARN:
            log(f"warning: {r['id']} ends with {100 * ff:.1f}% of particles on the u floor")
    tag = "" if not args.quick else "_quick"
    data = {"mode": "quick" if args.quick else "full", "vpmhd": args.vpmhd,
            "references": {k: v for k, v in refs.items()}, "runs_expected": len(runs),
            "runs": results,
            "pareto": pareto_summary(results), "stability": stability_table(results)}
    data["charts"] = charts(results, chart_dir, tag)
    data["driver_wall_s"] = time.time() - t0
    jpath = os.path.join(out, "verify.json")
    with open(jpath + ".tmp", "w") as fh:
        json.dump(data, fh, indent=1, allow_nan=True)
    os.replace(jpath + ".tmp", jpath)
    print_tables(data, log)
    with open(os.path.join(out, "verify_tables.md"), "w") as fh:
        fh.write(markdown_tables(data))
    for c in data["charts"]:
        log(f"wrote {c}")
    log(f"wrote {os.path.join(out, 'verify_tables.md')}")
    log(f"wrote {jpath}")
    if args.quick:
        problems = check(jpath)
        for p in problems:
            log(f"check: {p}")
        return 0 if not problems else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
