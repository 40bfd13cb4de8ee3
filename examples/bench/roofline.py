#!/usr/bin/env python3
"""The roofline of a step (docs/performance.md, "Roofline"): floating-point operations, memory
accesses and memory traffic per particle update for each pass, counted, against the core's
arithmetic rate and memory bandwidth measured with the same build (vpmhd_machine).

How it counts: the run is executed under Valgrind's callgrind with its cache simulator and
per-instruction costs. Each executed instruction of the vpmhd binary is classified from its
disassembly (objdump): a scalar double add, subtract, multiply, divide, square root, min or max
is one operation, a packed one one per lane (two for xmm, four for ymm), a fused multiply-add
two per lane. Instructions are attributed to the function they belong to, and a function to a
pass by its name (the pair walks carry the pass in their template arguments); a helper shared
by passes (the kernel, the Riemann solver) is split among its callers in proportion to the
instructions each call edge executed. Bytes from memory are the simulated last-level misses
(read and write misses, each a line brought in; the write-back of a dirty line is not counted,
so the traffic is at most twice this) times the 64-byte line, with the first and last cache
levels as the kernel describes them (/sys/devices/system/cpu/cpu0/cache). Two runs that differ
only in their number of steps are subtracted, so start-up is excluded. Times per pass come from a task dump of the same
configuration run natively (docs/task_dumps.md).

    /usr/bin/python3 examples/bench/roofline.py --build build [--schemes direct,vp]
        [--resolution 128] [--out roofline.json]
"""
import argparse
import csv
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from collections import defaultdict

EVENTS = ["Ir", "Dr", "Dw", "I1mr", "D1mr", "D1mw", "ILmr", "DLmr", "DLmw"]
GROUPS = ["density", "gradient", "scheme", "flux", "other"]
FLOP_OPS = {"add", "sub", "mul", "div", "sqrt", "min", "max"}


def classify(mnemonic, operands):
    """(floating-point operations, divisions and square roots) of one double-precision instruction."""
    m = mnemonic[1:] if mnemonic.startswith("v") and mnemonic not in ("vzeroupper",) else mnemonic
    lanes = 4 if "ymm" in operands else 2
    fm = re.fullmatch(r"f(n?)m(add|sub)\d{3}(sd|pd)", m)
    if fm:
        n = 1 if fm.group(3) == "sd" else lanes
        return 2 * n, 0
    mm = re.fullmatch(r"(add|sub|mul|div|sqrt|min|max)(sd|pd)", m)
    if not mm:
        return 0, 0
    n = 1 if mm.group(2) == "sd" else lanes
    return n, (n if mm.group(1) in ("div", "sqrt") else 0)


def disassemble(binary):
    """address -> (flops, divisions and square roots) for the FP instructions of the binary."""
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", binary], capture_output=True, text=True,
                         check=True).stdout
    table = {}
    for line in out.splitlines():
        mt = re.match(r"\s*([0-9a-f]+):\s+(\S+)\s*(.*)", line)
        if not mt:
            continue
        fl, ds = classify(mt.group(2), mt.group(3))
        if fl:
            table[int(mt.group(1), 16)] = (fl, ds)
    return table


class Profile:
    """Self costs per function and the call edges of one callgrind output file."""

    def __init__(self, path, binary, fp_table):
        self.names = {}
        self.self_cost = defaultdict(lambda: [0] * (len(EVENTS) + 2))  # events + flops + divsqrt
        self.edges = defaultdict(lambda: defaultdict(int))  # callee -> caller -> inclusive Ir
        objs, fns = {}, {}
        ob = fn = None
        cfn = None
        last = [0, 0]
        skip_next = False
        ob_is_bin = False
        bin_real = os.path.realpath(binary)

        def ref(table, text):
            mt = re.match(r"\((\d+)\)(?:\s+(.*))?", text)
            if mt.group(2) is not None:
                table[mt.group(1)] = mt.group(2)
            return mt.group(1)

        def pos(tok, k):
            if tok == "*":
                return last[k]
            if tok[0] in "+-":
                return last[k] + int(tok, 0)
            return int(tok, 0)

        with open(path) as fh:
            for line in fh:
                line = line.rstrip("\n")
                if not line or line[0] == "#":
                    continue
                c = line[0]
                if c.isdigit() or c in "+-*":
                    parts = line.split()
                    a = pos(parts[0], 0)
                    b = pos(parts[1], 1)
                    costs = [int(x) for x in parts[2:]]
                    if skip_next:  # a call's inclusive cost, at the call site
                        skip_next = False
                        if cfn != fn:
                            self.edges[cfn][fn] += costs[0] if costs else 0
                        continue
                    last[0], last[1] = a, b
                    sc = self.self_cost[fn]
                    for k, v in enumerate(costs):
                        sc[k] += v
                    if ob_is_bin and costs:
                        fd = fp_table.get(a)
                        if fd:
                            sc[len(EVENTS)] += fd[0] * costs[0]
                            sc[len(EVENTS) + 1] += fd[1] * costs[0]
                    continue
                if line.startswith("events:") and line.split()[1:] != EVENTS:
                    sys.exit(f"roofline.py: {path}: events {line.split()[1:]}, expected {EVENTS}")
                if line.startswith("positions:") and line.split()[1:] != ["instr", "line"]:
                    sys.exit(f"roofline.py: {path}: positions {line.split()[1:]}, expected instr line")
                key, _, val = line.partition("=")
                if key == "ob":
                    ob = ref(objs, val)
                    ob_is_bin = os.path.realpath(objs[ob]) == bin_real
                elif key == "fn":
                    fn = ref(fns, val)
                elif key == "cfn":
                    cfn = ref(fns, val)
                elif key == "calls":
                    skip_next = True
                elif key == "cob":
                    ref(objs, val)
        self.names = fns

    def by_group(self, label):
        memo = {}

        def dist(f, stack):
            if f in memo:
                return memo[f]
            g = label(self.names.get(f, ""))
            if g:
                d = {g: 1.0}
            elif f in stack or not self.edges.get(f):
                d = {"other": 1.0}
            else:
                callers = self.edges[f]
                tot = sum(callers.values())
                d = defaultdict(float)
                if tot <= 0:
                    d["other"] = 1.0
                else:
                    for cf, w in callers.items():
                        for gg, s in dist(cf, stack | {f}).items():
                            d[gg] += s * w / tot
            memo[f] = d
            return d

        out = {g: [0.0] * (len(EVENTS) + 2) for g in GROUPS}
        for f, sc in self.self_cost.items():
            for g, s in dist(f, frozenset()).items():
                for k, v in enumerate(sc):
                    out[g][k] += s * v
        return out


