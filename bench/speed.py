#!/usr/bin/python3
"""Speed benchmark (issue 7): froth vs stock LAMMPS, and froth's cost scaling with N.

Part 1, comparison at phi = 0.3, dt = 0.001, one thread each, spheres with the `lammps` lubrication
model, rigid far field and the yukawa/colloid repulsion (as bench/lammps/crosscheck.py):
  froth euler, froth midpoint, froth inertial (density 1), LAMMPS lubricateU, LAMMPS lubricate.
Each runs a fraction of a strain unit (slow codes less); prints time per strain unit, the ratio to
froth euler, and eta_r with its block standard error (start-up dominated at such short strains: the
cross-check is the place for the physics comparison). --repeats K runs K passes of all codes and
prints the two target ratios (lubricateU / froth euler, lubricate / froth inertial) of each pass and
their median: a ratio always compares runs made minutes apart, never across passes.
Part 2, froth only (euler): N = 1000, 8000, 27000 (and 64000 with --big) for a fixed step count,
wall time per step, the cost exponent d log t / d log N, and peak memory (/usr/bin/time -v max RSS).

Part 3, froth only: the thread speed-up, wall time per step with 1 and 2 threads (euler and
inertial at N = 8000 unless --threads-counts), same eta_r required (the sums are thread-count
independent). On a shared machine the 2-thread run competes with whatever else runs: note the load.

--baseline OLD_FROTH also runs an older froth's euler and inertial in every pass, right after the
new ones, and prints new / old per pass: a before-and-after ratio measured in one run. --tolerance
sets froth's CG tolerance (LAMMPS lubricateU keeps its own); --solver '{"preconditioner": ...}' adds
keys to the new froth's `solver` section (not the baseline's), in the comparison and in the scaling
part (e.g. --solver '{"block_precision": "float"}'; give each variant its own --work: finished runs
of an identical case are reused whichever binary made them).

Usage: /usr/bin/python3 bench/speed.py [--froth build-bench/froth] [--counts 1000 8000] [--repeats 3]
                                       [--baseline OLD_FROTH] [--tolerance 1e-4] [--solver JSON]
                                       [--scaling 1000 8000 27000] [--big] [--skip-compare] [--skip-scaling]
                                       [--threads-counts 8000] [--skip-threads]
"""
import argparse
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchlib as b  # noqa: E402

PHI = 0.3
DT = 0.001
BLOCKS = 4


def steps_for(count, base_steps, minimum):
    """Fewer steps for larger N so every run stays within minutes."""
    return max(minimum, int(round(base_steps * 1000.0 / count / b.SAMPLE_EVERY)) * b.SAMPLE_EVERY)


def shared_configuration(froth, work, count):
    """The one seed-1 configuration of N particles that every part of the benchmark runs from."""
    config = os.path.join(work, "config_N%d.h5" % count)
    return config, b.make_configuration(froth, PHI, count, 1, config)


# The froth runs of a pass: (label, which binary, integrator). The baseline's follow the new ones.
def froth_runs(baseline):
    runs = [("froth " + i, "new", i) for i in ("euler", "midpoint", "inertial")]
    if baseline:
        runs += [("baseline " + i, "baseline", i) for i in ("euler", "inertial")]
    return runs


def compare_once(froth, count, work, suffix, froth_steps, lammps_u_steps, explicit_steps, froth_min_steps,
                 settings):
    """Every code once on the N-particle configuration, one after the other: the ratios of one pass."""
    config, (positions, box, radius) = shared_configuration(froth, work, count)
    runs = []
    for label, which, integrator in froth_runs(settings["baseline"]):
        # froth's first step carries one-off costs (first-touch page faults of the matrix, the
        # solve from zero): enough steps that they do not pass for the per-step cost.
        steps = steps_for(count, explicit_steps if integrator == "inertial" else froth_steps, froth_min_steps)
        case = b.froth_case(config, DT, steps * DT, integrator, BLOCKS, tolerance=settings["tolerance"])
        if which == "new":
            case["solver"].update(settings["solver"])
        binary = froth if which == "new" else settings["baseline"]
        r = b.run_froth(binary, case, os.path.join(work, "N%d_%s%s" % (count, label.replace(" ", "_"), suffix)))
        r["code"] = label
        runs.append(r)
    for style, base in (("lubricateU", lammps_u_steps), ("lubricate", explicit_steps)):
        steps = steps_for(count, base, 40)
        runs.append(b.run_lammps(style, positions, box, radius, DT, steps * DT, BLOCKS,
                                 os.path.join(work, "N%d_lammps_%s%s" % (count, style, suffix))))
    return runs


# The two targets: (slower code, froth code it is compared with).
TARGETS = (("LAMMPS lubricateU", "froth euler"), ("LAMMPS lubricate", "froth inertial"))


