#!/usr/bin/env python3
"""Runs every case of bench/pair_pass/cases with two froth binaries (one thread) and says whether their
result.json files are bit-identical, apart from timings, the version stamp and fields only one side has.

    /usr/bin/python3 bench/pair_pass/compare.py OLD_FROTH NEW_FROTH [--out DIR] [--threads N] [--cases DIR]

The 14 cases hold at most 700 particles, below parallel_minimum_particles (engine/core/parallel.hpp):
their loops run on one thread whatever --threads says. bench/pair_pass/thread-cases holds cases above
it, where --threads 2 runs the threaded loops (OLD and NEW may be one binary at 1 and at 2 threads:
--old-threads).

Numbers are compared as parsed doubles (json reads the shortest round-trip text froth writes, so equal
text is equal bits). Exit 1 if any case differs.
"""
import argparse
import json
import pathlib
import shutil
import subprocess
import sys

VOLATILE = {"wall_seconds", "cpu_seconds", "setup_seconds", "engine_version", "threads"}
OUTPUT_PATHS = {"trajectory.path"}  # where each binary wrote its files
HEADLINE = ["eta_r", "eta_r_stderr", "eta_r_parts", "min_gap", "steps", "neighbour_rebuilds"]


def differences(old, new, path=""):
    """Paths where old and new differ; keys present on one side only are listed apart."""
    if isinstance(old, dict) and isinstance(new, dict):
        out, only = [], []
        for key in sorted(set(old) | set(new)):
            if not path and key in VOLATILE:
                continue
            where = f"{path}.{key}" if path else key
            if where in OUTPUT_PATHS:
                continue
            if key not in old or key not in new:
                only.append(where + (" (new only)" if key in new else " (old only)"))
                continue
            d, o = differences(old[key], new[key], where)
            out += d
            only += o
        return out, only
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        out, only = [], []
        for i, (a, b) in enumerate(zip(old, new)):
            d, o = differences(a, b, f"{path}[{i}]")
            out += d
            only += o
        return out, only
    return ([] if old == new else [path]), []


def run(froth, case, out, threads):
    if out.exists():
        shutil.rmtree(out)
    subprocess.run([froth, "run", str(case), "--out", str(out), "-t", str(threads), "-q"], check=False)
    return json.loads((out / "result.json").read_text())


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--out", default="/tmp/froth-pair-pass-compare")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--old-threads", type=int, help="OLD's thread count (default: --threads)")
    parser.add_argument("--cases", default=str(pathlib.Path(__file__).parent / "cases"))
    args = parser.parse_args()
    old_threads = args.old_threads or args.threads
    cases = sorted(pathlib.Path(args.cases).glob("*.json"))
    out = pathlib.Path(args.out)
    failed = False
    for case in cases:
        old = run(args.old, case, out / ("old-" + case.stem), old_threads)
        new = run(args.new, case, out / ("new-" + case.stem), args.threads)
        diff, only = differences(old, new)
        headline = {k: old.get(k) for k in HEADLINE if k in old}
        status = "IDENTICAL" if not diff else "DIFFERS in " + ", ".join(diff[:8])
        failed = failed or bool(diff)
        print(f"{case.stem:28s} {old['status']:6s} {status}")
        print(f"    {json.dumps(headline)}")
        if only:
            print(f"    one side only: {', '.join(only)}")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