def label_of(name):
    if "TimeBins" in name:
        return "other"
    if re.search(r"density_(self|pair)", name):
        return "density"
    if re.search(r"gradient_(self|pair|seen|ij)|accumulate_moment", name):
        return "gradient"
    if re.search(r"flux_(self|pair|ij)", name):
        return "flux"
    if re.search(r"TaskRunner<[^>]*>::(self|pair)\(.*\)::\{lambda", name) or "pass_pair" in name:
        return "scheme"
    return None


def cache_options():
    """callgrind's D1 and LL from the kernel's cache description: the CPUID that Valgrind reads
    inside a virtual machine can describe a last-level cache that is not there."""
    opts = []
    base = "/sys/devices/system/cpu/cpu0/cache"
    found = {}
    for idx in sorted(os.listdir(base)) if os.path.isdir(base) else []:
        d = os.path.join(base, idx)
        try:
            level = int(open(os.path.join(d, "level")).read())
            kind = open(os.path.join(d, "type")).read().strip()
            size = open(os.path.join(d, "size")).read().strip()
            ways = int(open(os.path.join(d, "ways_of_associativity")).read())
            line = int(open(os.path.join(d, "coherency_line_size")).read())
        except (OSError, ValueError):
            continue
        nbytes = int(size[:-1]) * 1024 if size.endswith("K") else int(size)
        found[(level, kind)] = (nbytes, ways, line)
    if (1, "Data") in found:
        opts.append("--D1=%d,%d,%d" % found[(1, "Data")])
    last = max((k for k in found if k[1] in ("Unified", "Data")), default=None)
    if last and last[0] > 1:
        opts.append("--LL=%d,%d,%d" % found[last])
    return opts


def run_cmd(vpmhd, scheme, res, steps, outdir, extra):
    return [vpmhd, "run", "--scene", "orszag_tang_2d", "--set", f"Scene.resolution={res}", "--set",
            f"MHD.scheme={scheme}", "--set", f"TimeIntegration.max_steps={steps}", "--set",
            f"Snapshots.directory={outdir}", "--threads", "1", "--quiet", "--overwrite"] + extra


def counted(args, scheme, steps, fp_table, tmp):
    out = os.path.join(tmp, f"cg.{scheme}.{steps}")
    cmd = ["valgrind", "--tool=callgrind", "--dump-instr=yes", "--cache-sim=yes", f"--callgrind-out-file={out}"]
    cmd += cache_options()
    cmd += run_cmd(args.vpmhd, scheme, args.resolution, steps, os.path.join(tmp, "run"), [])
    subprocess.run(cmd, check=True, capture_output=True)
    return Profile(out, args.vpmhd, fp_table).by_group(label_of)


def group_of_task(task_type):
    """The pass of a self or pair task (docs/task_dumps.md); every other task is "other"."""
    pass_name, _, shape = task_type.rpartition("_")
    if shape not in ("self", "pair"):
        return "other"
    return pass_name if pass_name in ("density", "gradient", "flux") else "scheme"


