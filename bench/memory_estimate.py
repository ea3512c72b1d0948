#!/usr/bin/python3
"""Peak memory of `froth run` against froth's own pre-run estimate (issue 18, "a campaign's cost
before it runs"; engine/scenes/memory_estimate.cpp).

Runs three steps (dt 0.01, strain 0.03; inertial dt 0.0005) of count-based shear cases, one at a
time, under `/usr/bin/time -v` and reads the maximum resident set size: bubbles and spheres, phi 0.1 /
0.3 / 0.5 / 0.6, N 4000 and 16000 (the marginal cost per particle is the slope between them), on 1
and 2 threads, for each variant (integrator, solver keys, frames, radii; combinations). Prints per case the measured RSS,
the measured marginal kB per particle, froth's estimate, and estimate / measured.

The estimate is froth's, not a copy of the formula: each case is also given to `froth run` with
`--max-memory 1`, which refuses it naming the estimate ("needs about 34 MB"). The estimate's
per-particle part is read the same way from the case at N 10^7 (printed in GB to 10 MB: 1 byte per
particle), or, for counts below engine/core/parallel.hpp's parallel_minimum_particles (one thread's
bytes whatever the threads), from the estimates at the two counts.

Peak RSS does not depend on the machine's load, but the runs are still made one after the other.
Finished runs are reused from --work while the binary and the case are unchanged (--fresh: rerun).

Usage: /usr/bin/python3 bench/memory_estimate.py [--froth build/froth] [--work /tmp/froth-memest]
           [--counts 4000 16000] [--threads 1 2] [--variants euler midpoint ...] [--kinds bubble sphere]
           [--phis 0.1 0.3 0.5 0.6] [--fresh] [--markdown] [--estimate-froth OTHER_FROTH]
"""
import argparse
import hashlib
import json
import os
import re
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Each variant: the keys it sets on top of the base case, by section.
VARIANTS = {
    "euler": {},
    "midpoint": {"run": {"integrator": "midpoint"}},
    "inertial": {"run": {"integrator": "inertial"}},
    "ssor": {"solver": {"preconditioner": "ssor"}},
    "linear": {"solver": {"predictor": "linear"}},
    "float": {"solver": {"block_precision": "float"}},
    "output": {"output": {"trajectory_every": 1, "checkpoint_every": 1}},
    "trajectory": {"output": {"trajectory_every": 1}},
    "checkpoint": {"output": {"checkpoint_every": 1}},
    "output-every-2": {"output": {"trajectory_every": 2, "checkpoint_every": 2}},
    "lognormal": {"particles": {"radius": {"distribution": "lognormal", "mean": 0.5, "sd": 0.075}}},
    # Combinations: the model adds the variants' costs; these check that the sum still covers.
    "midpoint+ssor+linear+output": {"run": {"integrator": "midpoint"},
                                    "solver": {"preconditioner": "ssor", "predictor": "linear"},
                                    "output": {"trajectory_every": 1, "checkpoint_every": 1}},
    "float+ssor": {"solver": {"block_precision": "float", "preconditioner": "ssor"}},
    "float+output": {"solver": {"block_precision": "float"},
                     "output": {"trajectory_every": 1, "checkpoint_every": 1}},
    "inertial+output": {"run": {"integrator": "inertial"},
                        "output": {"trajectory_every": 1, "checkpoint_every": 1}},
}

ESTIMATE_PROBE_COUNT = 10_000_000


def make_case(kind, phi, count, variant):
    case = {"scene": "shear", "seed": 1,
            "particles": {"kind": kind, "count": count, "phi": phi},
            "run": {"dt": 0.01, "strain": 0.03, "steady_from": 0.0, "block_strain": 0.01, "sample_every": 1},
            "solver": {}, "output": {}}
    for section, keys in VARIANTS[variant].items():
        case[section].update(keys)
    if case["run"].get("integrator") == "inertial":
        # The explicit step's limit 2 m / k of the closest pair's squeeze mode: 0.002 for one
        # sphere pair of the phi 0.1 configuration. Three steps of dt 0.0005.
        case["run"].update({"dt": 0.0005, "strain": 0.0015, "block_strain": 0.0005})
    return case


def environment(threads):
    env = dict(os.environ)
    env["OMP_NUM_THREADS"] = str(threads)
    env["OMP_WAIT_POLICY"] = "passive"  # else froth re-executes itself to set it (same process, same RSS)
    return env


def binary_stamp(froth):
    status = os.stat(froth)
    return "%s:%d:%d" % (os.path.realpath(froth), status.st_size, status.st_mtime_ns)


