#!/usr/bin/python3
"""How much a lognormal size spread costs per step, against the same system of one size.

Short euler runs (tolerance 1e-4, one thread) of bubbles (LJ and elastic, the corrected preset) and
spheres at phi 0.3 and 0.5, lognormal spread sd/mean 0..0.3 (mean 0.5), N particles; prints per run
the CPU per particle-step (the stepping loop's cpu_seconds / steps / N), its ratio to spread 0, the
CG iterations per solve and the realised largest radius / mean, which sizes the neighbour search.
sweep/cost_model.cpp's spread factor is fitted to this table.

Usage: /usr/bin/python3 bench/cost_model/polydisperse.py [--froth build/froth] [--count 1000] [--steps 200]
"""
import argparse
import json
import os
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SPREADS = (0.0, 0.05, 0.1, 0.2, 0.3)


def case(kind, phi, spread, count, steps):
    radius = 0.5 if spread == 0 else {"distribution": "lognormal", "mean": 0.5, "sd": 0.5 * spread}
    particles = {"kind": kind, "count": count, "phi": phi, "radius": radius}
    model = {"elastic": {"E": 100}} if kind == "bubble" else {}
    strain = 0.002 * steps
    return {"scene": "shear", "seed": 1, "particles": particles, "model": model,
            "run": {"dt": 0.002, "strain": strain, "steady_from": 0.0, "block_strain": strain / 3},
            "solver": {"tolerance": 1e-4}}


def run(froth, work, spec):
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, "case.json")
    with open(path, "w") as f:
        json.dump(spec, f)
    out = os.path.join(work, "out")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    done = subprocess.run([froth, "run", path, "--out", out, "--threads", "1", "--quiet"], env=env,
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        return None, done.stderr.strip().splitlines()[-1] if done.stderr.strip() else "failed"
    with open(os.path.join(out, "result.json")) as f:
        return json.load(f), None


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--froth", default=os.path.join(REPO, "build", "froth"))
    p.add_argument("--work", default="/tmp/froth-polydisperse-cost")
    p.add_argument("--count", type=int, default=1000)
    p.add_argument("--steps", type=int, default=200)
    args = p.parse_args()
    print("| system | spread | us per particle-step | x spread 0 | iterations | max radius / mean |")
    print("|---|---|---|---|---|---|")
    for kind, phi in (("bubble", 0.3), ("bubble", 0.5), ("sphere", 0.3), ("sphere", 0.5)):
        base = None
        for spread in SPREADS:
            work = os.path.join(args.work, "%s_phi%g_s%g_N%d" % (kind, phi, spread, args.count))
            result, error = run(args.froth, work, case(kind, phi, spread, args.count, args.steps))
            if result is None:
                print("| %s phi %g | %g | %s | | | |" % (kind, phi, spread, error))
                continue
            per = 1e6 * result["cpu_seconds"] / result["steps"] / args.count
            base = per if spread == 0 else base
            sizes = result.get("configuration", {}).get("radius_statistics")
            largest = sizes["max"] / sizes["mean"] if sizes else 1.0
            print("| %s phi %g | %g | %.2f | %s | %.2f | %.2f |" % (
                kind, phi, spread, per, "%.2f" % (per / base) if base else "", result["solver"]["iterations_mean"],
                largest))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
