#!/usr/bin/env python3
"""eta_r against strain for shear runs, with the steady window and its block means marked.

    /usr/bin/python3 analysis/series.py runs/bubbles --out series.png
    /usr/bin/python3 analysis/series.py froth-work/<case_id> froth-work/<other> --out series.pdf

DIR is a run folder of `froth run` (or a case folder of a sweep) holding result.json: its `series`
is the sampled eta_r per strain, its `case` the resolved case. Drawn per run: the series as a line;
the steady window from run.steady_from to the end shaded; each complete block of run.block_strain
as a horizontal segment at its mean (the blocks whose scatter gives eta_r_stderr, a last partial
block left out as the engine does); and the run's eta_r with its +-1 standard error as a band.
Several DIRs are overlaid. The output format follows the extension of --out (png, pdf, svg).
"""
import argparse
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import frothfiles  # noqa: E402

SCRIPT = "series.py"


def block_means(strain, eta_r, steady_from, block_strain, end_strain):
    """[(start, end, mean)] of the complete blocks, by the engine's rule (observables/viscosity.cpp)."""
    complete = max(0, math.floor((end_strain - steady_from) / block_strain + 1e-9))
    steady = strain >= steady_from - 1e-12
    block = np.floor((strain - steady_from) / block_strain + 1e-9).astype(int)
    means = []
    for b in range(complete):
        chosen = steady & (block == b)
        if chosen.any():
            start = steady_from + b * block_strain
            means.append((start, start + block_strain, float(eta_r[chosen].mean())))
    return means


def load(directory):
    result = frothfiles.read_result(SCRIPT, directory)
    series = result.get("series")
    if not series:
        frothfiles.fail(SCRIPT, f"{directory}/result.json has no series (not a finished shear run?)")
    data = np.array([[s, np.nan if e is None else e] for s, e in series], dtype=float)
    run = result["case"]["run"]
    particles = result["case"]["particles"]
    return {
        "label": f"{particles['kind']} $\\phi$={particles['phi']:g}",
        "strain": data[:, 0], "eta_r": data[:, 1],
        "steady_from": float(run["steady_from"]), "block_strain": float(run["block_strain"]),
        "end": float(result.get("strain", run["strain"])),
        "mean": result.get("eta_r"), "stderr": result.get("eta_r_stderr"),
    }


def draw(ax, run, colour):
    ax.plot(run["strain"], run["eta_r"], color=colour, linewidth=0.8, alpha=0.8, label=run["label"])
    ax.axvspan(run["steady_from"], run["end"], color=colour, alpha=0.06)
    means = block_means(run["strain"], run["eta_r"], run["steady_from"], run["block_strain"], run["end"])
    for k, (start, end, mean) in enumerate(means):
        ax.plot([start, end], [mean, mean], color=colour, linewidth=2.2,
                label=f"block means ({len(means)} of strain {run['block_strain']:g})" if k == 0 else None)
    if run["mean"] is not None:
        stderr = run["stderr"] or 0.0
        text = f"$\\eta_r$ = {run['mean']:.4g}" + (f" ± {stderr:.2g}" if run["stderr"] is not None else "")
        ax.axhspan(run["mean"] - stderr, run["mean"] + stderr, xmin=0, xmax=1, color=colour, alpha=0.15)
        ax.axhline(run["mean"], color=colour, linestyle="--", linewidth=1, label=text)
    ax.axvline(run["steady_from"], color=colour, linestyle=":", linewidth=1)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dirs", nargs="+", metavar="DIR", help="run folder(s) holding result.json; overlaid")
    parser.add_argument("--out", default="series.png", help="image file; png, pdf or svg (default series.png)")
    args = parser.parse_args()
    figure, ax = plt.subplots(figsize=(7, 4.2))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, directory in enumerate(args.dirs):
        draw(ax, load(directory), colours[k % len(colours)])
    ax.set_xlabel("strain $\\dot\\gamma t$")
    ax.set_ylabel("$\\eta_r$")
    ax.set_title("relative viscosity; shaded: steady window (from run.steady_from), bars: block means", fontsize=9)
    ax.legend(fontsize=7)
    frothfiles.save(figure, args.out)


if __name__ == "__main__":
    main()
