#!/usr/bin/python3
"""Per-thread timeline and metrics of one dumped step's task graph.

    task_timeline.py OUTPUT_DIR [--step N] [--out PNG] [--json METRICS.json] [--threads T]

Reads OUTPUT_DIR/tasks_step_NNNNNN.csv (written by `vpmhd run ... --dump-tasks N`) and
tasks_step_NNNNNN_deps.csv, draws one row per thread with a rectangle per task coloured by type,
prints a table of time per task type and the step's metrics (see docs/task_dumps.md), and
stores the metrics as JSON. Default step: the first dumped step found; default PNG
OUTPUT_DIR/tasks_step_NNNNNN.png; default JSON OUTPUT_DIR/tasks_step_NNNNNN_metrics.json.

Everything is numpy and sweep lines, so ~10^4-10^5 tasks take well under a second (plus
matplotlib's drawing).
"""
import argparse
import glob
import json
import os
import re
import sys

import numpy as np

# Order of the step's passes (tasks/task_types.hpp): fixes the colours and the table order.
TYPE_ORDER = [
    "drift", "density_self", "density_pair", "ghost", "gradient_self", "gradient_pair", "gradient_ghost",
    "vp_smooth_self", "vp_smooth_pair", "smooth_ghost", "cg_self", "cg_pair", "cg_ghost",
    "flux_self", "flux_pair", "end_flux", "kick", "timestep",
]
# One hue per pass (self dark, pair light, ghost grey-ish); flux and vp_smooth clearly apart.
TYPE_COLOURS = {
    "drift": "#1f77b4", "density_self": "#6baed6", "density_pair": "#c6dbef", "ghost": "#08306b",
    "gradient_self": "#2ca02c", "gradient_pair": "#a1d99b", "gradient_ghost": "#00441b",
    "vp_smooth_self": "#9467bd", "vp_smooth_pair": "#cbb3e6", "smooth_ghost": "#3f007d",
    "cg_self": "#ff7f0e", "cg_pair": "#fdd0a2", "cg_ghost": "#7f2704",
    "flux_self": "#d62728", "flux_pair": "#fc9272", "end_flux": "#67000d",
    "kick": "#e7ba52", "timestep": "#8c6d31",
}
SMOOTH_TYPES = ("vp_smooth_self", "vp_smooth_pair")
FLUX_TYPES = ("flux_self", "flux_pair")


def find_step(outdir, step):
    if step is not None:
        return step
    steps = []
    for f in glob.glob(os.path.join(outdir, "tasks_step_*.csv")):
        m = re.fullmatch(r"tasks_step_(\d+)\.csv", os.path.basename(f))
        if m:
            steps.append(int(m.group(1)))
    if not steps:
        sys.exit(f"task_timeline.py: no tasks_step_NNNNNN.csv in {outdir} (run vpmhd with --dump-tasks N)")
    return min(steps)


def load_tasks(path):
    """Columns step,task_id,type,cell_i,cell_j,depth,count,thread,start_ns,end_ns[,rank] as numpy arrays.

    With ranks, each (rank, thread) becomes one row: `thread` is renumbered rank by rank."""
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [ln.rstrip("\n").split(",") for ln in f if ln.strip()]
    want = ["step", "task_id", "type", "cell_i", "cell_j", "depth", "count", "thread", "start_ns", "end_ns"]
    if header not in (want, want + ["rank"]):
        sys.exit(f"task_timeline.py: {path}: unexpected header {header}, expected {want} (and rank)")
    want = header
    if not rows:
        sys.exit(f"task_timeline.py: {path} holds no tasks")
    cols = list(zip(*rows))
    d = {}
    for k, name in enumerate(want):
        d[name] = np.array(cols[k]) if name == "type" else np.array(cols[k], dtype=np.int64)
    if "rank" in d and d["rank"].max() > 0:
        per_rank = d["thread"].max() + 1
        d["thread"] = d["rank"] * per_rank + d["thread"]
    return d


def load_deps(path):
    if not os.path.exists(path):
        return None
    a = np.loadtxt(path, delimiter=",", skiprows=1, dtype=np.int64, ndmin=2)
    return a.reshape(-1, 2)