def compare(froth, counts, work, froth_steps, lammps_u_steps, explicit_steps, froth_min_steps, repeats, settings):
    rows = []
    for repeat in range(1, repeats + 1):
        for count in counts:
            suffix = "" if repeat == 1 else "_r%d" % repeat
            runs = compare_once(froth, count, work, suffix, froth_steps, lammps_u_steps, explicit_steps,
                                froth_min_steps, settings)
            reference = b.cost_seconds(runs[0]) / runs[0]["steps"]
            for r in runs:
                per_step = b.cost_seconds(r) / r["steps"]
                rows.append({"N": count, "repeat": repeat, "code": r["code"], "steps": r["steps"],
                             "seconds_per_step": per_step, "seconds_per_strain": per_step / DT,
                             "ratio_to_froth_euler": per_step / reference,
                             "wall_seconds_per_step": r["wall_seconds"] / r["steps"],
                             "eta_r": r["eta_r"], "eta_r_stderr": r["eta_r_stderr"]})
    print("\nComparison: phi %g, dt %g, one thread each; CPU seconds of the stepping loop (shared machine);"
          " ratio = time per strain / froth euler's" % (PHI, DT))
    header = "%6s %3s %-18s %6s %12s %12s %8s  %s" % ("N", "rep", "code", "steps", "s/step", "s/strain", "ratio",
                                                      "eta_r +- stderr (start-up)")
    print(header)
    print("-" * len(header))
    for r in rows:
        print("%6d %3d %-18s %6d %12.4g %12.4g %8.2f  %s" % (r["N"], r["repeat"], r["code"], r["steps"],
                                                           r["seconds_per_step"], r["seconds_per_strain"],
                                                           r["ratio_to_froth_euler"],
                                                           b.eta_text(r["eta_r"], r["eta_r_stderr"])))
    targets = TARGETS + ((("baseline euler", "froth euler"), ("baseline inertial", "froth inertial"))
                         if settings["baseline"] else ())
    print_target_ratios(rows, counts, repeats, targets)
    return rows


def print_target_ratios(rows, counts, repeats, targets):
    """Each target ratio per pass (both codes of a ratio ran minutes apart), with the median."""
    print("\nTarget ratios, one value per pass (time per strain of the slower code / froth's):")
    for slow, fast in targets:
        for count in counts:
            values = []
            for repeat in range(1, repeats + 1):
                cost = {r["code"]: r["seconds_per_step"] for r in rows if r["N"] == count and r["repeat"] == repeat}
                values.append(cost[slow] / cost[fast])
            print("  %-18s / %-15s N %6d: %s  median %.2f" % (slow, fast, count,
                                                            " ".join("%.2f" % v for v in values),
                                                            statistics.median(values)))


def scaling(froth, counts, work, steps, solver_keys):
    rows = []
    for count in counts:
        config, _ = shared_configuration(froth, work, count)
        case = b.froth_case(config, DT, steps * DT, "euler", 2)
        case["solver"].update(solver_keys)
        r = b.run_froth(froth, case, os.path.join(work, "scaling_N%d" % count), measure_memory=True)
        solver = r.get("solver", {})
        rows.append({"N": count, "steps": r["steps"], "seconds_per_step": b.cost_seconds(r) / r["steps"],
                     "wall_seconds_per_step": r["wall_seconds"] / r["steps"],
                     "max_rss_kb": r["max_rss_kb"], "solver": solver})
    print("\nfroth scaling: euler, phi %g, dt %g, %d steps, one thread, CPU seconds%s" %
          (PHI, DT, steps, ", solver %s" % json.dumps(solver_keys) if solver_keys else ""))
    header = "%7s %12s %14s %12s %14s %10s" % ("N", "s/step", "us/step/part", "max RSS MB", "kB/particle",
                                              "exponent")
    print(header)
    print("-" * len(header))
    for i, r in enumerate(rows):
        exponent = ""
        if i > 0:
            prev = rows[i - 1]
            exponent = "%.2f" % (math.log(r["seconds_per_step"] / prev["seconds_per_step"]) /
                                 math.log(r["N"] / prev["N"]))
        r["exponent_from_previous"] = exponent
        print("%7d %12.4g %14.4g %12.1f %14.3f %10s" % (r["N"], r["seconds_per_step"],
                                                       1e6 * r["seconds_per_step"] / r["N"],
                                                       r["max_rss_kb"] / 1024.0, r["max_rss_kb"] / r["N"], exponent))
    if len(rows) >= 2:
        first, last = rows[0], rows[-1]
        overall = math.log(last["seconds_per_step"] / first["seconds_per_step"]) / math.log(last["N"] / first["N"])
        marginal = (last["max_rss_kb"] - first["max_rss_kb"]) / (last["N"] - first["N"])
        print("cost exponent %d..%d: %.2f; marginal memory %.3f kB/particle" % (first["N"], last["N"], overall,
                                                                             marginal))
    return rows


