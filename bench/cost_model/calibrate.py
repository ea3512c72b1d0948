#!/usr/bin/python3
"""Calibrates froth's cost model (sweep/cost_model.cpp) from measured campaign databases.

Reads every done case of the given froth databases READ-ONLY (sqlite URI mode=ro: a sweep may be
writing them), fits the coefficients of the model below to the measured `cpu_seconds` (process CPU
of the stepping loop; never wall time: the machine that measured them was shared, wall times are
3-40x the CPU) and prints:
  1. the fitted coefficients, as the C++ table of sweep/cost_model.cpp;
  2. the error of the full estimate (predicted iterations, not measured ones) per campaign: median
     and extreme ratio estimate / measured, and the sums.

The model (per case; N particles, `steps` of the stepping loop):
  iterations per solve   it  = (a_kv + b_kv phi) (1 + kappa_k log10(1e-4 / tolerance)) + g_k log10(N / 1000),
                               x s_k with solver.preconditioner ssor; in [1, max_iterations]
                               k = kind, v = its lubrication variant (bubbles: model.bubble_squeeze,
                               spheres: model.lubrication), fitted to solver.iterations_mean: a, b to the
                               runs of strain >= STEADY_STRAIN (or KEPT_LINES with --keep-lines); kappa,
                               g and s to twins (cases equal but for the tolerance, N or preconditioner)
  one euler step, us per particle
                         t_e = (e0_k + e1_k phi) + it c (i0_k + i1_k phi)
                               (pair pass + assembly + preconditioner, the neighbour rebuilds amortised;
                               then the CG iterations, each a block product over the lubricated
                               pairs, whose number per particle grows with phi; c = 1 for block Jacobi,
                               c_k for one SSOR iteration, from the preconditioner twins)
  integrator             euler t_e; midpoint m_k t_e (two evaluations and solves, from the integrator
                         twins); inertial (n0_k + n1_k phi), fitted to the inertial runs (no solve)
  size                   x (N / 1000)^epsilon_k (caches: the per-particle cost grows slowly with N)
  cpu_seconds            steps (s0 + N t 1e-6) + frames (f0 + f1 N)
                               (s0: the per-step overhead; frames: trajectory and checkpoint writes)
  configuration          built: N (g0 + g1 phi) 1e-6 s; cached or given: N gc 1e-6 s (setup_seconds)

Twins and inertial runs come from campaigns/cost-calibration.json (120 short cases: kinds, phi, N 1000 to
27 000, the three integrators, two tolerances, both preconditioners); what no database gives comes from
SOURCES below (the step overhead and the frame cost, `--measure-frames`; kappa, midpoint and inertial
where a database set has no twins). Only one-thread runs in double block precision are used.

With --holdout it also refits without each database in turn and prints that database's error
under the model fitted to the others (what a new campaign of the same kind can expect).

Usage: /usr/bin/python3 bench/cost_model/calibrate.py [DB ...] [--holdout] [--keep-lines]
           [--iterations-only DB ...] [--measure-frames FROTH]
  e.g. (2026-12-23): calibrate.py /work/runs/calib/calib.db /work/runs/cost-check.db --keep-lines
  (default DBs: /work/runs/{figure10,reference,ladder,ladder-spheres,elastic,overlapping}.db; a
  database in WAL mode that a sweep is writing is read through its -shm file, so run it where that
  file may be opened, or on a copy: sqlite3 "file:X.db?mode=ro" ".backup /tmp/X.db")
"""
import argparse
import json
import math
import os
import sqlite3
import subprocess
import sys
import tempfile

import numpy as np

DEFAULT_DBS = ["/work/runs/%s.db" % name
               for name in ("figure10", "reference", "ladder", "ladder-spheres", "elastic", "overlapping")]

