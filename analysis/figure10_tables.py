#!/usr/bin/env python3
"""docs/figure10.md's tables: one Markdown table per preset and shear rate, both fit weightings.

    /usr/bin/python3 analysis/figure10_tables.py --db figure10.db [--campaign figure10-study] [--froth build/froth]

Runs `froth table CAMPAIGN --format json --where model.preset=P --where flow.shear_rate=G` once per
weighting (none: the paper's ordinary least squares; stderr: 1/stderr^2) and prints eta_r +- stderr per
phi and curve, then c1, c2 and the rms residual of each fit. A point is `failed (k of n)` or
`pending` where replicas are missing; such points are not fitted. `drifting N %`: a replica's steady
window still trends (froth table's 1 % trend test on the block means; N the change across the window).
"""
import argparse

from campaigndb import DEFAULT_FROTH, drift_text, froth_table


def cell(point):
    if point["eta_r"] is None:
        return f"failed ({point['replicas_failed']} of {point['replicas']})" if point["replicas_failed"] else "pending"
    text = f"{point['eta_r']:.3f}"
    if point["eta_r_stderr"] is not None:
        text += f" ± {point['eta_r_stderr']:.2g}"
    missing = point["replicas"] - point["replicas_done"]
    if point["replicas_failed"]:
        text += f" ({point['replicas_failed']} failed)"
    elif missing:
        text += f" ({missing} pending)"
    if point.get("replicas_drifting") and point.get("drift_relative_change") is not None:
        text += drift_text(point["drift_relative_change"])
    return text


def fit_cells(curves, field, form):
    return [("—" if not c["fit"] else form % c["fit"][field]) for c in curves]


def print_facet(title, plain, weighted):
    curves = plain["curves"]
    if not curves:
        return
    print(f"\n**{title}**\n")
    print("| phi | " + " | ".join(c["label"] for c in curves) + " |")
    print("|---" * (len(curves) + 1) + "|")
    xs = sorted({p["x"] for c in curves for p in c["points"]})
    for x in xs:
        row = []
        for c in curves:
            found = [p for p in c["points"] if p["x"] == x]
            row.append(cell(found[0]) if found else "—")
        print(f"| {x:g} | " + " | ".join(row) + " |")
    for name, data in (("OLS", plain["curves"]), ("1/stderr^2", weighted["curves"])):
        print(f"| c1 ({name}) | " + " | ".join(fit_cells(data, "c1", "%.3g")) + " |")
        print(f"| c2 ({name}) | " + " | ".join(fit_cells(data, "c2", "%.3g")) + " |")
        print(f"| rms ({name}) | " + " | ".join(fit_cells(data, "rms_residual", "%.2g")) + " |")
    print("| points fitted | " + " | ".join(str(c["fit"]["points"]) if c["fit"] else "0" for c in curves) + " |")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--db", required=True)
    parser.add_argument("--campaign", default="figure10-study")
    parser.add_argument("--froth", default=DEFAULT_FROTH)
    parser.add_argument("--presets", default="corrected,published")
    parser.add_argument("--shear-rates", default="1,0.05")
    args = parser.parse_args()
    for preset in args.presets.split(","):
        for rate in args.shear_rates.split(","):
            conditions = [f"model.preset={preset}", f"flow.shear_rate={rate}"]
            plain = froth_table("figure10_tables.py", args.froth, args.db, args.campaign, conditions, "none")
            weighted = froth_table("figure10_tables.py", args.froth, args.db, args.campaign, conditions, "stderr")
            print_facet(f"{preset}, shear rate {rate}", plain, weighted)


if __name__ == "__main__":
    main()