def thread_speedup(froth, counts, work, steps):
    rows = []
    for count in counts:
        config, _ = shared_configuration(froth, work, count)
        for integrator in ("euler", "inertial"):
            n_steps = steps_for(count, steps * (5 if integrator == "inertial" else 1), 40)
            case = b.froth_case(config, DT, n_steps * DT, integrator, 2)
            wall = {}
            eta = {}
            for threads in (1, 2):
                r = b.run_froth(froth, case, os.path.join(work, "threads_N%d_%s_%d" % (count, integrator, threads)),
                                threads=threads)
                wall[threads] = r["wall_seconds"] / r["steps"]
                eta[threads] = r["eta_r"]
            rows.append({"N": count, "integrator": integrator, "steps": n_steps, "wall_1": wall[1], "wall_2": wall[2],
                         "speedup": wall[1] / wall[2], "same_eta_r": eta[1] == eta[2]})
    print("\nfroth thread speed-up: phi %g, dt %g, wall seconds per step of the stepping loop, load %s"
          % (PHI, DT, " ".join("%.2f" % x for x in os.getloadavg())))
    header = "%7s %-10s %6s %12s %12s %9s %s" % ("N", "integrator", "steps", "1 thread", "2 threads", "speed-up",
                                               "same eta_r")
    print(header)
    print("-" * len(header))
    for r in rows:
        print("%7d %-10s %6d %12.4g %12.4g %9.2f %s" % (r["N"], r["integrator"], r["steps"], r["wall_1"], r["wall_2"],
                                                      r["speedup"], "yes" if r["same_eta_r"] else "NO"))
    return rows


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--froth", default=b.DEFAULT_FROTH)
    p.add_argument("--work", default="/tmp/froth-speed")
    p.add_argument("--counts", type=int, nargs="+", default=[1000, 8000])
    p.add_argument("--scaling", type=int, nargs="+", default=[1000, 8000, 27000])
    p.add_argument("--big", action="store_true", help="add N = 64000 to the scaling run")
    p.add_argument("--froth-steps", type=int, default=200, help="inertialess froth steps at N = 1000")
    p.add_argument("--froth-min-steps", type=int, default=200,
                   help="fewest froth steps at any N (40 steps at N = 8000 charged 14 %% one-off start-up)")
    p.add_argument("--lammps-u-steps", type=int, default=60, help="lubricateU steps at N = 1000")
    p.add_argument("--explicit-steps", type=int, default=400, help="inertial/lubricate steps at N = 1000")
    p.add_argument("--scaling-steps", type=int, default=40)
    p.add_argument("--repeats", type=int, default=1,
                   help="passes of the comparison; each pass's ratios are measured minutes apart (this VM drifts "
                        "by +-30 %% between passes)")
    p.add_argument("--skip-compare", action="store_true")
    p.add_argument("--skip-scaling", action="store_true")
    p.add_argument("--threads-counts", type=int, nargs="+", default=[8000])
    p.add_argument("--skip-threads", action="store_true")
    p.add_argument("--baseline", help="an older froth CLI run beside the new one in every pass")
    p.add_argument("--tolerance", type=float, default=1e-4, help="froth's CG tolerance (LAMMPS keeps its own)")
    p.add_argument("--solver", default="{}", help="JSON object merged into the new froth's solver section")
    args = p.parse_args()
    settings = {"baseline": os.path.abspath(args.baseline) if args.baseline else None,
                "tolerance": args.tolerance, "solver": json.loads(args.solver)}
    froth = os.path.abspath(args.froth)
    os.makedirs(args.work, exist_ok=True)
    report = {"args": vars(args)}
    if not args.skip_compare:
        report["comparison"] = compare(froth, args.counts, args.work, args.froth_steps, args.lammps_u_steps,
                                       args.explicit_steps, args.froth_min_steps, args.repeats, settings)
    if not args.skip_scaling:
        counts = args.scaling + ([64000] if args.big and 64000 not in args.scaling else [])
        report["scaling"] = scaling(froth, counts, args.work, args.scaling_steps, settings["solver"])
    if not args.skip_threads:
        report["threads"] = thread_speedup(froth, args.threads_counts, args.work, args.froth_steps)
    with open(os.path.join(args.work, "speed.json"), "w") as f:
        json.dump(report, f, indent=1, default=float)
    print("details: %s" % os.path.join(args.work, "speed.json"))


if __name__ == "__main__":
    main()
