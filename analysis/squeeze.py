#!/usr/bin/env python3
"""The paper's Figure 4: surface gap h vs time of two bodies pushed together by a constant force.

    /usr/bin/python3 analysis/squeeze.py runs/sq-spheres runs/sq-bubbles --out fig4.png

Each RESULT_DIR holds the result.json of a `froth run` of scene `squeeze` (its `gap_series` is a
list of [t, h]). Next to each run it draws the analytic curve of physics.md 10 for that run's
resolved case: t(h) = integral from h to h0 of a_sq(max(h', h_min)) / f dh' (pure lubrication,
`far_field: none`), or of (2 a_sq + R0) / (2 f) with a far field, a_sq from physics.md 4.
Gaps and times are shown in units of a and of mu a^2 / f, so runs of different sizes compare.
"""
import argparse
import json
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

GAMMA_E = 0.5772156649015329
LN2 = math.log(2.0)


def squeeze_coefficient(case, h):
    """a_sq(h) of physics.md 4 for the resolved case (h already floored)."""
    a = case["particles"]["radius"]
    mu = case["flow"]["viscosity"]
    model = case["model"]
    xi = h / a
    log = np.log(1.0 / xi)
    if case["particles"]["kind"] == "sphere":
        law = model.get("lubrication", "full")
        if law == "lammps":
            return 6 * math.pi * mu * a * (1 / (4 * xi) + 9 / 40 * log)
        return 6 * math.pi * mu * a * (1 / (4 * xi) + 9 / 40 * log + 3 / 112 * xi * log)
    if model.get("bubble_squeeze", "exact") == "published":
        return math.pi * mu * a * (2 * log + 4 * (GAMMA_E + LN2))
    dilute_drag = {"bubble": 4 * math.pi * mu * a, "rigid": 6 * math.pi * mu * a, "none": 0.0}[model["far_field"]]
    c0 = 2 * (GAMMA_E + LN2) - dilute_drag / (2 * math.pi * mu * a)
    return math.pi * mu * a * (log + c0)


def far_field_drag(case):
    a = case["particles"]["radius"]
    mu = case["flow"]["viscosity"]
    return {"bubble": 4 * math.pi * mu * a, "rigid": 6 * math.pi * mu * a, "none": 0.0}[case["model"]["far_field"]]


def analytic_curve(case, h_end):
    """(t, h) from h0 down to h_end: dt/dh = -(2 a_sq + R0) / (2 f), trapezoid on a log grid."""
    params = case["scene_params"]
    force = params["force"]
    h0 = params["initial_gap"]
    h_min = case["model"]["h_min"]
    h = np.geomspace(h0, max(h_end, 1e-6 * h0), 4000)
    resistance = 2 * squeeze_coefficient(case, np.maximum(h, h_min)) + far_field_drag(case)
    rate = resistance / (2 * force)  # dt per unit of gap closed
    t = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * -np.diff(h))])
    return t, h


def label_of(case):
    model = case["model"]
    kind = case["particles"]["kind"]
    law = model.get("lubrication") if kind == "sphere" else model.get("bubble_squeeze")
    return f"{kind}s ({law}, far field {model['far_field']})"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("result_dirs", nargs="+", metavar="RESULT_DIR", help="folder with a squeeze result.json")
    parser.add_argument("--out", default="fig4.png", help="output image")
    parser.add_argument("--linear", action="store_true", help="linear gap axis (default logarithmic)")
    args = parser.parse_args()
    figure, axes = plt.subplots(figsize=(6.4, 4.8))
    for number, folder in enumerate(args.result_dirs):
        path = pathlib.Path(folder) / "result.json"
        try:
            result = json.loads(path.read_text())
        except (OSError, ValueError) as error:
            sys.exit(f"squeeze.py: cannot read {path}: {error}")
        case = result.get("case", {})
        if case.get("scene") != "squeeze" or not result.get("gap_series"):
            sys.exit(f"squeeze.py: {path} is not a squeeze run with a gap_series")
        a = case["particles"]["radius"]
        time_unit = case["flow"]["viscosity"] * a * a / case["scene_params"]["force"]
        series = np.array([p for p in result["gap_series"] if p[1] is not None], dtype=float)
        colour = f"C{number % 10}"
        label = label_of(case)
        axes.plot(series[:, 0] / time_unit, series[:, 1] / a, "o", markersize=4, markerfacecolor="none",
                  markevery=max(1, len(series) // 60), color=colour, label=f"{label}: froth")
        positive = series[series[:, 1] > 0, 1]
        t, h = analytic_curve(case, positive.min() if len(positive) else case["model"]["h_min"])
        axes.plot(t / time_unit, h / a, "-", color=colour, linewidth=1.2, label=f"{label}: physics.md 10")
        contact = result.get("contact_time")
        if contact is not None:
            axes.axvline(contact / time_unit, color=colour, linestyle=":", linewidth=0.8)
        print(f"{folder}: {label}, {len(series)} points, end {result.get('end_reason')}, "
              f"final gap {series[-1, 1] / a:.4g} a at t = {series[-1, 0] / time_unit:.4g} mu a^2/f, "
              f"analytic t there {np.interp(-series[-1, 1], -h, t) / time_unit:.4g}")
    if not args.linear:
        axes.set_yscale("log")
    axes.set_xlabel("t (mu a^2 / f)")
    axes.set_ylabel("h / a (surface gap)")
    axes.set_title("Two bodies squeezed together by a constant force")
    axes.grid(alpha=0.3, which="both")
    axes.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