# Constants the campaign databases cannot give (they hold only euler runs at tolerance 1e-4 without
# trajectories). Each names where it was measured.
SOURCES = {
    # CG iterations per solve against tolerance, warm-started, spheres N 1000 phi 0.3: about 9 at 1e-4,
    # 19 at 1e-6 (issue 18's profile; bench/README.md micro-suite: 18.8 warm-started at 1e-6).
    # it(tol) = it(1e-4) (1 + kappa log10(1e-4 / tol)): 19 / 9 = 1 + 2 kappa.
    "kappa": (19.0 / 9.0 - 1.0) / 2.0,
    # midpoint evaluates and solves twice per step (engine/dynamics/dynamics.cpp): 2 x euler;
    # bench/README.md measured 1.65-2.26 x (speed, second session).
    "midpoint_factor": 2.0,
    # inertial / euler CPU per step in the same run, spheres phi 0.3, tolerance 1e-4 (bench/README.md,
    # third session: N 1000 0.235-0.240 vs 0.90-0.94 s per strain; N 8000 2.27-2.38 vs 8.32-8.75).
    "inertial_factor": 0.26,
    # Measured 2026-12-16 with --measure-frames (froth at 47d5b02, spheres phi 0.3, tolerance 1e-4,
    # N 200 and 800, 400 and 200 steps, CPU of the stepping loop), a few seconds in all; two runs:
    # the per-step overhead s0 (intercept in N of the runs without frames; 2.3e-5 and 2.15e-5 s),
    # small against a step of N 1000 (about 1 ms) but the whole cost of the 2-4 body scenes;
    "step_seconds": 2.2e-5,
    # a trajectory frame (positions, velocities, images to H5MD, its XDMF sidecar): f0 + f1 N seconds
    # (trajectory_every 1 against 0; 1.2e-4 + 1.12e-6 N and 5.6e-5 + 1.26e-6 N). Checkpoints are
    # counted as frames too (not measured apart).
    "frame_seconds": 9e-5,
    "frame_seconds_per_particle": 1.2e-6,
}


def open_read_only(path):
    return sqlite3.connect("file:%s?mode=ro" % os.path.abspath(path), uri=True)


def variant(case):
    model = case.get("model", {})
    if case["particles"]["kind"] == "bubble":
        return model.get("bubble_squeeze", "exact")
    return model.get("lubrication", "full")


def load(paths):
    """Every done case of every database: one row per (database, campaign, case)."""
    rows = []
    for path in paths:
        connection = open_read_only(path)
        query = """
SELECT k.name, c.case_id, c.resolved, r.result FROM campaigns k JOIN campaign_cases m USING (campaign_id)
JOIN cases c USING (case_id) JOIN results r USING (case_id) WHERE c.status = 'done'"""
        for campaign, case_id, resolved, result_text in connection.execute(query):
            case, result = json.loads(resolved), json.loads(result_text)
            particles = case["particles"]
            solver = result.get("solver") or {}
            rows.append({
                "db": os.path.basename(path), "campaign": campaign, "case_id": case_id, "case": case,
                "kind": particles["kind"], "variant": variant(case), "N": particles.get("count") or 0,
                "phi": particles.get("phi") or 0.0, "integrator": case["run"]["integrator"],
                "tolerance": case["solver"]["tolerance"], "max_iterations": case["solver"]["max_iterations"],
                "preconditioner": case["solver"].get("preconditioner", "block_jacobi"),
                "block_precision": case["solver"].get("block_precision", "double"),
                "trajectory_every": case["output"].get("trajectory_every", 0),
                "checkpoint_every": case["output"].get("checkpoint_every", 0),
                "scene": case.get("scene", "shear"), "threads": result.get("threads", 1),
                "steps": result.get("steps") or 0, "iterations": solver.get("iterations_mean"),
                "cpu": result.get("cpu_seconds"), "wall": result.get("wall_seconds"),
                "setup": result.get("setup_seconds"),
                "source": (result.get("configuration") or {}).get("source"),
            })
        connection.close()
    return rows


def measurable(row):
    """One-thread shear runs with a measured cost and no frames."""
    return (row["scene"] == "shear" and row["threads"] == 1 and row["cpu"] and row["steps"] > 0 and row["N"] > 0
            and row["trajectory_every"] == 0 and row["checkpoint_every"] == 0 and row["block_precision"] == "double")


def fittable(row):
    """Rows the base model is fitted to: euler with block Jacobi (the defaults)."""
    return (measurable(row) and row["integrator"] == "euler" and row["preconditioner"] == "block_jacobi"
            and row["iterations"] is not None)


def distinct_measurements(rows):
    """A case computed once but listed by several campaigns or databases counts once in the fit."""
    seen, out = set(), []
    for row in rows:
        key = (row["case_id"], row["cpu"])
        if key not in seen:
            seen.add(key)
            out.append(row)
    return out


def relative_least_squares(X, y):
    """min sum ((X c - y) / y)^2: every case weighs by its relative error, whatever its size."""
    weights = 1.0 / y
    return np.linalg.lstsq(X * weights[:, None], y * weights, rcond=None)[0]


