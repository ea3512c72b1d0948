#!/usr/bin/python3
"""Cross-check froth against stock LAMMPS on one sphere configuration (physics.md 12).

Pairs run on the same configuration, dt and strain, one thread each:
  froth midpoint (two solves a step)   vs  LAMMPS lubricateU (inertialess, two CG solves a step)
  froth inertial (density)             vs  LAMMPS lubricate + fix nve/sphere (same density)
Model: froth `lammps` lubrication (l = a, flaglog 1), rigid far field with flagVF, yukawa/colloid
repulsion A = 50, kappa = 100, cut at centre distance 1.06 d; cutinner = 2a + h_min, cutoff = 2a + h_cut.

Usage: /usr/bin/python3 bench/lammps/crosscheck.py [--count 1000] [--phi 0.3] [--strain 1] [--dt 0.001]
                                                   [--froth build-bench/froth] [--blocks 8] [--work DIR]
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import benchlib as b  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--count", type=int, default=1000)
    p.add_argument("--phi", type=float, default=0.3)
    p.add_argument("--strain", type=float, default=1.0)
    p.add_argument("--dt", type=float, default=0.001)
    p.add_argument("--density", type=float, default=1.0, help="mass density of the explicit pair")
    p.add_argument("--blocks", type=int, default=8, help="steady blocks of equal strain (after 20%% start-up)")
    p.add_argument("--froth", default=b.DEFAULT_FROTH)
    p.add_argument("--work", default="/tmp/froth-crosscheck")
    p.add_argument("--only", choices=["inertialess", "inertial"], help="run one pair only")
    args = p.parse_args()

    froth = os.path.abspath(args.froth)
    work = os.path.join(args.work, "N%d_phi%g_strain%g_dt%g" % (args.count, args.phi, args.strain, args.dt))
    os.makedirs(work, exist_ok=True)
    config = os.path.join(work, "config.h5")
    positions, box, radius = b.make_configuration(froth, args.phi, args.count, 1, config)
    assert abs(radius - b.RADIUS) < 1e-12

    pairs = []
    if args.only in (None, "inertialess"):
        pairs.append(("midpoint", "lubricateU"))
    if args.only in (None, "inertial"):
        pairs.append(("inertial", "lubricate"))

    rows, summary = [], {"args": vars(args), "pairs": []}
    for integrator, style in pairs:
        case = b.froth_case(config, args.dt, args.strain, integrator, args.blocks, density=args.density)
        f = b.run_froth(froth, case, os.path.join(work, "froth_" + integrator))
        f["code"] = "froth " + integrator
        l = b.run_lammps(style, positions, box, radius, args.dt, args.strain, args.blocks,
                         os.path.join(work, "lammps_" + style), density=args.density)
        diff, combined, within = b.agreement(f, l)
        steady_from = 0.2 * args.strain
        paired = b.paired_difference(os.path.join(work, "froth_" + integrator, "out"),
                                     os.path.join(work, "lammps_" + style), args.dt, steady_from,
                                     (args.strain - steady_from) / args.blocks, args.strain)
        rows.append((f, b.froth_overlap_text(f)))
        rows.append((l, b.lammps_overlap_text(l)))
        summary["pairs"].append({"froth": {k: f.get(k) for k in ("eta_r", "eta_r_stderr", "wall_seconds", "steps",
                                                               "overlaps", "eta_r_parts", "solver", "cpu_seconds")},
                                 "lammps": l, "difference": diff, "combined_stderr": combined,
                                 "paired_difference": paired["eta_r"], "paired_difference_stderr": paired["eta_r_stderr"],
                                 "time_ratio_lammps_over_froth": b.cost_seconds(l) / b.cost_seconds(f),
                                 "wall_ratio_lammps_over_froth": l["wall_seconds"] / f["wall_seconds"]})

    print("\nN = %d, phi = %g, strain = %g, dt = %g, one thread each, %s" %
          (args.count, args.phi, args.strain, args.dt, work))
    print("times: CPU seconds of the stepping loop (the machine is shared; wall in brackets)")
    header = "%-20s %-18s %10s %10s %12s  %s" % ("code", "eta_r +- stderr", "s/step", "s/strain", "(wall s/step)",
                                               "overlaps (r < 2a)")
    print(header)
    print("-" * len(header))
    for r, overlaps in rows:
        per_step = b.cost_seconds(r) / r["steps"]
        print("%-20s %-18s %10.4g %10.4g %12.4g  %s" % (r["code"], b.eta_text(r["eta_r"], r["eta_r_stderr"]),
                                                      per_step, per_step / (args.dt * b.SHEAR_RATE),
                                                      r["wall_seconds"] / r["steps"], overlaps))
    print()
    for (integrator, style), pair in zip(pairs, summary["pairs"]):
        diff, combined = pair["difference"], pair["combined_stderr"]
        verdict = ("agree within 2 combined stderr" if combined and abs(diff) <= 2 * combined else
                   "DISAGREE beyond 2 combined stderr" if combined else "no stderr (too few blocks)")
        print("froth %-9s vs LAMMPS %-10s: d eta_r = %+.4f (combined stderr %s, %s); CPU time LAMMPS/froth = %.2f" %
              (integrator, style, diff, "%.4f" % combined if combined else "n/a", verdict,
               pair["time_ratio_lammps_over_froth"]))
        print("    sample-by-sample froth - LAMMPS (same blocks): %+.4f +- %s" %
              (pair["paired_difference"], "%.4f" % pair["paired_difference_stderr"]
               if pair["paired_difference_stderr"] is not None else "n/a"))
    with open(os.path.join(work, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=1, default=float)
    print("details: %s" % os.path.join(work, "summary.json"))


if __name__ == "__main__":
    main()
