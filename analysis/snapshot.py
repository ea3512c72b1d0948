#!/usr/bin/env python3
"""A trajectory frame seen along z, as in the paper's Figure 9: one disc per particle, coloured.

    /usr/bin/python3 analysis/snapshot.py runs/bubbles --out snapshot.png
    /usr/bin/python3 analysis/snapshot.py runs/bubbles --pair --color q6 --out first-last.png
    /usr/bin/python3 analysis/snapshot.py runs/spheres runs/bubbles --half-size --out side-by-side.pdf

DIR is a run folder holding trajectory.h5md (or the file itself); give two to set runs side by side
(spheres against bubbles), on one colour scale. The view is the x-y plane, every particle drawn as a
disc of its radius (or half of it with --half-size, so that the ones behind show through) at its
stored position, far (small z) drawn first. The solid rectangle is the box the positions are stored
in; the dashed parallelogram is the sheared cell of that frame (xy tilt = the Lees-Edwards offset).

Colours (--color):
  stress  the particle's shear stress Sigma_xy (/observables/particle_stress, written by every
          shear run; the case's force / length^2 units); red-blue about 0 when it has both signs
  g_eta   the local correlation of the paper's Eq. 6.1 within 1.5 d (/observables/g_eta)
  q6      Steinhardt q6 within 1.5 d (/observables/q6)
g_eta and q6 exist after `froth analyze DIR --all --write`; frames never analysed hold NaN and
are refused. --pair shows the first and the last frame (Figures 11-13 style). The output format
follows the extension of --out (png, pdf, svg).
"""
import argparse
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import frothfiles  # noqa: E402

import h5py  # noqa: E402

SCRIPT = "snapshot.py"
COLOURS = {
    "stress": ("particle stress $\\Sigma_{xy}$", "plasma"),
    "g_eta": ("local correlation $g(\\eta)$ (Eq. 6.1)", "viridis"),
    "q6": ("Steinhardt $q_6$", "viridis"),
}


def frame_index(requested, frames, path):
    index = requested if requested >= 0 else frames + requested
    if not 0 <= index < frames:
        frothfiles.fail(SCRIPT, f"--frame {requested} is outside the {frames} frames of {path} (0..{frames - 1})")
    return index


def colour_values(observables, colour, index, path, directory):
    if colour == "stress":
        if "particle_stress" not in observables:
            frothfiles.fail(SCRIPT, f"{path} has no /observables/particle_stress (not a shear run?)")
        return observables["particle_stress/value"][index][:, 0, 1].astype(float)
    if colour not in observables:
        frothfiles.fail(SCRIPT, f"{path} lacks /observables/{colour}: run `froth analyze {directory} --all --write` first")
    values = observables[f"{colour}/value"][index].astype(float)
    if np.isnan(values).all():
        frothfiles.fail(SCRIPT, f"frame {index} of {path} was never analysed: run `froth analyze {directory} --all --write`")
    return values


def run_label(directory):
    """'bubble phi=0.5' from the run's result.json when there is one, else the folder name."""
    result = pathlib.Path(directory) / "result.json"
    try:
        particles = json.loads(result.read_text())["case"]["particles"]
        return f"{particles['kind']} $\\phi$={particles['phi']:g}"
    except (OSError, KeyError, TypeError, ValueError):
        return pathlib.Path(directory).name


def read_frame(directory, requested, colour):
    path = frothfiles.trajectory_path(directory)
    try:
        trajectory = h5py.File(path, "r")
    except OSError as error:
        frothfiles.fail(SCRIPT, f"cannot open {path}: {error}")
    with trajectory:
        particles = trajectory["particles/all"]
        frames = particles["position/value"].shape[0]
        index = frame_index(requested, frames, path)
        observables = trajectory["observables"]
        return {
            "position": particles["position/value"][index].astype(float),
            "radius": particles["radius"][()].astype(float),
            "edges": particles["box/edges/value"][index].astype(float),
            "strain": float(observables["strain/value"][index]) if "strain" in observables else float("nan"),
            "values": colour_values(observables, colour, index, path, directory),
            "index": index,
            "label": run_label(directory),
        }