def decades_below(tolerance):
    return math.log10(1e-4 / tolerance)


def twin_key(row, *varied):
    """The row's resolved case without the keys at `varied` (dotted paths): rows with equal keys differ only
    there, so their ratio measures what those keys change."""
    case = json.loads(json.dumps(row["case"]))
    for path in varied:
        *parents, leaf = path.split(".")
        node = case
        for name in parents:
            node = node.get(name, {})
        node.pop(leaf, None)
    return json.dumps(case, sort_keys=True)


def twins(rows, varied, first, second):
    """Pairs (a, b) of distinct measurements equal but for `varied`, with first(a) and second(b) true."""
    by_key = {}
    for row in rows:
        by_key.setdefault(twin_key(row, *varied), []).append(row)
    pairs = []
    for group in by_key.values():
        for a in group:
            for b in group:
                if a is not b and first(a) and second(b):
                    pairs.append((a, b))
    return pairs


def fit_kappa(rows):
    """Per kind: iterations grow by (1 + kappa) per decade of tolerance below 1e-4 (block Jacobi, euler
    twins at N <= 1000 that differ only in solver.tolerance); SOURCES' kappa where no database has them."""
    kappa = {}
    pairs = twins([r for r in rows if r["N"] <= 1000], ["solver.tolerance"], lambda a: a["tolerance"] == 1e-4,
                  lambda b: b["tolerance"] < 1e-4)
    for kind in sorted({r["kind"] for r in rows}):
        samples = [(b["iterations"] / a["iterations"] - 1.0) / decades_below(b["tolerance"])
                   for a, b in pairs if a["kind"] == kind and a["iterations"] > 0]
        kappa[kind] = (float(np.median(samples)), len(samples)) if samples else (SOURCES["kappa"], 0)
    return kappa


def size_decades(row):
    return math.log10(row["N"] / 1000.0)


# Iterations grow over the first strain units as the suspension's structure forms (pairs close up), so
# the lines' levels come from runs long enough to be past that; short runs give only ratios (twins).
STEADY_STRAIN = 5.0


# The lines' levels fitted 2026-12-16 to the 484 steady one-thread euler cases of the Figure 10 study's
# databases (figure10, reference, ladder, ladder-spheres, elastic, overlapping: N 1000 and 4000, strain
# 10-20, bubbles mostly with the Figure 10 LJ, which clusters them and adds iterations). Those databases
# are gone, and the iterations are unchanged bit for bit since (no model_version bump), so --keep-lines
# keeps them: no database at hand has as many steady runs of the kind users run.
KEPT_LINES = {
    ("bubble", "*"): (3.112, 10.19), ("bubble", "exact"): (2.773, 9.004), ("bubble", "published"): (3.434, 14.72),
    ("sphere", "*"): (4.227, 16.49), ("sphere", "full"): (4.589, 14.5), ("sphere", "published"): (3.882, 18.44),
}


def fit_growth(rows):
    """Per kind: iterations added per decade of N above 1000 (block Jacobi euler twins that differ only in
    particles.count), about the same number at every tolerance: a larger system's worst cluster is worse."""
    pairs = twins(rows, ["particles.count", "particles.box_lengths"], lambda a: a["N"] == 1000, lambda b: b["N"] > 1000)
    growth = {}
    for kind in sorted({r["kind"] for r in rows}):
        samples = [(b["iterations"] - a["iterations"]) / size_decades(b) for a, b in pairs if a["kind"] == kind]
        growth[kind] = (float(np.median(samples)), len(samples)) if samples else (0.0, 0)
    return growth


def fit_iterations(rows, kappa, growth):
    """it = (a + b phi) (1 + kappa decades below 1e-4) + g log10(N / 1000): a and b per (kind, variant),
    fitted to the runs of at least STEADY_STRAIN."""
    steady = [r for r in rows if r["case"]["run"]["strain"] >= STEADY_STRAIN] or rows

    def at_1e4(r):
        return ((r["iterations"] - growth[r["kind"]][0] * size_decades(r)) /
                (1.0 + kappa[r["kind"]][0] * decades_below(r["tolerance"])))
    lines = {}
    for key in sorted({(r["kind"], r["variant"]) for r in steady}):
        chosen = [r for r in steady if (r["kind"], r["variant"]) == key]
        X = np.array([[1.0, r["phi"]] for r in chosen])
        lines[key] = relative_least_squares(X, np.array([at_1e4(r) for r in chosen]))
    for kind in sorted({r["kind"] for r in steady}):  # the fallback for a variant without data
        chosen = [r for r in steady if r["kind"] == kind]
        X = np.array([[1.0, r["phi"]] for r in chosen])
        lines[(kind, "*")] = relative_least_squares(X, np.array([at_1e4(r) for r in chosen]))
    return lines, len(steady)


