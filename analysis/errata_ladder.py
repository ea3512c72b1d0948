#!/usr/bin/env python3
"""The errata ladder's table (docs/figure10.md): each rung's eta_r and its share of the published gap.

    /usr/bin/python3 analysis/errata_ladder.py --db ladder.db [--campaign errata-ladder] [--campaign-file F]

A rung is one value of the campaign's `model` axis (campaigns/errata-ladder.json): the published preset,
one erratum repaired on its own, or several cumulatively, up to the corrected preset. Per kind, shear
rate and phi it prints eta_r of every rung, its difference from the first rung (published), and that
difference as a share of the whole gap from the first rung to the last (corrected; negative: the other
way). Failed rungs
are named with their reason.
"""
import argparse
import json
import os
import sqlite3
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def rung_name(model):
    if model == {"preset": "published"}:
        return "published"
    if model == {"preset": "corrected"}:
        return "corrected"
    return ", ".join(f"{k}: {json.dumps(v, sort_keys=True)}" for k, v in sorted(model.items()))


def merged(base, overlay):
    out = dict(base)
    for key, value in overlay.items():
        out[key] = merged(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def expanded_model(base_model, rung, sweep):
    model = merged(base_model, rung)
    for path, values in sweep.items():  # later model.* axes with one value (e.g. model.elastic: [null])
        if path.startswith("model.") and len(values) == 1:
            model[path.split(".", 1)[1]] = values[0]
    return model


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--db", required=True)
    parser.add_argument("--campaign", default="errata-ladder")
    args = parser.parse_args()
    db = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)
    found = db.execute("SELECT campaign_id, definition FROM campaigns WHERE name = ?", (args.campaign,)).fetchone()
    if found is None:
        sys.exit(f"errata_ladder.py: no campaign '{args.campaign}' in {args.db}")
    campaign_id, definition = found
    campaign = json.loads(definition)
    sweeps, base_model = campaign["sweeps"], campaign.get("base", {}).get("model", {})
    rows = db.execute(
        "SELECT cc.sweep_index, cc.user_case, c.resolved, c.status, c.error, r.eta_r, r.eta_r_stderr "
        "FROM campaign_cases cc JOIN cases c USING (case_id) LEFT JOIN results r USING (case_id) "
        "WHERE cc.campaign_id = ? ORDER BY cc.position", (campaign_id,)).fetchall()
    groups = {}
    for sweep_index, user, resolved, status, error, eta, err in rows:
        user, resolved = json.loads(user), json.loads(resolved)
        rungs = sweeps[sweep_index]["model"]
        # The rung whose model, merged into the base's as the sweep applies it, is the user's model.
        rung = next((r for r in rungs if expanded_model(base_model, r, sweeps[sweep_index]) == user["model"]), None)
        key = (resolved["particles"]["kind"], float(resolved["flow"]["shear_rate"]), float(resolved["particles"]["phi"]))
        order = rungs.index(rung) if rung in rungs else len(rungs)
        groups.setdefault(key, []).append((order, rung_name(rung) if rung else "?", status, error, eta, err))
    for key in sorted(groups, key=lambda k: (k[0], -k[1], k[2])):
        kind, rate, phi = key
        entries = sorted(groups[key])
        # The first rung is where the ladder starts (the published model, or the first one that runs),
        # the last where it ends (the corrected preset).
        published = next((e for e in entries if e[0] == 0), None)
        corrected = next((e for e in entries if e[0] == len(sweeps[0]["model"]) - 1), None)
        gap = (corrected[4] - published[4]) if published and corrected and published[4] and corrected[4] else None
        print(f"\n**{kind}s, shear rate {rate:g}, phi {phi:g}**\n")
        print("| rung | eta_r | minus the first rung | share of the gap |")
        print("|---|---|---|---|")
        for _, name, status, error, eta, err in entries:
            if eta is None:
                reason = (error or status).splitlines()[0][:90]
                print(f"| {name} | {status}: {reason} | | |")
                continue
            diff = eta - published[4] if published and published[4] else None
            share = f"{100 * diff / gap:.0f} %" if diff is not None and gap else ""
            text = f"{eta:.3f} ± {err:.2g}" if err else f"{eta:.3f}"
            print(f"| {name} | {text} | {'' if diff is None else f'{diff:+.3f}'} | {share} |")


if __name__ == "__main__":
    main()
