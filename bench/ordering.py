#!/usr/bin/python3
"""Issue 18's locality lever, measured before building it: does a spatial order of the particles pay?

froth keeps particles in the order of their configuration, which the random builder leaves random, so
a pair's partner j sits anywhere in memory. This script runs the same configuration twice, as built
and with its particles sorted into slabs (y cell, then z cell, then x: the order simple shear keeps
longest, since it moves particles along x at a speed set by y), and prints the CPU seconds per step of
both and their ratio. The physics is the same system; eta_r may differ in the last bits (summation
order), which the table shows.

Usage: /usr/bin/python3 bench/ordering.py [--froth build-bench/froth] [--counts 27000 64000] [--repeats 2]
Runs are interleaved (as built, sorted, as built, sorted, ...) so a change of the machine's load hits
both; the ratio is the median over repeats.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchlib as b  # noqa: E402

SYSTEMS = (("sphere", 0.3, {}), ("bubble", 0.5, {"elastic": {"E": 100}}))
SLAB = 2.0  # slab thickness in units of length (two diameters at a = 0.5)


def sorted_copy(source, target):
    """TARGET: SOURCE with its particles in slab order; no content checksum (the engine then trusts it)."""
    shutil.copy(source, target)
    with h5py.File(target, "r+") as f:
        positions = f["particles/all/position"][()]
        cells = np.floor(positions / SLAB).astype(int)
        order = np.lexsort((positions[:, 0], cells[:, 2], cells[:, 1]))
        f["particles/all/position"][...] = positions[order]
        if "content_checksum" in f.attrs:
            del f.attrs["content_checksum"]


def run(froth, config, kind, model, steps, work):
    case = {"scene": "shear", "particles": {"kind": kind, "from": os.path.abspath(config)}, "model": model,
            "run": {"dt": 0.002, "strain": 0.002 * steps, "steady_from": 0.0, "block_strain": 0.002 * steps / 3},
            "solver": {"tolerance": 1e-4}}
    os.makedirs(work, exist_ok=True)
    with open(os.path.join(work, "case.json"), "w") as f:
        json.dump(case, f)
    out = os.path.join(work, "out")
    shutil.rmtree(out, ignore_errors=True)
    subprocess.run([froth, "run", os.path.join(work, "case.json"), "--out", out, "--threads", "1", "--quiet"],
                   check=True, env=b.single_thread_env(), stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "result.json")) as f:
        result = json.load(f)
    return result["cpu_seconds"] / result["steps"], result["eta_r"]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--froth", default=b.DEFAULT_FROTH)
    p.add_argument("--work", default="/tmp/froth-ordering")
    p.add_argument("--counts", type=int, nargs="+", default=[27000, 64000])
    p.add_argument("--steps", type=int, default=30)
    p.add_argument("--repeats", type=int, default=2)
    args = p.parse_args()
    print("| N | system | CPU ms/step as built | sorted | sorted / as built (median) | eta_r as built - sorted |")
    print("|---|---|---|---|---|---|")
    for count in args.counts:
        for kind, phi, model in SYSTEMS:
            work = os.path.join(args.work, "%s_phi%g_N%d" % (kind, phi, count))
            os.makedirs(work, exist_ok=True)
            built = os.path.join(work, "built.h5")
            slabs = os.path.join(work, "sorted.h5")
            b.make_configuration(args.froth, phi, count, 1, built)
            sorted_copy(built, slabs)
            times = {"built": [], "sorted": []}
            etas = {}
            for repeat in range(args.repeats):
                for name, config in (("built", built), ("sorted", slabs)):
                    seconds, eta = run(args.froth, config, kind, model, args.steps, os.path.join(work, name))
                    times[name].append(seconds)
                    etas[name] = eta
            ratio = statistics.median(s / u for s, u in zip(times["sorted"], times["built"]))
            print("| %d | %s phi %g | %s | %s | %.3f | %.1e |" % (
                count, kind, phi, ", ".join("%.1f" % (1e3 * t) for t in times["built"]),
                ", ".join("%.1f" % (1e3 * t) for t in times["sorted"]), ratio, etas["built"] - etas["sorted"]))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
