#!/usr/bin/env python3
"""Markdown tables from froth_micro JSON results (one file per OpenMP thread count).

Per benchmark the fastest repetition over all files of one thread count is kept (the least
disturbed on a shared machine). Time basis: `cpu` = process CPU time / threads, the time spent on a
core, which stays meaningful for one thread when other processes take turns on the cores; `real` =
wall time, the only honest one for several threads (a thread waiting at a barrier for a descheduled
partner burns no CPU time, so CPU time flatters); `auto` (default): cpu for 1 thread, real otherwise.
`cpu share` is CPU time / (wall time x threads): 1 on an idle machine. `roof MB` is the footprint
of the same-size triad (3 arrays), i.e. of the BSR product it is matched to.
"""
import argparse
import json
import re
import sys

UNITS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
ITEM = {"neighbour_build": "particle", "pair_evaluation": "pair", "pair_blocks": "pair", "bsr_fill": "pair",
        "bsr_multiply": "block", "cg_prepare": "particle", "cg_solve": "unknown x iteration",
        "dynamics_step": "particle", "dynamics_step_ssor": "particle",
        "triad": "element", "copy": "element"}


def omp_threads(path, data):
    value = data.get("context", {}).get("omp_threads")
    if value:
        return int(value)
    match = re.search(r"micro-(\d+)t", path)
    return int(match.group(1)) if match else 1


def fastest_runs(datasets, threads, basis):
    """name -> dict(seconds per call, cpu share, counters) for the fastest repetition."""
    best = {}
    for b in (b for data in datasets for b in data["benchmarks"]):
        if b.get("run_type") != "iteration" or b.get("error_occurred"):
            continue
        name = b["run_name"].replace("/process_time", "").replace("/real_time", "")
        unit = UNITS[b["time_unit"]]
        real = b["real_time"] * unit
        cpu = b["cpu_time"] * unit
        seconds = cpu / threads if basis == "cpu" else real
        if name not in best or seconds < best[name]["seconds"]:
            best[name] = {"seconds": seconds, "share": cpu / (real * threads), "b": b}
    return best


def parse(name):
    parts = name.split("/")
    if parts[1] == "dram":
        return parts[0], "dram", "", "", ""
    kind, n, phi = parts[1], parts[2][1:], parts[3][3:]
    return parts[0], kind, n, "6" if kind == "sphere" else "3", phi


def rates(run):
    b = run["b"]
    items = b["items"]
    t = run["seconds"]
    return t / items, b["bytes_per_item"] * items / t / 1e9, b["flops_per_item"] * items / t / 1e9


def table(best, threads, basis):
    dram = rates(best["triad/dram"])[1] if "triad/dram" in best else float("nan")
    dram_copy = rates(best["copy/dram"])[1] if "copy/dram" in best else float("nan")
    print(f"\nOMP_NUM_THREADS={threads}, time basis {basis}; DRAM (3 x 64 MiB) triad {dram:.1f} GB/s, copy {dram_copy:.1f} GB/s")
    print("\n| kernel | N | dof | phi | item | time/item | GB/s | GFlop/s | same-size triad GB/s | roof MB | of triad | of DRAM triad | cpu share |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    order = list(ITEM)
    def key(name):
        kernel, kind, n, dof, phi = parse(name)
        return (order.index(kernel) if kernel in order else len(order), -int(dof or 0), int(n or 0), phi)
    for name in sorted(best, key=key):
        run = best[name]
        kernel, kind, n, dof, phi = parse(name)
        if kind == "dram":
            continue
        per_item, gbs, gflops = rates(run)
        triad_name = "triad/" + "/".join(name.split("/")[1:])
        triad = rates(best[triad_name])[1] if triad_name in best else float("nan")
        roof_mb = best[triad_name]["b"]["items"] * 24 / 1e6 if triad_name in best else float("nan")
        if run["b"]["bytes_per_item"] == 0 and run["b"]["flops_per_item"] == 0:  # dynamics_step: not counted
            print(f"| {kernel} | {n} | {dof} | {phi} | {ITEM.get(kernel, '')} | {per_item * 1e9:.2f} ns | - | - | "
                  f"{triad:.1f} | {roof_mb:.1f} | - | - | {run['share']:.2f} |")
            continue
        print(f"| {kernel} | {n} | {dof} | {phi} | {ITEM.get(kernel, '')} | {per_item * 1e9:.2f} ns | {gbs:.2f} | "
              f"{gflops:.2f} | {triad:.1f} | {roof_mb:.1f} | {gbs / triad:.2f} | {gbs / dram:.2f} | {run['share']:.2f} |")
    solves = [(name, best[name]) for name in sorted(best, key=key) if name.startswith("cg_solve/")]
    if solves:
        print("\n| solve (from zero, tol 1e-6) | iterations | ms per solve |")
        print("|---|---|---|")
        for name, run in solves:
            print(f"| {name[len('cg_solve/'):]} | {run['b']['cg_iterations']:.0f} | {run['seconds'] * 1e3:.2f} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", nargs="+", help="froth_micro --benchmark_out JSON files")
    parser.add_argument("--time", choices=["auto", "cpu", "real"], default="auto")
    args = parser.parse_args()
    by_threads = {}
    for path in args.results:
        with open(path) as f:
            data = json.load(f)
        by_threads.setdefault(omp_threads(path, data), []).append((path, data))
    for threads, runs in sorted(by_threads.items()):
        basis = args.time if args.time != "auto" else ("cpu" if threads == 1 else "real")
        print(f"\n### OMP_NUM_THREADS={threads}")
        for path, data in runs:
            ctx = data["context"]
            print(f"- {path}: {ctx.get('date')}, revision {ctx.get('engine_revision', '?')}, "
                  f"load {' '.join('%.1f' % x for x in ctx.get('load_avg', []))}")
        table(fastest_runs([data for _, data in runs], threads, basis), threads, basis)
    return 0


if __name__ == "__main__":
    sys.exit(main())
