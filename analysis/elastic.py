#!/usr/bin/env python3
"""The interface-modulus study from a froth database: eta_r and its elastic part against E.

    /usr/bin/python3 analysis/elastic.py --db elastic.db --campaign elastic-modulus --out elastic.png [--table]

One row of panels per preset, one column per shear rate; in each panel eta_r against E on a log axis,
one line per (phi, delta_max), replicas averaged (error bar: their standard error, or the run's own
block error for a single replica). E = 0 resolves to no elastic law at all; it cannot sit on a log
axis, so each phi's E = 0 value is a dotted horizontal line. A second figure (the same name with
`-parts` before the extension) shows the elastic part of eta_r (eta_r_parts.elastic) the same way.
--table prints the Markdown tables of docs/elastic.md: per point eta_r, the elastic part, the deepest
overlap (centre distance / d) and the pairs at the deflection cap, with failures named.
"""
import argparse
import json
import os
import sqlite3
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from campaigndb import replica_mean  # noqa: E402


def rows_of(db, campaign):
    found = db.execute("SELECT campaign_id FROM campaigns WHERE name = ?", (campaign,)).fetchone()
    if found is None:
        sys.exit(f"elastic.py: no campaign '{campaign}' in the database")
    return db.execute(
        "SELECT cc.user_case, c.resolved, c.status, c.error, r.eta_r, r.eta_r_stderr, r.eta_r_elastic, r.overlaps "
        "FROM campaign_cases cc JOIN cases c USING (case_id) LEFT JOIN results r USING (case_id) "
        "WHERE cc.campaign_id = ?", (found[0],)).fetchall()


def points(rows):
    """{(preset, shear_rate, phi, delta_max or None): {E: [case dicts]}}"""
    table = {}
    for user, resolved, status, error, eta, err, elastic, overlaps in rows:
        user, resolved = json.loads(user), json.loads(resolved)
        law = resolved["model"].get("elastic")
        modulus = float(law["E"]) if law else 0.0
        cap = float(law["delta_max"]) if law else None
        key = (resolved["model"]["preset"], float(resolved["flow"]["shear_rate"]),
               float(resolved["particles"]["phi"]), cap)
        table.setdefault(key, {}).setdefault(modulus, []).append(
            {"status": status, "error": error, "eta_r": eta, "stderr": err, "elastic": elastic,
             "overlaps": json.loads(overlaps) if overlaps else {}})
    return table


def baseline(table, preset, rate, phi):
    for (p, g, f, cap), by_e in table.items():
        if (p, g, f, cap) == (preset, rate, phi, None):
            return replica_mean(by_e[0.0], "eta_r")[0] if 0.0 in by_e else None
    return None


def draw(table, field, out, ylabel):
    presets = sorted({k[0] for k in table})
    rates = sorted({k[1] for k in table}, reverse=True)
    figure, axes = plt.subplots(len(presets), len(rates), figsize=(6.2 * len(rates), 4.4 * len(presets)),
                                squeeze=False)
    phis = sorted({k[2] for k in table})
    for r, preset in enumerate(presets):
        for c, rate in enumerate(rates):
            ax = axes[r][c]
            plotted = 0
            for key in sorted(k for k in table if k[0] == preset and k[1] == rate and k[3] is not None):
                colour = f"C{phis.index(key[2]) % 10}"
                es = sorted(e for e in table[key] if e > 0)
                ys, errs = zip(*[replica_mean(table[key][e], field) for e in es]) if es else ((), ())
                keep = [i for i, y in enumerate(ys) if y is not None]
                plotted += len(keep)
                style = "-o" if key[3] == min(k[3] for k in table if k[3] is not None) else "--s"
                ax.errorbar([es[i] for i in keep], [ys[i] for i in keep],
                            yerr=[errs[i] or 0 for i in keep], fmt=style, color=colour, capsize=2, markersize=4,
                            label=f"phi {key[2]:g}, delta_max {key[3]:g}")
                if field == "eta_r":
                    zero = baseline(table, preset, rate, key[2])
                    if zero is not None:
                        ax.axhline(zero, color=colour, linestyle=":", linewidth=0.8)
            if plotted:
                ax.set_xscale("log")
            else:
                ax.text(0.5, 0.5, "no finished case yet", ha="center", transform=ax.transAxes)
            ax.set_xlabel("E (interface modulus, case units)")
            ax.set_ylabel(ylabel)
            ax.set_title(f"{preset}, shear rate {rate:g}" + (" (dotted: E = 0)" if field == "eta_r" else ""),
                         fontsize=9)
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=6)
    figure.tight_layout()
    figure.savefig(out, dpi=110)


def print_tables(table):
    for preset in sorted({k[0] for k in table}):
        for rate in sorted({k[1] for k in table}, reverse=True):
            print(f"\n**{preset}, shear rate {rate:g}**\n")
            print("| phi | delta_max | E | eta_r | elastic part | min centre distance / d | pairs at cap | failed |")
            print("|---|---|---|---|---|---|---|---|")
            for key in sorted((k for k in table if k[0] == preset and k[1] == rate),
                              key=lambda k: (k[2], -1 if k[3] is None else k[3])):
                for e in sorted(table[key]):
                    cases = table[key][e]
                    eta, err = replica_mean(cases, "eta_r")
                    part, _ = replica_mean(cases, "elastic")
                    done = [c for c in cases if c["status"] == "done"]
                    r_min = min((c["overlaps"].get("min_centre_distance_diameters") or float("nan") for c in done),
                                default=float("nan"))
                    cap = max((c["overlaps"].get("max_pairs_at_elastic_cap", 0) for c in done), default=0)
                    failed = [c["error"].splitlines()[0][:60] for c in cases if c["status"] == "failed" and c["error"]]
                    pending = sum(c["status"] in ("queued", "running") for c in cases)
                    eta_text = "—" if eta is None else (f"{eta:.4f} ± {err:.2g}" if err else f"{eta:.4f}")
                    part_text = "—" if part is None else f"{part:.4f}"
                    note = "; ".join(failed) + (f"{pending} pending" if pending else "")
                    print(f"| {key[2]:g} | {'—' if key[3] is None else f'{key[3]:g}'} | {e:g} | {eta_text} | "
                          f"{part_text} | {r_min:.3f} | {cap} | {note} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--db", required=True, help="froth SQLite database")
    parser.add_argument("--campaign", default="elastic-modulus", help="campaign name (default elastic-modulus)")
    parser.add_argument("--out", default="elastic.png", help="output image (PNG, PDF, SVG by extension)")
    parser.add_argument("--table", action="store_true", help="also print the Markdown tables")
    args = parser.parse_args()
    try:
        db = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)
        table = points(rows_of(db, args.campaign))
    except sqlite3.Error as error:
        sys.exit(f"elastic.py: cannot read '{args.db}': {error}")
    if not table:
        sys.exit(f"elastic.py: campaign '{args.campaign}' has no cases")
    draw(table, "eta_r", args.out, "eta_r (relative viscosity)")
    stem, extension = os.path.splitext(args.out)
    draw(table, "elastic", f"{stem}-parts{extension}", "elastic part of eta_r")
    if args.table:
        print_tables(table)
    print(f"wrote {args.out} and {stem}-parts{extension}: {len(table)} lines")


if __name__ == "__main__":
    main()