def draw(ax, frame, scale, norm, cmap):
    order = np.argsort(frame["position"][:, 2])  # far first: the nearest disc ends on top
    xy = frame["position"][order, :2]
    diameters = 2 * frame["radius"][order] * scale
    discs = EllipseCollection(diameters, diameters, np.zeros(len(order)), units="xy", offsets=xy,
                              offset_transform=ax.transData, cmap=cmap, norm=norm,
                              edgecolors="black", linewidths=0.2)
    discs.set_array(frame["values"][order])
    ax.add_collection(discs)
    lx, ly, tilt = frame["edges"][0, 0], frame["edges"][1, 1], frame["edges"][1, 0]
    ax.plot([0, lx, lx, 0, 0], [0, 0, ly, ly, 0], color="black", linewidth=0.8)
    ax.plot([0, lx, lx + tilt, tilt, 0], [0, 0, ly, ly, 0], color="black", linewidth=0.8, linestyle="--")
    ax.set_aspect("equal")
    ax.set_xlabel("x (flow)")
    ax.set_ylabel("y (gradient)")
    ax.set_title(f"{frame['label']}: frame {frame['index']}, strain {frame['strain']:.3g}", fontsize=9)
    return discs


def set_limits(ax, frames):
    """One view for every panel: the largest box and tilt range of the frames shown."""
    margin = max(f["radius"].max() for f in frames)
    left = min(min(0.0, f["edges"][1, 0]) for f in frames)
    right = max(f["edges"][0, 0] + max(0.0, f["edges"][1, 0]) for f in frames)
    top = max(f["edges"][1, 1] for f in frames)
    ax.set_xlim(left - margin, right + margin)
    ax.set_ylim(-margin, top + margin)


def colour_scale(frames, colour):
    """(norm, colour map) shared by every panel. Stress of both signs: diverging about 0."""
    values = np.concatenate([f["values"] for f in frames])
    values = values[np.isfinite(values)]
    low, high = (values.min(), values.max()) if values.size else (0.0, 1.0)
    if colour == "stress" and low < 0 < high:
        bound = max(-low, high)
        return matplotlib.colors.Normalize(-bound, bound), "RdBu_r"
    return matplotlib.colors.Normalize(low, high if high > low else low + 1), COLOURS[colour][1]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dirs", nargs="+", metavar="DIR", help="run folder(s) with trajectory.h5md (at most 2)")
    parser.add_argument("--frame", type=int, default=-1, help="frame index (negative counts from the end; default -1)")
    parser.add_argument("--pair", action="store_true", help="the first and the last frame side by side")
    parser.add_argument("--color", choices=sorted(COLOURS), default="stress", help="what the discs show (default stress)")
    parser.add_argument("--half-size", action="store_true", help="discs of half the particle radius")
    parser.add_argument("--out", default="snapshot.png", help="image file; png, pdf or svg (default snapshot.png)")
    args = parser.parse_args()
    if len(args.dirs) > 2:
        parser.error("at most two run folders (side by side)")
    if args.pair and args.frame != -1:
        parser.error("--pair shows frames 0 and -1; leave out --frame")
    requested = [0, -1] if args.pair else [args.frame]
    # panels[row][column]: one run's frames side by side; two runs side by side, frames down.
    by_run = [[read_frame(d, k, args.color) for k in requested] for d in args.dirs]
    panels = by_run if len(args.dirs) == 1 else [list(row) for row in zip(*by_run)]
    frames = [f for row in panels for f in row]
    label = COLOURS[args.color][0]
    norm, cmap = colour_scale(frames, args.color)
    rows, columns = len(panels), len(panels[0])
    figure, axes = plt.subplots(rows, columns, figsize=(4.2 * columns + 0.8, 3.9 * rows), squeeze=False)
    for row, row_axes in zip(panels, axes):
        for frame, ax in zip(row, row_axes):
            discs = draw(ax, frame, 0.5 if args.half_size else 1.0, norm, cmap)
            set_limits(ax, frames)
    figure.colorbar(discs, ax=axes.ravel().tolist(), label=label, shrink=0.85)
    frothfiles.save(figure, args.out)


if __name__ == "__main__":
    main()