def measured_rss_kb(froth, case, threads, work, fresh):
    """Peak RSS (kB) of one `froth run` of `case`, reused from `work` when nothing changed."""
    text = json.dumps(case, sort_keys=True)
    key = hashlib.sha1((text + "|%d|" % threads + binary_stamp(froth)).encode()).hexdigest()[:16]
    run_dir = os.path.join(work, key)
    saved = os.path.join(run_dir, "rss.json")
    if not fresh and os.path.exists(saved):
        with open(saved) as f:
            return json.load(f)["max_rss_kb"]
    os.makedirs(run_dir, exist_ok=True)
    case_path = os.path.join(run_dir, "case.json")
    with open(case_path, "w") as f:
        f.write(text)
    out_dir = os.path.join(run_dir, "out")
    subprocess.run(["rm", "-rf", out_dir], check=True)  # a checkpoint left there would resume the run
    command = ["/usr/bin/time", "-v", froth, "run", case_path, "--out", out_dir, "-q", "-t", str(threads),
               "--config-cache", os.path.join(work, "configurations")]
    done = subprocess.run(command, env=environment(threads), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        raise RuntimeError("froth run failed (%s):\n%s" % (" ".join(command), done.stderr[-3000:]))
    match = re.search(r"Maximum resident set size \(kbytes\): (\d+)", done.stderr)
    if not match:
        raise RuntimeError("no maximum resident set size in /usr/bin/time's output:\n" + done.stderr[-2000:])
    rss = int(match.group(1))
    with open(saved, "w") as f:
        json.dump({"max_rss_kb": rss, "threads": threads, "case": case}, f)
    return rss


def estimate_bytes(froth, case, threads):
    """froth's pre-run estimate of `case` on `threads` threads: the figure its refusal names."""
    with tempfile.TemporaryDirectory(prefix="froth-memest-") as scratch:
        case_path = os.path.join(scratch, "case.json")
        with open(case_path, "w") as f:
            json.dump(case, f)
        done = subprocess.run([froth, "run", case_path, "--out", os.path.join(scratch, "out"), "-q",
                               "-t", str(threads), "--max-memory", "1"],
                              env=environment(threads), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    match = re.search(r"needs about ([0-9.]+) (MB|GB)", done.stderr)
    if done.returncode != 3 or not match:
        raise RuntimeError("froth run --max-memory 1 did not refuse the case:\n" + done.stderr[-2000:])
    return float(match.group(1)) * (1e6 if match.group(2) == "MB" else 1e9)


def parallel_minimum_particles():
    """Below this many particles the loops stay on one thread (engine/core/parallel.hpp), and so does
    the estimate's per-particle part."""
    with open(os.path.join(REPO, "engine", "core", "parallel.hpp")) as f:
        return int(re.search(r"parallel_minimum_particles = (\d+);", f.read()).group(1))


def estimate_per_particle(froth, kind, phi, variant, threads, counts, estimates):
    """The estimate's bytes per particle between `counts`: from its value at N 10^7 (1 byte resolution)
    when both counts are in the parallel regime, else from `estimates` at the counts (1 MB resolution)."""
    if min(counts) < parallel_minimum_particles():
        return (estimates[1] - estimates[0]) / (counts[1] - counts[0])
    big = estimate_bytes(froth, make_case(kind, phi, ESTIMATE_PROBE_COUNT, variant), threads)
    return (big - estimates[0]) / (ESTIMATE_PROBE_COUNT - counts[0])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--froth", default=os.path.join(REPO, "build", "froth"))
    parser.add_argument("--estimate-froth", help="the binary whose estimate is compared (default: --froth); e.g. "
                        "a new estimate against RSS measured with an engine that allocates the same")
    parser.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "froth-memest"))
    parser.add_argument("--counts", type=int, nargs=2, default=[4000, 16000])
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    parser.add_argument("--kinds", nargs="+", default=["bubble", "sphere"], choices=["bubble", "sphere"])
    parser.add_argument("--phis", type=float, nargs="+", default=[0.1, 0.3, 0.5, 0.6])
    parser.add_argument("--fresh", action="store_true", help="run again even when a finished run is in --work")
    parser.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    args = parser.parse_args()
    froth = os.path.abspath(args.froth)
    estimator = os.path.abspath(args.estimate_froth or args.froth)
    os.makedirs(args.work, exist_ok=True)
    small, big = args.counts
    header = ["variant", "kind", "phi", "threads", "RSS N%d MB" % small, "RSS N%d MB" % big, "measured kB/particle",
              "estimate kB/particle", "est/meas kB", "est/meas N%d" % small, "est/meas N%d" % big]
    rows = []
    lowest, highest = None, None
    for variant in args.variants:
        for kind in args.kinds:
            for phi in args.phis:
                for threads in args.threads:
                    rss = [measured_rss_kb(froth, make_case(kind, phi, n, variant), threads, args.work, args.fresh)
                           for n in (small, big)]
                    marginal = (rss[1] - rss[0]) * 1024.0 / (big - small)  # bytes per particle
                    estimates = [estimate_bytes(estimator, make_case(kind, phi, n, variant), threads) for n in (small, big)]
                    per_particle = estimate_per_particle(estimator, kind, phi, variant, threads, (small, big),
                                                         estimates)
                    totals = [estimates[i] / (rss[i] * 1024.0) for i in range(2)]
                    for ratio in totals:
                        lowest = ratio if lowest is None else min(lowest, ratio)
                        highest = ratio if highest is None else max(highest, ratio)
                    rows.append([variant, kind, "%.1f" % phi, str(threads), "%.1f" % (rss[0] / 1024.0),
                                 "%.1f" % (rss[1] / 1024.0), "%.2f" % (marginal / 1000), "%.2f" % (per_particle / 1000),
                                 "%.2f" % (per_particle / marginal), "%.2f" % totals[0], "%.2f" % totals[1]])
                    if not args.markdown:
                        print("  ".join(rows[-1]), flush=True)
    if args.markdown:
        print("| " + " | ".join(header) + " |")
        print("|" + "---|" * len(header))
        for row in rows:
            print("| " + " | ".join(row) + " |")
    else:
        print("columns: " + ", ".join(header))
    print("estimate / measured peak RSS over all cases: %.2f to %.2f" % (lowest, highest))
    return 0 if lowest >= 1.0 else 1


if __name__ == "__main__":
    sys.exit(main())