def union_length(starts, ends):
    """Total length of the union of intervals [s, e)."""
    if len(starts) == 0:
        return 0
    o = np.argsort(starts, kind="stable")
    s, e = starts[o], ends[o]
    run_end = np.maximum.accumulate(e)
    # an interval starts a new cluster when it begins after everything before it ended
    new = np.ones(len(s), dtype=bool)
    new[1:] = s[1:] > run_end[:-1]
    idx = np.flatnonzero(new)
    cluster_end = np.append(idx[1:] - 1, len(s) - 1)
    return int(np.sum(run_end[cluster_end] - s[idx]))


def both_running(sa, ea, sb, eb):
    """Sweep line: total time during which >= 1 interval of set A and >= 1 of set B are open."""
    if len(sa) == 0 or len(sb) == 0:
        return 0
    t = np.concatenate([sa, ea, sb, eb])
    da = np.concatenate([np.ones_like(sa), -np.ones_like(ea), np.zeros_like(sb), np.zeros_like(eb)])
    db = np.concatenate([np.zeros_like(sa), np.zeros_like(ea), np.ones_like(sb), -np.ones_like(eb)])
    o = np.argsort(t, kind="stable")
    t, ca, cb = t[o], np.cumsum(da[o]), np.cumsum(db[o])
    seg = np.diff(t)
    on = (ca[:-1] > 0) & (cb[:-1] > 0)
    return int(np.sum(seg[on]))


def critical_path(task_id, dur, deps):
    """Longest dependency chain, weighted by measured durations (a lower bound on the span with
    any number of threads). Task ids are a topological order of the graph (tasks/graph.cpp)."""
    if deps is None or len(deps) == 0:
        return int(dur.max()), 0
    n = int(max(task_id.max(), deps.max())) + 1
    w = np.zeros(n, dtype=np.int64)
    w[task_id] = dur
    o = np.lexsort((deps[:, 0], deps[:, 1]))  # group edges by their target
    frm, to = deps[o, 0], deps[o, 1]
    if np.any(frm >= to):  # not in index order: fall back to an explicit topological sort
        return _critical_path_toposort(n, w, deps), 0
    finish = w.copy()
    # process targets in increasing id; edges of one target are contiguous
    bounds = np.flatnonzero(np.diff(to)) + 1
    starts = np.concatenate([[0], bounds])
    stops = np.concatenate([bounds, [len(to)]])
    tgt = to[starts]
    ptr = 0
    for k in range(n):
        if ptr < len(tgt) and tgt[ptr] == k:
            finish[k] = w[k] + finish[frm[starts[ptr]:stops[ptr]]].max()
            ptr += 1
    return int(finish.max()), int(np.argmax(finish))


def _critical_path_toposort(n, w, deps):
    from collections import deque
    indeg = np.bincount(deps[:, 1], minlength=n)
    succ = [[] for _ in range(n)]
    for a, b in deps:
        succ[a].append(b)
    finish = w.copy()
    q = deque(np.flatnonzero(indeg == 0).tolist())
    indeg = indeg.copy()
    while q:
        a = q.popleft()
        for b in succ[a]:
            finish[b] = max(finish[b], finish[a] + w[b])
            indeg[b] -= 1
            if indeg[b] == 0:
                q.append(b)
    return int(finish.max())


