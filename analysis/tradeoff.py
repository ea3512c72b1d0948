#!/usr/bin/env python3
"""The fidelity study as a picture: each knob setting's eta_r error against its cost.

    /usr/bin/python3 analysis/tradeoff.py --db froth.db --campaign fidelity-quick --out tradeoff.png
    build/froth table fidelity-quick --tradeoff --format json > t.json
    /usr/bin/python3 analysis/tradeoff.py --json t.json --out tradeoff.pdf

Reads `froth table NAME --tradeoff --format json` (docs/fidelity.md): with --db it runs that command
(the froth binary from --froth, default build/froth of this checkout, else `froth` on PATH), with
--json it reads its saved output. One panel per system; per knob one colour, each setting a point
at x = its CPU cost relative to the reference and y = its eta_r minus the reference's in percent,
with the combined standard error as the error bar. The reference is the star at (1, 0); the grey band is
the 2 % agreement bound; filled points agree with the reference, open ones do not; the cheapest
agreeing setting of each knob is ringed. Settings not done (failed, pending) are left out. The
output format follows the extension of --out (png, pdf, svg).
"""
import argparse
import json
import pathlib
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import frothfiles  # noqa: E402

SCRIPT = "tradeoff.py"


def froth_binary(given):
    if given:
        return given
    built = pathlib.Path(__file__).resolve().parent.parent / "build" / "froth"
    if built.exists():
        return str(built)
    found = shutil.which("froth")
    if found is None:
        frothfiles.fail(SCRIPT, "no froth binary: build it (make build) or give --froth PATH")
    return found


def load_report(args):
    if args.json:
        try:
            return json.loads(pathlib.Path(args.json).read_text())
        except (OSError, ValueError) as error:
            frothfiles.fail(SCRIPT, f"cannot read {args.json}: {error}")
    command = [froth_binary(args.froth), "table", args.campaign, "--tradeoff", "--format", "json", "--db", args.db]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        frothfiles.fail(SCRIPT, f"{' '.join(command)} failed: {done.stderr.strip()}")
    return json.loads(done.stdout)


def points(knob, reference):
    """(cost, difference %, error %, agrees, cheapest, label) of every non-reference setting with numbers."""
    out = []
    for s in knob["settings"]:
        agreement, cost = s.get("agreement"), s.get("cost_vs_reference")
        if s["reference"] or not agreement or cost is None:
            continue
        combined = agreement.get("combined_stderr")
        error = 100 * combined / reference if combined is not None and reference else 0.0
        out.append((cost, agreement["difference_percent"], error, agreement["agrees"], s["cheapest_agreeing"],
                    s["setting"]))
    return out


def draw_system(ax, system, tolerance_percent):
    reference = system["reference"].get("eta_r")
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    ax.axhspan(-tolerance_percent, tolerance_percent, color="0.9", zorder=0)
    ax.axhline(0, color="0.5", linewidth=0.6)
    ax.plot(1, 0, "*", color="black", markersize=10, label="reference", zorder=3)
    for k, knob in enumerate(system["knobs"]):
        colour = colours[k % len(colours)]
        for n, (cost, difference, error, agrees, cheapest, label) in enumerate(points(knob, reference)):
            ax.errorbar(cost, difference, yerr=error, fmt="o", color=colour, markerfacecolor=colour if agrees else "white",
                        markersize=5, capsize=2, label=knob["knob"] if n == 0 else None)
            if cheapest:
                ax.plot(cost, difference, "o", markersize=11, markerfacecolor="none", markeredgecolor=colour)
            ax.annotate(label, (cost, difference), fontsize=5, xytext=(3, 3), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_xlabel("CPU cost / reference")
    ax.set_ylabel("$\\eta_r$ - reference (%)")
    title = system["system"] + (f": reference $\\eta_r$ = {reference:.4g}" if reference is not None else "")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=6, loc="best")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--db", help="results database (with --campaign)")
    source.add_argument("--json", help="saved output of `froth table NAME --tradeoff --format json`")
    parser.add_argument("--campaign", help="campaign name (with --db)")
    parser.add_argument("--froth", help="froth binary (default: build/froth of this checkout, else PATH)")
    parser.add_argument("--out", default="tradeoff.png", help="image file; png, pdf or svg (default tradeoff.png)")
    args = parser.parse_args()
    if args.db and not args.campaign:
        parser.error("--db needs --campaign")
    report = load_report(args)
    systems = report.get("systems", [])
    if not systems:
        frothfiles.fail(SCRIPT, f"campaign {report.get('campaign')} has no systems in its trade-off report")
    tolerance = 100 * report["rule"]["relative_tolerance"]
    figure, axes = plt.subplots(1, len(systems), figsize=(5.2 * len(systems), 4.2), squeeze=False)
    for system, ax in zip(systems, axes[0]):
        draw_system(ax, system, tolerance)
    figure.suptitle(f"{report['campaign']}: eta_r error vs cost per knob (filled: agrees, ringed: cheapest agreeing)",
                    fontsize=10)
    frothfiles.save(figure, args.out)


if __name__ == "__main__":
    main()
