#!/usr/bin/python3
"""Where froth's and LAMMPS's trajectories part: per-particle position differences, split by distance
to each pair of box faces (an excess near the y faces points at the Lees-Edwards images).

Needs a finished crosscheck.py work directory (its config.h5, froth_midpoint/case.json and
lammps_lubricateU/dump.txt). Reruns the froth case to --strain with a trajectory every 40 steps (the
LAMMPS dump interval, read from its in.lmp) and compares frame by frame.

Usage: /usr/bin/python3 bench/lammps/trajectory_divergence.py DIR [--strain 1] [--froth build-bench/froth]
       [--pair 645 646]  (0-based indices of a pair whose distance to print in both codes)
"""
import argparse
import json
import os
import re
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import benchlib as b  # noqa: E402


def froth_frames(froth, work, strain, every):
    case = json.load(open(os.path.join(work, "froth_midpoint", "case.json")))
    case["run"].update({"strain": strain, "steady_from": 0.2 * strain, "block_strain": 0.4 * strain})
    case["output"] = {"trajectory_every": every}
    run_dir = os.path.join(work, "froth_trajectory")
    os.makedirs(run_dir, exist_ok=True)
    case_path = os.path.join(run_dir, "case.json")
    json.dump(case, open(case_path, "w"), indent=1)
    trajectory = os.path.join(run_dir, "out", "trajectory.h5md")
    if not os.path.exists(trajectory):
        subprocess.run([froth, "run", case_path, "--out", os.path.join(run_dir, "out"), "--threads", "1", "--quiet"],
                       check=True, env=b.single_thread_env())
    f = h5py.File(trajectory, "r")
    group = f["particles"][list(f["particles"].keys())[0]]
    steps = [int(s) for s in group["position/step"][:]]
    return steps, group["position/value"][:], f["observables/lees_edwards_offset/value"][:]


def le_difference(a, c, box, offset):
    """a - c under the orthogonal Lees-Edwards minimum image with x shift `offset` across y."""
    d = a - c
    shift = np.round(d[..., 1] / box[1])
    d[..., 0] -= shift * offset
    d[..., 1] -= shift * box[1]
    d[..., 2] -= np.round(d[..., 2] / box[2]) * box[2]
    d[..., 0] -= np.round(d[..., 0] / box[0]) * box[0]
    return d


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("work")
    p.add_argument("--strain", type=float, default=1.0)
    p.add_argument("--froth", default=b.DEFAULT_FROTH)
    p.add_argument("--band", type=float, default=1.25, help="distance to a face counted as near")
    p.add_argument("--pair", type=int, nargs=2)
    p.add_argument("--affine-lag", type=int, default=0,
                   help="steps of affine motion LAMMPS missed (1 for lubricateU started from v = 0, which "
                        "benchlib no longer does)")
    args = p.parse_args()
    script = open(os.path.join(args.work, "lammps_lubricateU", "in.lmp")).read()
    dump_every = int(re.search(r"dump frames all custom (\d+)", script).group(1))
    args.dt = float(re.search(r"timestep (\S+)", script).group(1))
    steps, positions, offsets = froth_frames(os.path.abspath(args.froth), args.work, args.strain, dump_every)
    print("froth frame 'step s' vs LAMMPS lubricateU step s (affine lag %d steps removed)" % args.affine_lag)
    print("%6s %7s %10s  %s" % ("step", "strain", "rms all", "rms near / away from the faces normal to x, y, z"))
    for step, x, lengths, xy in b.read_dump_frames(os.path.join(args.work, "lammps_lubricateU", "dump.txt")):
        if step not in steps or step == 0:
            continue
        i = steps.index(step)
        mine = positions[i]
        d = le_difference(x, mine, lengths, offsets[i])
        d[:, 0] += args.affine_lag * b.SHEAR_RATE * args.dt * mine[:, 1]
        n = np.linalg.norm(d, axis=1)
        parts = []
        for axis in range(3):
            near = (mine[:, axis] < args.band) | (mine[:, axis] > lengths[axis] - args.band)
            parts.append("%s %.5f / %.5f" % ("xyz"[axis], np.sqrt((n[near] ** 2).mean()), np.sqrt((n[~near] ** 2).mean())))
        line = "%6d %7.4f %10.5f  %s" % (step, step * args.dt * b.SHEAR_RATE, np.sqrt((n ** 2).mean()), "   ".join(parts))
        if args.pair:
            a, c = args.pair
            r_lammps = np.linalg.norm(le_difference(x[c], x[a], lengths, xy))
            r_froth = np.linalg.norm(le_difference(mine[c], mine[a], lengths, offsets[i]))
            line += "   pair r/d: LAMMPS %.4f froth %.4f" % (r_lammps / (2 * b.RADIUS), r_froth / (2 * b.RADIUS))
        print(line)


if __name__ == "__main__":
    main()
