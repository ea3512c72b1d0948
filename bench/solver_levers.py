#!/usr/bin/python3
"""Issue 18's solver levers: one froth run per (case, tolerance, solver.preconditioner, solver.predictor).

Prints CG iterations per solve (mean, max), CPU seconds per step and eta_r +- stderr for each; with
--callgrind also the instruction counts (valgrind --tool=callgrind) of the whole run, of
Dynamics::step and of ConjugateGradient::solve. One thread, one configuration per (N, phi) made with
`froth config --seed 1` and cached in the work directory. Cases are kind:phi:model:integrator with
model `default` (the corrected preset: spheres `full`, bubbles `exact`) or `lammps` (the bench's
matched LAMMPS model, benchlib.py). Results: bench/README.md "Solver levers".
"""
import argparse
import json
import os
import re
import shutil
import subprocess

import benchlib


def solver_case(config, kind, model, integrator, tolerance, steps, preconditioner, predictor, dt=0.001):
    case = {"scene": "shear", "seed": 1,
            "particles": {"kind": kind, "radius": benchlib.RADIUS, "from": os.path.abspath(config)},
            "run": {"dt": dt, "strain": steps * dt, "integrator": integrator, "sample_every": benchlib.SAMPLE_EVERY,
                    "steady_from": 0.0, "block_strain": steps * dt / 2},
            "solver": {"tolerance": tolerance, "preconditioner": preconditioner, "predictor": predictor}}
    if model == "lammps":
        case["model"] = {"lubrication": "lammps", "far_field": "rigid", "h_min": benchlib.H_MIN,
                         "h_cut": benchlib.H_CUT, "repulsion": dict(benchlib.REPULSION)}
    return case


def callgrind(froth, case_path, out_dir):
    """Instruction counts: the run, Dynamics::step and ConjugateGradient::solve (inclusive)."""
    profile = os.path.join(os.path.dirname(case_path), "callgrind.out")
    env = dict(benchlib.single_thread_env(), OMP_WAIT_POLICY="passive")  # froth would re-exec itself to set it
    subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + profile, froth, "run", case_path,
                    "--out", out_dir, "-t", "1", "-q"], env=env, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", profile], capture_output=True, text=True).stdout
    def count(pattern):
        match = re.search(r"^\s*([\d,]+) .*" + pattern, text, re.M)
        return int(match.group(1).replace(",", "")) if match else 0
    return count("PROGRAM TOTALS"), count(r"froth::Dynamics::step\(bool\)"), count(r"ConjugateGradient<\d>::solve")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--froth", default=os.path.join(benchlib.REPO, "build", "froth"))
    ap.add_argument("--work", default=os.path.join(benchlib.REPO, "build-bench", "solver-levers"))
    ap.add_argument("--count", type=int, default=1000)
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--cases", default="sphere:0.3:lammps:euler,sphere:0.3:lammps:midpoint")
    ap.add_argument("--tolerances", default="1e-4,1e-6")
    ap.add_argument("--variants", default="block_jacobi:previous,block_jacobi:latest,ssor:previous,ssor:latest",
                    help="preconditioner:predictor,...")
    ap.add_argument("--callgrind", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    for spec in a.cases.split(","):
        kind, phi, model, integrator = spec.split(":")
        config = os.path.join(a.work, "config_%d_%s.h5" % (a.count, phi))
        benchlib.make_configuration(a.froth, float(phi), a.count, 1, config)
        for tolerance in a.tolerances.split(","):
            for variant in a.variants.split(","):
                preconditioner, predictor = variant.split(":")
                name = "_".join([str(a.count), kind, phi, model, integrator, tolerance, preconditioner, predictor])
                run_dir = os.path.join(a.work, name)
                os.makedirs(run_dir, exist_ok=True)
                case_path = os.path.join(run_dir, "case.json")
                with open(case_path, "w") as f:
                    json.dump(solver_case(config, kind, model, integrator, float(tolerance), a.steps, preconditioner,
                                          predictor), f, indent=1)
                out_dir = os.path.join(run_dir, "out")
                shutil.rmtree(out_dir, ignore_errors=True)
                subprocess.run([a.froth, "run", case_path, "--out", out_dir, "-t", "1", "-q"],
                               env=benchlib.single_thread_env(), check=True)
                with open(os.path.join(out_dir, "result.json")) as f:
                    r = json.load(f)
                line = "%s %s %s %s tol %s %s %s: it/solve %.2f (max %d), cpu/step %.5f s, eta_r %.10f +- %.2g" % (
                    kind, phi, model, integrator, tolerance, preconditioner, predictor, r["solver"]["iterations_mean"],
                    r["solver"]["iterations_max"], r["cpu_seconds"] / a.steps, r["eta_r"], r.get("eta_r_stderr") or 0)
                if a.callgrind:
                    shutil.rmtree(out_dir)
                    line += ", Ir run %d step %d solve %d" % callgrind(a.froth, case_path, out_dir)
                print(line, flush=True)


if __name__ == "__main__":
    main()