def analyse(d, deps, nthreads=None):
    start, end = d["start_ns"], d["end_ns"]
    types = d["type"]
    # A recv record spans from the moment its cell was ready to the message's unpacking, done
    # by the communication thread: waiting, not work of the thread that started it.
    wait = np.where(types == "recv", end - start, 0)
    dur = np.where(types == "recv", 0, end - start)
    thread = d["thread"]
    t0, t1 = int(start.min()), int(end.max())
    span = t1 - t0
    thread_ids = np.unique(thread)
    if nthreads is None:
        nthreads = len(thread_ids)
    capacity = nthreads * span
    busy_total = int(dur.sum())

    m = {"step": int(d["step"][0]), "tasks": int(len(dur)), "span_ms": span * 1e-6, "threads": int(nthreads),
         "thread_ids": [int(x) for x in thread_ids]}
    per_thread = {}
    for tid in thread_ids:
        sel = thread == tid
        s, e = start[sel], end[sel]
        o = np.argsort(s)
        s, e = s[o], e[o]
        gaps = s[1:] - e[:-1]
        lead, tail = int(s[0] - t0), int(t1 - e[-1])
        per_thread[int(tid)] = {
            "tasks": int(sel.sum()),
            "busy_ms": float(dur[sel].sum()) * 1e-6,
            "busy_fraction": float(dur[sel].sum()) / span if span > 0 else 0.0,
            "idle_before_first_ms": lead * 1e-6,
            "idle_after_last_ms": tail * 1e-6,
            "largest_gap_ms": float(gaps.max()) * 1e-6 if len(gaps) else 0.0,
            "largest_gap_at_ms": float(e[:-1][np.argmax(gaps)] - t0) * 1e-6 if len(gaps) else None,
            # overlapping tasks on one thread would mean nested execution (not expected)
            "self_overlap_ms": float(np.clip(-gaps, 0, None).sum()) * 1e-6 if len(gaps) else 0.0,
        }
    m["per_thread"] = per_thread
    m["busy_ms"] = busy_total * 1e-6
    m["busy_fraction"] = busy_total / capacity if capacity > 0 else 0.0
    m["outside_tasks_ms"] = (capacity - busy_total) * 1e-6
    m["outside_tasks_fraction"] = 1.0 - m["busy_fraction"]
    m["parallelism"] = busy_total / span if span > 0 else 0.0  # mean number of tasks running
    m["recv_wait_ms"] = float(wait.sum()) * 1e-6
    m["recv_wait_max_ms"] = float(wait.max()) * 1e-6 if len(wait) else 0.0
    m["send_fraction"] = float(dur[types == "send"].sum()) / capacity if capacity > 0 else 0.0

    # per type
    table = {}
    present = [t for t in TYPE_ORDER if np.any(types == t)] + sorted(set(types.tolist()) - set(TYPE_ORDER))
    for t in present:
        sel = types == t
        tot = int(dur[sel].sum())
        table[t] = {"count": int(sel.sum()), "total_ms": tot * 1e-6, "mean_us": tot / sel.sum() * 1e-3,
                    "max_us": float(dur[sel].max()) * 1e-3,
                    "share": tot / capacity if capacity > 0 else 0.0,
                    "first_start_ms": float(start[sel].min() - t0) * 1e-6,
                    "last_end_ms": float(end[sel].max() - t0) * 1e-6}
    m["types"] = table

    # overlap of the VP smoothing pass and the flux pass
    sm = np.isin(types, SMOOTH_TYPES)
    fx = np.isin(types, FLUX_TYPES)
    m["smooth_tasks"] = int(sm.sum())
    m["flux_tasks"] = int(fx.sum())
    if sm.any() and fx.any():
        last_smooth_end = int(end[sm].max())
        m["smooth_flux_overlap_ms"] = both_running(start[sm], end[sm], start[fx], end[fx]) * 1e-6
        m["flux_started_before_last_smooth_end"] = int(np.sum(start[fx] < last_smooth_end))
        m["smooth_union_ms"] = union_length(start[sm], end[sm]) * 1e-6
        m["flux_union_ms"] = union_length(start[fx], end[fx]) * 1e-6
        m["last_smooth_end_ms"] = (last_smooth_end - t0) * 1e-6
        m["first_flux_start_ms"] = float(start[fx].min() - t0) * 1e-6
    else:  # no smoothing pass in this scheme
        m["smooth_flux_overlap_ms"] = 0.0
        m["flux_started_before_last_smooth_end"] = None
        m["smooth_union_ms"] = m["flux_union_ms"] = None
        m["last_smooth_end_ms"] = m["first_flux_start_ms"] = None

    # dependency order: no task starts before each of its predecessors ended
    tid = d["task_id"]
    uniq, cnt = np.unique(tid, return_counts=True)
    m["tasks_run_more_than_once"] = int(np.sum(cnt > 1))
    if deps is not None:
        n = int(max(tid.max(), deps.max() if len(deps) else 0)) + 1
        ran = np.zeros(n, dtype=bool)
        ran[tid] = True
        s_of = np.full(n, np.iinfo(np.int64).min)
        e_of = np.full(n, np.iinfo(np.int64).max)
        s_of[tid] = start
        e_of[tid] = end
        ok_edges = ran[deps[:, 0]] & ran[deps[:, 1]]
        viol = ok_edges & (s_of[deps[:, 1]] < e_of[deps[:, 0]])
        m["edges"] = int(len(deps))
        m["edges_with_unrecorded_task"] = int(np.sum(~ok_edges))
        m["tasks_in_graph_not_recorded"] = int(n - ran.sum())
        m["dependency_violations"] = int(viol.sum())
        if viol.any():
            k = np.flatnonzero(viol)[:5]
            m["first_violations"] = [{"from": int(deps[i, 0]), "to": int(deps[i, 1]),
                                      "early_by_ns": int(e_of[deps[i, 0]] - s_of[deps[i, 1]])} for i in k]
        cp, _ = critical_path(tid, dur, deps)
        m["critical_path_ms"] = cp * 1e-6
    else:
        m["edges"] = None
        m["dependency_violations"] = None
        m["critical_path_ms"] = None
    return m