def step_features(phi, iterations):
    return [1.0, phi, iterations, iterations * phi]


def loop_per_particle_step(row):
    """Measured us per particle-step of the stepping loop, the per-step overhead taken off."""
    return (row["cpu"] / row["steps"] - SOURCES["step_seconds"]) / row["N"] * 1e6


def fit_step_cost(rows, epsilon):
    """epsilon: the size exponent per kind."""
    """Per kind: (e0, e1, i0, i1) of the euler step, us per particle, with the measured iterations."""
    step = {}
    for kind in sorted({r["kind"] for r in rows}):
        chosen = [r for r in rows if r["kind"] == kind]
        X = np.array([step_features(r["phi"], r["iterations"]) for r in chosen])
        y = np.array([loop_per_particle_step(r) / (r["N"] / 1000.0) ** epsilon[kind] for r in chosen])
        step[kind] = relative_least_squares(X, y)
    return step


def fit_epsilon(rows):
    """Per kind, the size exponent minimising the spread of log(estimate / measured) (a scan: one
    parameter each; a sphere's 6x6 blocks leave the caches at smaller N than a bubble's 3x3)."""
    epsilon = {}
    for kind in sorted({r["kind"] for r in rows}):
        chosen = [r for r in rows if r["kind"] == kind]

        def spread(value):
            trial = {kind: value}
            step = fit_step_cost(chosen, trial)
            logs = [math.log(per_particle_step(step, kind, r["phi"], r["iterations"], r["N"], trial) /
                             loop_per_particle_step(r)) for r in chosen]
            return float(np.mean(np.square(logs)))
        epsilon[kind] = float(min(np.linspace(0.0, 0.3, 31), key=spread))
    return epsilon, len({r["N"] for r in rows})


def per_particle_step(step, kind, phi, iterations, count, epsilon):
    return float(np.dot(step[kind], step_features(phi, iterations))) * (count / 1000.0) ** epsilon[kind]


def fit_setup(rows):
    """Configuration build (source built) and read (cache) from setup_seconds, a wall time: only runs on
    a nearly free core (their loop's CPU / wall >= 0.5) stand for its CPU."""
    quiet = [r for r in rows if r["setup"] is not None and r["wall"] and r["cpu"] / r["wall"] >= 0.5]
    built = [r for r in quiet if r["source"] == "built"]
    cached = [r for r in quiet if r["source"] == "cache"]
    g = relative_least_squares(np.array([[1.0, r["phi"]] for r in built]),
                               np.array([r["setup"] / r["N"] * 1e6 for r in built])) if built else np.array([0.0, 0.0])
    gc = float(np.median([r["setup"] / r["N"] * 1e6 for r in cached])) if cached else 0.0
    return g, gc, len(built), len(cached)


def fit_midpoint(rows, model):
    """Per kind: midpoint / euler CPU per step, over twins that differ only in run.integrator."""
    pairs = twins(rows, ["run.integrator"], lambda a: a["integrator"] == "euler", lambda b: b["integrator"] == "midpoint")
    factors = {}
    for kind in sorted(model.step):
        samples = [loop_per_particle_step(b) / loop_per_particle_step(a) for a, b in pairs if a["kind"] == kind]
        factors[kind] = (float(np.median(samples)), len(samples)) if samples else (SOURCES["midpoint_factor"], 0)
    return factors


def fit_ssor(rows, model):
    """Per kind, over euler twins that differ only in solver.preconditioner: SSOR's iterations as a fraction
    of block Jacobi's, and the cost of one SSOR iteration in block-Jacobi iterations (the rest of the
    step, e0 + e1 phi, taken as block Jacobi's)."""
    pairs = twins(rows, ["solver.preconditioner"], lambda a: a["preconditioner"] == "block_jacobi",
                  lambda b: b["preconditioner"] == "ssor")
    pairs = [(a, b) for a, b in pairs if a["integrator"] == "euler" and a["iterations"] and b["iterations"]]
    out = {}
    for kind in sorted(model.step):
        chosen = [(a, b) for a, b in pairs if a["kind"] == kind]
        if not chosen:
            out[kind] = (1.0, 1.0, 0)
            continue
        e0, e1, i0, i1 = model.step[kind]
        iteration_ratio = float(np.median([b["iterations"] / a["iterations"] for a, b in chosen]))
        costs = []
        for _, b in chosen:
            per_step = loop_per_particle_step(b) / (b["N"] / 1000.0) ** model.epsilon[kind]
            costs.append((per_step - (e0 + e1 * b["phi"])) / (b["iterations"] * (i0 + i1 * b["phi"])))
        out[kind] = (iteration_ratio, float(np.median(costs)), len(chosen))
    return out