def timed(args, scheme, tmp):
    """Seconds per step of each group, from a native task dump of steps 4-5."""
    d = os.path.join(tmp, "dump")
    steps = 6
    subprocess.run(run_cmd(args.vpmhd, scheme, args.resolution, steps, d, ["--dump-tasks", "4,5"]), check=True,
                   capture_output=True)
    per = defaultdict(float)
    for st in (4, 5):
        with open(os.path.join(d, f"tasks_step_{st:06d}.csv")) as fh:
            for r in csv.DictReader(fh):
                per[group_of_task(r["type"])] += (int(r["end_ns"]) - int(r["start_ns"])) * 1e-9 / 2
    with open(os.path.join(d, "statistics.csv")) as fh:
        rows = [r for r in csv.DictReader(fh) if int(r["step"]) in (4, 5)]
    wall = sum(float(r["wall_ms"]) for r in rows) * 1e-3 / 2
    per["other"] += max(0.0, wall - sum(per.values()))
    return dict(per), wall


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--schemes", default="direct,vp")
    ap.add_argument("--resolution", type=int, default=128)
    ap.add_argument("--steps", default="1,3", help="the two step counts whose difference is counted")
    ap.add_argument("--out", default="")
    args = ap.parse_args()
    # A private copy: the counts are matched to its disassembly, so a rebuild meanwhile must not
    # change the binary under the runs.
    keep = tempfile.mkdtemp(prefix="vpmhd_roofline_")
    args.vpmhd = os.path.join(keep, "vpmhd")
    shutil.copy2(os.path.join(args.build, "vpmhd"), args.vpmhd)
    machine = json.loads(subprocess.run([os.path.join(args.build, "vpmhd_machine")], capture_output=True, text=True,
                                        check=True).stdout)
    peak, bw, dsr = machine["peak_gflops"], machine["triad_gbs"], machine["div_sqrt_per_ns"]
    print(f"core: {peak:.2f} GFLOP/s (multiply-add chains), {dsr:.3f} divisions or square roots per ns, "
          f"{bw:.2f} GB/s (STREAM triad), one thread")
    fp_table = disassemble(args.vpmhd)
    n1, n2 = (int(s) for s in args.steps.split(","))
    n = args.resolution ** 2
    report = {"machine": machine, "resolution": args.resolution, "schemes": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for scheme in args.schemes.split(","):
            a = counted(args, scheme, n1, fp_table, tmp)
            b = counted(args, scheme, n2, fp_table, tmp)
            times, wall = timed(args, scheme, tmp)
            per = {}
            span = f"step {n2}" if n2 == n1 + 1 else f"steps {n1 + 1}-{n2}"
            print(f"\n{scheme}, orszag_tang_2d {args.resolution}^2, per particle update ({span}):")
            print("| pass | flops | div+sqrt | instructions | memory accesses | bytes from memory | flops/byte "
                  "| time (ns) | GFLOP/s | % of peak | divider busy |")
            print("|---|---|---|---|---|---|---|---|---|---|---|")
            for g in GROUPS + ["step"]:
                if g == "step":
                    d = [sum(per[x]["raw"][k] for x in GROUPS) for k in range(len(EVENTS) + 2)]
                    t = wall
                else:
                    d = [(b[g][k] - a[g][k]) / ((n2 - n1) * n) for k in range(len(EVENTS) + 2)]
                    t = times.get(g, 0.0)
                flops, divs = d[len(EVENTS)], d[len(EVENTS) + 1]
                acc = d[EVENTS.index("Dr")] + d[EVENTS.index("Dw")]
                dram = 64.0 * (d[EVENTS.index("DLmr")] + d[EVENTS.index("DLmw")])
                tns = t / n * 1e9
                rate = flops / tns if tns > 0 else 0.0
                per[g] = {"raw": d, "flops": flops, "divsqrt": divs, "instructions": d[0], "accesses": acc,
                          "dram_bytes": dram, "ns": tns, "gflops": rate}
                ai = f"{flops / dram:.0f}" if dram >= 1.0 else f"> {flops:.0f}"  # under one byte: > flops
                busy = divs / dsr / tns if tns > 0 else 0.0
                per[g]["divider_busy"] = busy
                print(f"| {g} | {flops:.0f} | {divs:.0f} | {d[0]:.0f} | {acc:.0f} | {dram:.1f} | {ai} | {tns:.0f} | "
                      f"{rate:.2f} | {100 * rate / peak:.1f} | {100 * busy:.0f} % |")
            s = per["step"]
            roof = min(peak, s["flops"] / s["dram_bytes"] * bw) if s["dram_bytes"] > 0 else peak
            s["divider_ns"] = s["divsqrt"] / dsr
            print(f"roof at the step's intensity: {roof:.2f} GFLOP/s; the step reaches {s['gflops']:.2f} "
                  f"({100 * s['gflops'] / roof:.1f} %), {s['instructions'] / s['ns']:.2f} instructions per ns")
            for g in per:
                per[g].pop("raw")
            report["schemes"][scheme] = per
    shutil.rmtree(keep, ignore_errors=True)
    if args.out:
        with open(args.out + ".tmp", "w") as fh:
            json.dump(report, fh, indent=1)
        os.replace(args.out + ".tmp", args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
