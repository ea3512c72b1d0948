#!/usr/bin/python3
"""Spheres with lubrication and a gap floor but no contact repulsion: do they overlap in stock LAMMPS too?

The paper's spheres (froth `published`) have no repulsion and fail froth's overlap rule (centre distance
0.9 d) from phi 0.4 (issue 13, docs/figure10.md). This runs, on one configuration, gdot 1:
  LAMMPS lubricateU (flaglog 1, the `lammps` model: the closest stock form of the published pair law;
         yukawa/colloid with A = 0, so no repulsion; cutinner = 2a + h_min)
  froth  `lammps` spheres without repulsion (the same law as LAMMPS)
  froth  `published` spheres (the paper's law, no repulsion)
the froth runs with the overlap rule off (run.max_overlap_distance 0) so they show how deep they go,
and prints eta_r and the overlap statistics of each (min centre distance, pairs overlapping).

Usage: /usr/bin/python3 bench/lammps/without_repulsion.py [--phi 0.4] [--count 500] [--strain 2] [--dt 0.001]
                                                        [--froth build/froth] [--work DIR]
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import benchlib as b  # noqa: E402


def froth_without_repulsion(config, dt, strain, lubrication):
    case = b.froth_case(config, dt, strain, "euler", 4)
    case["model"]["lubrication"] = lubrication
    case["model"]["repulsion"] = None
    if lubrication == "published":
        case["model"]["preset"] = "published"
    case["run"]["max_overlap_distance"] = 0
    return case


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--phi", type=float, default=0.4)
    p.add_argument("--count", type=int, default=500)
    p.add_argument("--strain", type=float, default=2.0)
    p.add_argument("--dt", type=float, default=0.001)
    p.add_argument("--froth", default=b.DEFAULT_FROTH)
    p.add_argument("--work", default="/tmp/froth-without-repulsion")
    args = p.parse_args()
    froth = os.path.abspath(args.froth)
    work = os.path.join(args.work, "N%d_phi%g_strain%g_dt%g" % (args.count, args.phi, args.strain, args.dt))
    os.makedirs(work, exist_ok=True)
    config = os.path.join(work, "config.h5")
    positions, box, radius = b.make_configuration(froth, args.phi, args.count, 1, config)

    b.REPULSION["strength"] = 0.0  # yukawa/colloid A = 0: the pair style stays, the force is gone
    lammps = b.run_lammps("lubricateU", positions, box, radius, args.dt, args.strain, 4,
                          os.path.join(work, "lammps_lubricateU_A0"))
    rows = [("LAMMPS lubricateU, A = 0", lammps["eta_r"], lammps["overlaps"]["min_centre_distance_diameters"],
             lammps["overlaps"]["max_overlapping_pairs"])]
    for lubrication in ("lammps", "published"):
        result = b.run_froth(froth, froth_without_repulsion(config, args.dt, args.strain, lubrication),
                             os.path.join(work, "froth_" + lubrication))
        o = result["overlaps"]
        rows.append(("froth %s, no repulsion" % lubrication, result["eta_r"], o["min_centre_distance_diameters"],
                     o["max_overlapping_pairs"]))
    print("phi %g, N %d, strain %g, dt %g, gdot 1, h_min 0.01 a, no contact repulsion" %
          (args.phi, args.count, args.strain, args.dt))
    print("| run | eta_r | min centre distance / d | max pairs overlapping |")
    print("|---|---|---|---|")
    for name, eta, r_min, pairs in rows:
        print("| %s | %.3f | %.4f | %d |" % (name, eta, r_min, pairs))
    with open(os.path.join(work, "summary.json"), "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