def fit_inertial(rows, epsilon):
    """Per kind: the inertial step, us per particle = c0 + c1 phi (no solve: pair forces only)."""
    out = {}
    for kind in sorted({r["kind"] for r in rows}):
        chosen = [r for r in rows if r["kind"] == kind and r["integrator"] == "inertial"]
        if len(chosen) < 2:
            continue
        X = np.array([[1.0, r["phi"]] for r in chosen])
        y = np.array([loop_per_particle_step(r) / (r["N"] / 1000.0) ** epsilon[kind] for r in chosen])
        out[kind] = (relative_least_squares(X, y), len(chosen))
    return out


class Model:
    def __init__(self, iteration_lines, kappa, step, epsilon, setup, setup_cached):
        self.lines, self.kappa, self.step, self.epsilon = iteration_lines, kappa, step, epsilon
        self.setup, self.setup_cached = setup, setup_cached
        self.midpoint, self.ssor, self.inertial, self.growth = {}, {}, {}, {}

    def iterations(self, kind, variant_name, phi, tolerance, max_iterations, count, preconditioner="block_jacobi"):
        a, b = self.lines.get((kind, variant_name), self.lines[(kind, "*")])
        kappa = self.kappa.get(kind, (SOURCES["kappa"], 0))[0]
        iterations = ((a + b * phi) * (1.0 + kappa * decades_below(tolerance)) +
                      self.growth.get(kind, (0.0, 0))[0] * math.log10(max(count, 1) / 1000.0))
        if preconditioner == "ssor":
            iterations *= self.ssor.get(kind, (1.0, 1.0, 0))[0]
        return min(max(1.0, iterations), float(max_iterations))

    def euler_step(self, kind, phi, iterations, count, preconditioner):
        # An SSOR iteration costs iteration_cost block-Jacobi iterations.
        iteration_cost = self.ssor.get(kind, (1.0, 1.0, 0))[1] if preconditioner == "ssor" else 1.0
        return per_particle_step(self.step, kind, phi, iterations * iteration_cost, count, self.epsilon)

    def cpu_seconds(self, row):
        """What the model predicts for a case before it runs (no measured quantity used)."""
        kind, phi, count = row["kind"], row["phi"], row["N"]
        preconditioner = row.get("preconditioner", "block_jacobi")
        if row["integrator"] == "inertial":
            if kind in self.inertial:
                c0, c1 = self.inertial[kind][0]
                t = (c0 + c1 * phi) * (count / 1000.0) ** self.epsilon[kind]
            else:
                at_1e4 = self.iterations(kind, row["variant"], phi, 1e-4, row["max_iterations"], count)
                t = SOURCES["inertial_factor"] * self.euler_step(kind, phi, at_1e4, count, "block_jacobi")
        else:
            iterations = self.iterations(kind, row["variant"], phi, row["tolerance"], row["max_iterations"], count,
                                         preconditioner)
            t = self.euler_step(kind, phi, iterations, count, preconditioner)
            if row["integrator"] == "midpoint":
                t *= self.midpoint.get(kind, (SOURCES["midpoint_factor"], 0))[0]
        steps = row["planned_steps"]
        frames = sum(steps // every for every in (row["trajectory_every"], row["checkpoint_every"]) if every > 0)
        frame = SOURCES["frame_seconds"] + SOURCES["frame_seconds_per_particle"] * count
        return steps * (SOURCES["step_seconds"] + count * t * 1e-6) + frames * frame


def planned_steps(case):
    run, flow = case["run"], case["flow"]
    return int(round(run["strain"] / (flow["shear_rate"] * run["dt"])))


def error_table(model, rows, title="Error of the estimate (model's iterations, not the measured ones), per campaign:",
                group=lambda r: (r["db"], r["campaign"])):
    print("\n" + title)
    print("| group | | cases | median est/measured | lowest | highest | sum est / sum measured |")
    print("|---|---|---|---|---|---|---|")
    groups = {}
    for r in rows:
        groups.setdefault(group(r), []).append(r)
    everything = []
    for (db, campaign), chosen in groups.items():
        chosen = [r for r in chosen if r["cpu"] and r["scene"] == "shear"]
        if not chosen:
            continue
        ratios = np.array([model.cpu_seconds(r) / r["cpu"] for r in chosen])
        estimated, measured = sum(model.cpu_seconds(r) for r in chosen), sum(r["cpu"] for r in chosen)
        everything.extend(ratios)
        print("| %s | %s | %d | %.2f | %.2f | %.2f | %.0f / %.0f s = %.2f |" % (
            db, campaign, len(chosen), np.median(ratios), ratios.min(), ratios.max(), estimated, measured,
            estimated / measured))
    everything = np.array(everything)
    print("all: %d cases, median %.2f, lowest %.2f, highest %.2f; within x1.25: %.0f %%, within x1.5: %.0f %%" % (
        len(everything), np.median(everything), everything.min(), everything.max(),
        100 * np.mean(np.abs(np.log(everything)) <= math.log(1.25)),
        100 * np.mean(np.abs(np.log(everything)) <= math.log(1.5))))


def holdout_table(pairs):
    """Each database's cases under the model fitted without that database."""
    print("\nHeld out: each database under the model fitted to the others:")
    print("| database | cases | median est/measured | lowest | highest | sum est / sum measured |")
    print("|---|---|---|---|---|---|")
    by_db = {}
    for model, row in pairs:
        if row["cpu"] and row["scene"] == "shear":
            by_db.setdefault(row["db"], []).append((model.cpu_seconds(row), row["cpu"]))
    for db, values in by_db.items():
        ratios = np.array([e / m for e, m in values])
        estimated, measured = sum(e for e, _ in values), sum(m for _, m in values)
        print("| %s | %d | %.2f | %.2f | %.2f | %.0f / %.0f s = %.2f |" % (
            db, len(values), np.median(ratios), ratios.min(), ratios.max(), estimated, measured, estimated / measured))


def print_cpp_table(model, fitted_rows, databases):
    print("\n// ---- sweep/cost_model.cpp table (bench/cost_model/calibrate.py) ----")
    print("// Fitted to %d done one-thread euler cases of %s." % (len(fitted_rows), ", ".join(databases)))
    print("constexpr IterationLine iteration_lines[] = {")
    for (kind, name), (a, b) in sorted(model.lines.items()):
        print('    {"%s", "%s", %.4g, %.4g},' % (kind, name, a, b))
    print("};")
    print("constexpr StepCost step_costs[] = {  // us per particle-step: (e0 + e1 phi + it (i0 + i1 phi)) (N/1000)^size")
    for kind, (e0, e1, i0, i1) in sorted(model.step.items()):
        print('    {"%s", %.4g, %.4g, %.4g, %.4g, %.3g},' % (kind, e0, e1, i0, i1, model.epsilon[kind]))
    print("};")
    print("constexpr SolverCost solver_costs[] = {  // kappa, g, ssor iterations / block Jacobi's, one ssor iteration's cost")
    for kind in sorted(model.step):
        ratio, cost, _ = model.ssor.get(kind, (1.0, 1.0, 0))
        print('    {"%s", %.4g, %.4g, %.4g, %.4g},' % (kind, model.kappa[kind][0], model.growth.get(kind, (0.0, 0))[0], ratio, cost))
    print("};")
    print("constexpr IntegratorCost integrator_costs[] = {  // midpoint / euler; inertial us per particle c0 + c1 phi")
    for kind in sorted(model.step):
        c0, c1 = model.inertial[kind][0] if kind in model.inertial else (float("nan"), float("nan"))
        print('    {"%s", %.4g, %.4g, %.4g},' % (kind, model.midpoint[kind][0], c0, c1))
    print("};")
    print("constexpr double step_seconds = %.3g;" % SOURCES["step_seconds"])
    print("constexpr double frame_seconds = %.3g, frame_seconds_per_particle = %.3g;" % (
        SOURCES["frame_seconds"], SOURCES["frame_seconds_per_particle"]))
    print("constexpr double build_us_per_particle = %.4g, build_us_per_particle_phi = %.4g;" % tuple(model.setup))
    print("constexpr double cached_us_per_particle = %.4g;" % model.setup_cached)


def measure_frames(froth):
    """The per-step overhead and the cost of a trajectory frame: four short runs (seconds in all)."""
    per_step, per_frame = [], []
    with tempfile.TemporaryDirectory() as work:
        for count, strain in ((200, 0.8), (800, 0.4)):
            cpu = {}
            for every in (0, 1):
                case = {"scene": "shear", "particles": {"kind": "sphere", "count": count, "phi": 0.3},
                        "run": {"dt": 0.002, "strain": strain, "steady_from": strain / 4, "block_strain": strain / 4},
                        "solver": {"tolerance": 1e-4}, "output": {"trajectory_every": every}}
                path = os.path.join(work, "case.json")
                with open(path, "w") as out:
                    json.dump(case, out)
                out_dir = os.path.join(work, "run-%d-%d" % (count, every))
                subprocess.run([froth, "run", path, "--out", out_dir, "-q", "-t", "1", "--config-cache",
                                os.path.join(work, "cache")], check=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
                with open(os.path.join(out_dir, "result.json")) as result_file:
                    result = json.load(result_file)
                cpu[every], steps = result["cpu_seconds"], result["steps"]
            per_step.append((count, cpu[0] / steps))
            per_frame.append((count, (cpu[1] - cpu[0]) / steps))
    for name, samples in (("step without frames", per_step), ("trajectory frame", per_frame)):
        (n1, s1), (n2, s2) = samples
        slope = (s2 - s1) / (n2 - n1)
        print("%s: %.3g s + %.3g s per particle (N %d: %.3g s, N %d: %.3g s)" % (
            name, s1 - slope * n1, slope, n1, s1, n2, s2))


def fit_model(fitted, measured, verbose, iteration_rows=(), keep_lines=False):
    """The model: its base (euler, block Jacobi) fitted to `fitted`, the integrators and SSOR to the twins
    and inertial runs among `measured`; with `verbose`, each part's fit and its in-sample error."""
    kappa = fit_kappa(fitted)
    growth = fit_growth(fitted)
    if keep_lines:
        lines, steady_count = {key: np.array(value) for key, value in KEPT_LINES.items()}, 0
    else:
        lines, steady_count = fit_iterations(list(fitted) + list(iteration_rows), kappa, growth)
    epsilon, sizes = fit_epsilon(fitted)
    step = fit_step_cost(fitted, epsilon)
    setup, setup_cached, built, cached = fit_setup(fitted)
    model = Model(lines, kappa, step, epsilon, setup, setup_cached)
    model.growth = growth
    model.midpoint = fit_midpoint(measured, model)
    model.ssor = fit_ssor(measured, model)
    model.inertial = fit_inertial(measured, epsilon)
    if not verbose:
        return model
    print("\nIterations per solve, it = (a + b phi) (1 + kappa log10(1e-4 / tolerance)) (fitted to solver.iterations_mean):")
    for kind, (value, count) in sorted(kappa.items()):
        print("  %-8s kappa %.3f (%s), g %.3f (%d size twins)" % (
            kind, value, "%d tolerance twins" % count if count else "SOURCES: no twins", growth[kind][0], growth[kind][1]))
    print("  lines a + b phi %s" % ("kept (KEPT_LINES, --keep-lines)" if keep_lines else
                                    "fitted to the %d runs of strain >= %g" % (steady_count, STEADY_STRAIN)))
    for key, (a, b) in sorted(lines.items()):
        chosen = [r for r in fitted if (r["kind"], r["variant"]) == key or (key[1] == "*" and r["kind"] == key[0])]
        ratios = np.array([model.iterations(r["kind"], key[1], r["phi"], r["tolerance"], 10**9, r["N"]) / r["iterations"]
                           for r in chosen])
        print("  %-8s %-10s a %.3f b %.3f  (%d cases; est/measured median %.2f, range %.2f-%.2f)" % (
            key[0], key[1], a, b, len(chosen), np.median(ratios), ratios.min(), ratios.max()))
    print("\nEuler step, us per particle-step = (e0 + e1 phi + it (i0 + i1 phi)) (N/1000)^epsilon, epsilon %s "
          "(scanned over %d particle counts):" % (", ".join("%s %.2f" % item for item in sorted(epsilon.items())), sizes))
    for kind, coefficients in sorted(step.items()):
        chosen = [r for r in fitted if r["kind"] == kind]
        ratios = np.array([(SOURCES["step_seconds"] + per_particle_step(step, kind, r["phi"], r["iterations"], r["N"],
                                                                          epsilon) * r["N"] * 1e-6) * r["steps"] / r["cpu"]
                           for r in chosen])
        print("  %-8s e0 %.4f e1 %.4f i0 %.4f i1 %.4f  (%d cases; with measured iterations est/measured median "
              "%.2f, range %.2f-%.2f)" % ((kind,) + tuple(coefficients) + (len(chosen), np.median(ratios),
                                                                             ratios.min(), ratios.max())))
        if min(coefficients) < 0:
            print("  warning: a negative coefficient for %s: the data cannot separate the terms" % kind)
    print("\nIntegrators and preconditioner (twins: cases equal but for that key):")
    for kind in sorted(step):
        factor, count = model.midpoint.get(kind, (SOURCES["midpoint_factor"], 0))
        print("  %-8s midpoint / euler %.3f (%s)" % (kind, factor, "%d twins" % count if count else "SOURCES"))
        ratio, cost, count = model.ssor.get(kind, (1.0, 1.0, 0))
        print("  %-8s ssor: iterations x %.3f, one iteration x %.3f block Jacobi's (%d twins)" % (kind, ratio, cost, count))
        if kind in model.inertial:
            (c0, c1), count = model.inertial[kind]
            print("  %-8s inertial step %.4f + %.4f phi us per particle (%d cases)" % (kind, c0, c1, count))
        else:
            print("  %-8s inertial: SOURCES' %.2f x euler at 1e-4 (no inertial cases)" % (kind, SOURCES["inertial_factor"]))
    print("\nConfiguration: built %.2f + %.2f phi us per particle (%d quiet builds), cached %.2f us per particle "
          "(%d quiet reads)" % (setup[0], setup[1], built, setup_cached, cached))
    return model


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("databases", nargs="*", default=DEFAULT_DBS)
    parser.add_argument("--holdout", action="store_true", help="also each database under a fit without it")
    parser.add_argument("--keep-lines", action="store_true",
                        help="keep the iteration lines' levels a + b phi of KEPT_LINES instead of fitting them")
    parser.add_argument("--iterations-only", nargs="*", default=[], metavar="DB",
                        help="databases whose iteration counts are used (the lines' levels) but not their CPU times: "
                             "run by an older engine whose results are bit for bit today's, so the same iterations, "
                             "but whose speed was not")
    parser.add_argument("--measure-frames", metavar="FROTH",
                        help="measure the per-step overhead and the frame cost with this froth (seconds)")
    args = parser.parse_args()
    if args.measure_frames:
        measure_frames(args.measure_frames)
        return
    rows = load(args.databases)
    for row in rows:
        row["planned_steps"] = planned_steps(row["case"]) if row["scene"] == "shear" else row["steps"]
    iteration_rows = [r for r in load(args.iterations_only) if fittable(r)]
    fitted = distinct_measurements([r for r in rows if fittable(r)])
    if not fitted:
        sys.exit("no done one-thread euler shear cases in " + ", ".join(args.databases))
    skipped = len(rows) - sum(1 for r in rows if fittable(r))
    print("%d done cases in %d databases; %d distinct measurements fitted, %d rows not fittable "
          "(other integrator, scene, threads or frames)" % (len(rows), len(args.databases), len(fitted), skipped))

    measured = distinct_measurements([r for r in rows if measurable(r)])
    model = fit_model(fitted, measured, verbose=True, iteration_rows=iteration_rows, keep_lines=args.keep_lines)
    error_table(model, rows)
    error_table(model, measured, "Error of the estimate, per integrator and preconditioner (one-thread runs):",
                group=lambda r: (r["integrator"], r["preconditioner"]))
    if args.holdout:
        held_out = []
        for path in args.databases:
            name = os.path.basename(path)
            others = distinct_measurements([r for r in rows if fittable(r) and r["db"] != name])
            others_measured = distinct_measurements([r for r in rows if measurable(r) and r["db"] != name])
            if others:
                model_without = fit_model(others, others_measured, verbose=False, iteration_rows=iteration_rows,
                                          keep_lines=args.keep_lines)
                held_out.extend((model_without, r) for r in rows if r["db"] == name and r["kind"] in model_without.step)
        holdout_table(held_out)
    print_cpp_table(model, fitted, [os.path.basename(p) for p in args.databases])


if __name__ == "__main__":
    main()
