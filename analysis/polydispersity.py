#!/usr/bin/env python3
"""The polydispersity study from a froth database: eta_r and the crystalline fraction against the size spread.

    /usr/bin/python3 analysis/polydispersity.py --db poly.db --campaign polydispersity --out poly.png [--table] [--froth build/froth]

The spread is the lognormal radius distribution's sd / mean as the case asked for it (a plain number
radius, the monodisperse case, is spread 0). One column per shear rate; top row eta_r, bottom row the
crystalline fraction at the end of the run (ten Wolde-Frenkel, physics.md 8), one line per (kind, phi),
replicas averaged (error bar: their standard error, or the run's own block error for a single replica).
A point whose steady window still trends is drawn hollow: the drift test is `froth table`'s own (its
JSON's replicas_drifting and drift_relative_change), matched to the point by the curve's group keys.
--table prints the Markdown tables of docs/polydispersity.md: per point eta_r, the crystalline
fraction, the realised radius spread and the drift, with failures named.
"""
import argparse
import json
import sqlite3
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from campaigndb import DEFAULT_FROTH, drift_text, froth_table, replica_mean  # noqa: E402

def rows_of(db, campaign):
    found = db.execute("SELECT campaign_id FROM campaigns WHERE name = ?", (campaign,)).fetchone()
    if found is None:
        sys.exit(f"polydispersity.py: no campaign '{campaign}' in the database")
    return db.execute(
        "SELECT c.case_id, cc.user_case, c.resolved, c.status, c.error, r.eta_r, r.eta_r_stderr, "
        "r.crystalline_fraction, r.q6_mean, json_extract(r.result, '$.particle_sizes') "
        "FROM campaign_cases cc JOIN cases c USING (case_id) LEFT JOIN results r USING (case_id) "
        "WHERE cc.campaign_id = ?", (found[0],)).fetchall()


def spread_of(radius):
    if isinstance(radius, dict):
        return float(radius.get("sd", 0.0)) / float(radius["mean"])
    return 0.0


ABSENT = "<absent>"


def value_at(resolved, dotted):
    """The resolved case's value at a dotted key path, or ABSENT where froth table's group_keys say so:
    the path is missing, or leads to an object (a law given by its keys, a radius distribution)."""
    node = resolved
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return ABSENT
        node = node[part]
    return ABSENT if isinstance(node, dict) else node


def drift_of(curves, resolved):
    """(replicas drifting, relative change across the window) of the froth table point holding RESOLVED."""
    phi = float(resolved["particles"]["phi"])
    for curve in curves:
        if all(value_at(resolved, key) == value for key, value in curve["group_keys"].items()):
            for point in curve["points"]:
                if abs(float(point["x"]) - phi) < 1e-12:
                    return point["replicas_drifting"], point["drift_relative_change"]
    return 0, None


def points(rows, curves):
    """{(shear_rate, label, phi): {spread: [case dicts]}}; label: the kind, with the preset when not corrected"""
    table = {}
    for _case_id, user, resolved, status, error, eta, err, crystal, q6, sizes in rows:
        user, resolved = json.loads(user), json.loads(resolved)
        spread = spread_of(user.get("particles", {}).get("radius", resolved["particles"]["radius"]))
        preset = resolved["model"].get("preset", "corrected")
        label = resolved["particles"]["kind"] + ("" if preset == "corrected" else f" ({preset})")
        key = (float(resolved["flow"]["shear_rate"]), label, float(resolved["particles"]["phi"]))
        drifting, drift = drift_of(curves, resolved)
        table.setdefault(key, {}).setdefault(spread, []).append(
            {"status": status, "error": error, "eta_r": eta, "stderr": err, "crystalline_fraction": crystal,
             "q6_mean": q6, "sizes": json.loads(sizes) if sizes else None, "drift": drift, "drifting": drifting > 0})
    return table


def draw(table, out):
    rates = sorted({key[0] for key in table}, reverse=True)
    fig, axes = plt.subplots(2, len(rates), figsize=(5.5 * len(rates), 8), squeeze=False)
    for column, rate in enumerate(rates):
        for key in sorted(k for k in table if k[0] == rate):
            _, kind, phi = key
            spreads = sorted(table[key])
            style = "-o" if kind.startswith("sphere") else "--s"
            label = f"{kind} phi={phi:g}"
            for row, field in ((0, "eta_r"), (1, "crystalline_fraction")):
                xs, ys, es, hollow = [], [], [], []
                for s in spreads:
                    value, error = replica_mean(table[key][s], field)
                    if value is None:
                        continue
                    xs.append(s)
                    ys.append(value)
                    es.append(error or 0.0)
                    hollow.append(any(c["drifting"] for c in table[key][s]))
                ax = axes[row][column]
                line = ax.errorbar(xs, ys, yerr=es, fmt=style, capsize=3, label=label)[0]
                drifting = [(x, y) for x, y, h in zip(xs, ys, hollow) if h]
                if drifting:
                    ax.plot(*zip(*drifting), "o", mfc="white", mec=line.get_color(), ms=9, zorder=5)
        axes[0][column].set_title(f"shear rate {rate:g}")
        axes[0][column].set_ylabel("eta_r")
        axes[1][column].set_ylabel("crystalline fraction (end of run)")
        axes[1][column].set_xlabel("radius spread sd / mean (lognormal)")
        for ax in (axes[0][column], axes[1][column]):
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
    fig.text(0.5, 0.005, "hollow: the steady window still drifts (1 % trend test)", ha="center", fontsize=8)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    fig.savefig(out, dpi=110)


def cell(cases, field, digits):
    failed = [c for c in cases if c["status"] == "failed"]
    value, error = replica_mean(cases, field)
    if value is None:
        if failed:
            return f"failed ({len(failed)} of {len(cases)})"
        return "pending"
    text = f"{value:.{digits}f}"
    if error:
        text += f" ± {error:.2g}"
    if failed:
        text += f" ({len(failed)} failed)"
    return text


def print_tables(table):
    for rate in sorted({key[0] for key in table}, reverse=True):
        keys = sorted(k for k in table if k[0] == rate)
        spreads = sorted({s for k in keys for s in table[k]})
        print(f"\n**shear rate {rate:g}**\n")
        print("| spread | " + " | ".join(f"{k[1]} phi={k[2]:g}: eta_r | crystalline" for k in keys) + " |")
        print("|---|" + "---|---|" * len(keys))
        for s in spreads:
            cells = []
            for k in keys:
                cases = table[k].get(s, [])
                eta = cell(cases, "eta_r", 4) if cases else "—"
                drifts = [c["drift"] for c in cases if c["drifting"] and c["drift"] is not None]
                if drifts:
                    eta += drift_text(drifts[0])
                cells += [eta, cell(cases, "crystalline_fraction", 3) if cases else "—"]
            print(f"| {s:g} | " + " | ".join(cells) + " |")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--db", required=True)
    parser.add_argument("--campaign", default="polydispersity")
    parser.add_argument("--out", help="PNG to write")
    parser.add_argument("--table", action="store_true", help="print the Markdown tables")
    parser.add_argument("--froth", default=DEFAULT_FROTH, help="the froth CLI whose `froth table` gives the drift test")
    args = parser.parse_args()
    db = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)
    curves = froth_table("polydispersity.py", args.froth, args.db, args.campaign)["curves"]
    table = points(rows_of(db, args.campaign), curves)
    if not table:
        sys.exit("polydispersity.py: the campaign has no cases")
    if args.out:
        draw(table, args.out)
    if args.table:
        print_tables(table)


if __name__ == "__main__":
    main()