def plot(d, m, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Patch

    start = (d["start_ns"] - d["start_ns"].min()) * 1e-6
    end = (d["end_ns"] - d["start_ns"].min()) * 1e-6
    types = d["type"]
    thread_ids = m["thread_ids"]
    row = {t: k for k, t in enumerate(thread_ids)}
    rows = np.array([row[int(t)] for t in d["thread"]])
    present = list(m["types"].keys())
    colour = {t: TYPE_COLOURS.get(t, "#000000") for t in present}

    fig, ax = plt.subplots(figsize=(14, 1.2 + 0.8 * len(thread_ids)), constrained_layout=True)
    h = 0.8
    for t in present:
        sel = types == t
        x0, x1, y = start[sel], end[sel], rows[sel]
        verts = np.stack([np.stack([x0, y - h / 2], 1), np.stack([x1, y - h / 2], 1),
                          np.stack([x1, y + h / 2], 1), np.stack([x0, y + h / 2], 1)], 1)
        ax.add_collection(PolyCollection(verts, facecolors=colour[t], edgecolors="none", linewidths=0))
    ax.set_xlim(0, m["span_ms"])
    ax.set_ylim(-0.6, len(thread_ids) - 0.4)
    ax.set_yticks(range(len(thread_ids)))
    ax.set_yticklabels([f"thread {t}\n{100 * m['per_thread'][t]['busy_fraction']:.0f}% busy" for t in thread_ids])
    ax.invert_yaxis()
    ax.set_xlabel("time since the step's first task [ms]")
    ov = m["smooth_flux_overlap_ms"]
    title = (f"step {m['step']}: {m['tasks']} tasks on {m['threads']} threads, span {m['span_ms']:.2f} ms, "
             f"busy {100 * m['busy_fraction']:.1f}%")
    if m["flux_started_before_last_smooth_end"] is not None:
        title += f", vp_smooth/flux overlap {ov:.2f} ms ({m['flux_started_before_last_smooth_end']} flux tasks early)"
    if m.get("critical_path_ms") is not None:
        title += f", critical path {m['critical_path_ms']:.2f} ms"
    ax.set_title(title, fontsize=10)
    if m.get("last_smooth_end_ms") is not None:
        ax.axvline(m["last_smooth_end_ms"], color="k", lw=0.8, ls="--")
    ax.legend(handles=[Patch(color=colour[t], label=t) for t in present], loc="upper left",
              bbox_to_anchor=(1.0, 1.0), fontsize=8, frameon=False)
    fig.savefig(png, dpi=130)
    plt.close(fig)


def report(m):
    print(f"step {m['step']}: {m['tasks']} tasks, {m['threads']} threads (ids {m['thread_ids']}), "
          f"span {m['span_ms']:.3f} ms")
    print(f"{'type':<16}{'count':>8}{'total ms':>11}{'mean us':>10}{'max us':>10}{'share':>8}"
          f"{'first ms':>10}{'last ms':>10}")
    for t, r in m["types"].items():
        print(f"{t:<16}{r['count']:>8}{r['total_ms']:>11.3f}{r['mean_us']:>10.1f}{r['max_us']:>10.1f}"
              f"{100 * r['share']:>7.1f}%{r['first_start_ms']:>10.3f}{r['last_end_ms']:>10.3f}")
    print(f"{'all tasks':<16}{m['tasks']:>8}{m['busy_ms']:>11.3f}{'':>10}{'':>10}{100 * m['busy_fraction']:>7.1f}%")
    for t, r in m["per_thread"].items():
        print(f"thread {t}: {r['tasks']} tasks, busy {r['busy_ms']:.3f} ms = {100 * r['busy_fraction']:.1f}% of the span; "
              f"idle before first {r['idle_before_first_ms']:.3f} ms, after last {r['idle_after_last_ms']:.3f} ms, "
              f"largest gap {r['largest_gap_ms']:.3f} ms"
              + (f" at {r['largest_gap_at_ms']:.3f} ms" if r["largest_gap_at_ms"] is not None else ""))
    print(f"busy_fraction = {m['busy_fraction']:.4f}")
    print(f"outside_tasks_ms = {m['outside_tasks_ms']:.3f}  ({100 * m['outside_tasks_fraction']:.1f}% of threads x span)")
    print(f"parallelism = {m['parallelism']:.3f}  (mean tasks running)")
    if m["recv_wait_ms"] > 0 or m["send_fraction"] > 0:
        print(f"send_fraction = {m['send_fraction']:.4f}  (packing and posting halo messages, of threads x span)")
        print(f"recv_wait_ms = {m['recv_wait_ms']:.3f}  (ready cells waiting for their message, summed; "
              f"longest {m['recv_wait_max_ms']:.3f} ms)")
    if m["critical_path_ms"] is not None:
        print(f"critical_path_ms = {m['critical_path_ms']:.3f}")
    if m["flux_started_before_last_smooth_end"] is None:
        print("smooth_flux_overlap_ms = 0 (no vp_smooth tasks in this step)")
        print("flux_started_before_last_smooth_end = n/a")
    else:
        print(f"smooth_flux_overlap_ms = {m['smooth_flux_overlap_ms']:.3f}  "
              f"(vp_smooth running {m['smooth_union_ms']:.3f} ms, flux running {m['flux_union_ms']:.3f} ms; "
              f"last vp_smooth ends {m['last_smooth_end_ms']:.3f} ms, first flux starts {m['first_flux_start_ms']:.3f} ms)")
        print(f"flux_started_before_last_smooth_end = {m['flux_started_before_last_smooth_end']} of {m['flux_tasks']}")
    if m["tasks_run_more_than_once"]:
        print(f"WARNING: {m['tasks_run_more_than_once']} task ids appear more than once")
    if m["dependency_violations"] is None:
        print("dependency_violations = n/a (no _deps.csv)")
    else:
        if m["tasks_in_graph_not_recorded"]:
            print(f"WARNING: {m['tasks_in_graph_not_recorded']} tasks of the graph have no record")
        print(f"dependency_violations = {m['dependency_violations']}  (over {m['edges']} edges)")
        for v in m.get("first_violations", []):
            print(f"  task {v['to']} started {v['early_by_ns']} ns before its predecessor {v['from']} ended")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir")
    ap.add_argument("--step", type=int, default=None, help="dumped step (default: the first found)")
    ap.add_argument("--out", default=None, help="timeline PNG (default OUTPUT_DIR/tasks_step_N.png)")
    ap.add_argument("--json", default=None, help="metrics JSON (default OUTPUT_DIR/tasks_step_N_metrics.json)")
    ap.add_argument("--threads", type=int, default=None,
                    help="threads of the run (default: the number of threads that ran a task)")
    ap.add_argument("--no-plot", action="store_true", help="metrics only")
    a = ap.parse_args(argv)
    step = find_step(a.outdir, a.step)
    stem = os.path.join(a.outdir, f"tasks_step_{step:06d}")
    if not os.path.exists(stem + ".csv"):
        sys.exit(f"task_timeline.py: {stem}.csv not found")
    d = load_tasks(stem + ".csv")
    deps = load_deps(stem + "_deps.csv")
    m = analyse(d, deps, a.threads)
    report(m)
    png = a.out or stem + ".png"
    js = a.json or stem + "_metrics.json"
    if not a.no_plot:
        plot(d, m, png)
        print(f"wrote {png}")
    with open(js, "w") as f:
        json.dump(m, f, indent=1)
    print(f"wrote {js}")
    return 1 if m["dependency_violations"] else 0


if __name__ == "__main__":
    sys.exit(main())
