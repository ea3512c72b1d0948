#!/usr/bin/env python3
"""Structure vs strain from a trajectory: mean q6, crystalline fraction and mean g(eta).

    build/froth analyze runs/bubbles --all --write
    /usr/bin/python3 analysis/structure.py runs/bubbles --out structure.png
    /usr/bin/python3 analysis/structure.py runs/spheres runs/bubbles --out compare.png   # overlaid

DIR holds trajectory.h5md (or is the file). The values are the H5MD elements that
`froth analyze --write` stores under /observables (g_eta_mean, g_eta_std, q6_mean,
crystalline_fraction); the strain of each analysed frame is looked up by step in
/observables/strain. Reference lines: q6 of a perfect FCC lattice (0.5745) and g(eta) = 1 of an
ideal gas.
"""
import argparse
import json
import pathlib
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import frothfiles  # noqa: E402

FCC_Q6 = 0.5745
NEEDED = ("q6_mean", "crystalline_fraction", "g_eta_mean")


def element(observables, name):
    group = observables[name]
    return np.asarray(group["step"][()]), np.asarray(group["value"][()], dtype=float)


def strain_of_steps(observables, steps):
    if "strain" not in observables:
        return None
    all_steps, all_strain = element(observables, "strain")
    lookup = dict(zip(all_steps.tolist(), all_strain.tolist()))
    if not all(s in lookup for s in steps.tolist()):
        return None
    return np.array([lookup[s] for s in steps.tolist()])


def load(directory):
    """The analysed frames of one run: x values, x label and the series, or exits with the fix."""
    path = frothfiles.trajectory_path(directory)
    try:
        trajectory = h5py.File(path, "r")
    except OSError as error:
        sys.exit(f"structure.py: cannot open {path}: {error}")
    with trajectory:
        observables = trajectory.get("observables")
        missing = [n for n in NEEDED if observables is None or n not in observables]
        if missing:
            sys.exit(f"structure.py: {path} lacks /observables/{', '.join(missing)}: "
                     f"run `froth analyze {directory} --all --write` first")
        steps, q6 = element(observables, "q6_mean")
        _, crystalline = element(observables, "crystalline_fraction")
        _, g_eta = element(observables, "g_eta_mean")
        g_eta_std = element(observables, "g_eta_std")[1] if "g_eta_std" in observables else None
        strain = strain_of_steps(observables, steps)
    analysed = ~np.isnan(q6)  # frames never analysed hold NaN
    if not analysed.any():
        sys.exit(f"structure.py: no analysed frame in {path}: run `froth analyze {directory} --all --write`")
    run = {"path": path, "steps": steps[analysed], "q6": q6[analysed], "crystalline": crystalline[analysed],
           "g_eta": g_eta[analysed], "g_eta_std": None if g_eta_std is None else g_eta_std[analysed]}
    run["x"], run["x_label"] = ((strain[analysed], "strain (gdot t)") if strain is not None
                                else (run["steps"], "step"))
    return run


def default_label(directory):
    """The particle kind from the run's case.json, else the folder name."""
    case = pathlib.Path(directory) / "case.json"
    try:
        return json.loads(case.read_text())["particles"]["kind"]
    except (OSError, KeyError, ValueError, TypeError):
        return pathlib.Path(directory).name


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dirs", metavar="DIR", nargs="+",
                        help="run folder with trajectory.h5md, or the file itself; several are overlaid")
    parser.add_argument("--label", action="append", default=[],
                        help="legend label per DIR, in order (default: particles.kind from DIR/case.json)")
    parser.add_argument("--out", default="structure.png", help="output image")
    args = parser.parse_args()
    if len(args.label) > len(args.dirs):
        sys.exit(f"structure.py: {len(args.label)} --label for {len(args.dirs)} DIR")
    labels = args.label + [default_label(d) for d in args.dirs[len(args.label):]]
    runs = [load(d) for d in args.dirs]
    several = len(runs) > 1
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True)
    for k, (run, label) in enumerate(zip(runs, labels)):
        prefix = f"{label}: " if several else ""
        colour = f"C{k}" if several else None
        top.plot(run["x"], run["q6"], "o-", color=colour, markersize=3, label=prefix + "mean q6")
        top.plot(run["x"], run["crystalline"], "s--", color=colour if several else "C1", markersize=3,
                 label=prefix + "crystalline fraction")
        bottom.errorbar(run["x"], run["g_eta"], yerr=run["g_eta_std"], fmt="o-", capsize=3, markersize=3,
                        color=colour if several else "C2",
                        label=prefix + "mean g(eta) within 1.5 d (bars: spread over particles)")
        print(f"{run['path']} ({label}): {len(run['steps'])} frames, q6 {run['q6'].min():.3f}..{run['q6'].max():.3f}"
              f" (last {run['q6'][-1]:.3f}), crystalline {run['crystalline'].max():.3f} at most"
              f" (last {run['crystalline'][-1]:.3f}), g_eta {run['g_eta'].min():.3f}..{run['g_eta'].max():.3f}")
    top.axhline(FCC_Q6, color="grey", linestyle="--", linewidth=0.8, label="FCC q6 = 0.5745")
    top.set_ylim(0, 1)
    top.set_ylabel("q6, fraction")
    top.legend(fontsize=7)
    top.grid(alpha=0.3)
    bottom.axhline(1.0, color="grey", linestyle="--", linewidth=0.8, label="ideal gas")
    bottom.set_xlabel(runs[0]["x_label"])
    bottom.set_ylabel("g(eta) (Eq. 6.1)")
    bottom.legend(fontsize=7)
    bottom.grid(alpha=0.3)
    figure.suptitle("Structure of " + (", ".join(labels) if several else str(runs[0]["path"])))
    figure.tight_layout()
    figure.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
