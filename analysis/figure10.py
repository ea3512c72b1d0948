#!/usr/bin/env python3
"""Figure 10 of the paper from a froth database: eta_r vs phi per curve, error bars, fitted quadratic.

    /usr/bin/python3 analysis/figure10.py --db froth.db --campaign figure10-quick --out fig10.png

Reads the campaign's stored curves (tables curves, curve_points, fits: what `froth sweep` and
`froth table` store). A campaign without stored curves falls back to its finished results,
grouped by every resolved key except the fit abscissa (particles.phi by default), and fits
eta_r = 1 + c1 x + c2 x^2 through (0, 1) here, unweighted.
"""
import argparse
import json
import sqlite3
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def campaign_row(db, name):
    row = db.execute("SELECT campaign_id, fit_x FROM campaigns WHERE name = ?", (name,)).fetchone()
    if row is None:
        names = [r[0] for r in db.execute("SELECT name FROM campaigns ORDER BY name")]
        sys.exit(f"figure10.py: no campaign '{name}' in the database (it has: {', '.join(names) or 'none'})")
    return row


def stored_curves(db, campaign_id):
    """[(label, x, eta_r, stderr, (c1, c2, rms) or None)] from curves/curve_points/fits."""
    curves = []
    for index, label in db.execute(
            "SELECT curve_index, label FROM curves WHERE campaign_id = ? ORDER BY curve_index", (campaign_id,)):
        points = db.execute(
            "SELECT x, eta_r, eta_r_stderr FROM curve_points WHERE campaign_id = ? AND curve_index = ? "
            "AND eta_r IS NOT NULL ORDER BY x", (campaign_id, index)).fetchall()
        fit = db.execute("SELECT c1, c2, rms_residual FROM fits WHERE campaign_id = ? AND curve_index = ?",
                         (campaign_id, index)).fetchone()
        if fit is not None and (fit[0] is None or fit[1] is None):
            fit = None
        curves.append((label, *point_columns(points), fit))
    return curves


def point_columns(points):
    x = np.array([p[0] for p in points], dtype=float)
    y = np.array([p[1] for p in points], dtype=float)
    e = np.array([np.nan if p[2] is None else p[2] for p in points], dtype=float)
    return x, y, e


def lookup(tree, dotted):
    for key in dotted.split("."):
        tree = tree[key]
    return tree


def flatten(tree, prefix=""):
    if not isinstance(tree, dict):
        return {prefix: json.dumps(tree, sort_keys=True)}
    flat = {}
    for key, value in tree.items():
        flat.update(flatten(value, f"{prefix}.{key}" if prefix else key))
    return flat


def quadratic_through_one(x, y):
    """Least squares of y - 1 = c1 x + c2 x^2; None with fewer than two points."""
    if len(x) < 2:
        return None
    design = np.column_stack([x, x * x])
    (c1, c2), *_ = np.linalg.lstsq(design, y - 1, rcond=None)
    rms = float(np.sqrt(np.mean((1 + c1 * x + c2 * x * x - y) ** 2)))
    return float(c1), float(c2), rms


def curves_from_results(db, campaign_id, fit_x):
    """Groups finished cases by every key of the user's case that varies, except fit_x and the seed.

    The user's case, not the resolved one: resolved keys computed from phi (box_lengths) vary too.
    """
    rows = db.execute(
        "SELECT cc.user_case, c.resolved, r.eta_r, r.eta_r_stderr FROM campaign_cases cc JOIN cases c USING (case_id) "
        "JOIN results r USING (case_id) WHERE cc.campaign_id = ? AND r.eta_r IS NOT NULL", (campaign_id,)).fetchall()
    cases = [(flatten(json.loads(user)), float(lookup(json.loads(resolved), fit_x)), eta, err)
             for user, resolved, eta, err in rows]
    if not cases:
        return []
    ignored = {fit_x, "seed"}
    keys = sorted({k for flat, *_ in cases for k in flat} - ignored)
    varying = [k for k in keys if len({flat.get(k) for flat, *_ in cases}) > 1]
    groups = {}
    for flat, x, eta, err in cases:
        label = " ".join(f"{k.split('.')[-1]}={flat.get(k, '-')}".replace('"', "") for k in varying) or "all"
        groups.setdefault(label, []).append((x, eta, err))
    curves = []
    for label, points in sorted(groups.items()):
        # Replicas at one x: their mean, with the standard error over replicas when there are several.
        by_x = {}
        for x, eta, err in points:
            by_x.setdefault(x, []).append((eta, err))
        averaged = []
        for x in sorted(by_x):
            etas = np.array([e for e, _ in by_x[x]])
            if len(etas) > 1:
                err = float(np.std(etas, ddof=1) / np.sqrt(len(etas)))
            else:
                err = by_x[x][0][1]
            averaged.append((x, float(etas.mean()), err))
        x, y, e = point_columns(averaged)
        curves.append((label, x, y, e, quadratic_through_one(x, y)))
    return curves


def plot(curves, title, out):
    figure, axes = plt.subplots(figsize=(6.4, 4.8))
    for number, (label, x, y, e, fit) in enumerate(curves):
        colour = f"C{number % 10}"
        yerr = None if np.all(np.isnan(e)) else np.nan_to_num(e)
        if fit is not None:
            c1, c2, rms = fit
            label = f"{label}: 1 + {c1:.3g} phi + {c2:.3g} phi^2 (rms {rms:.2g})"
            grid = np.linspace(0, max(x.max(), 1e-9) * 1.05, 200)
            axes.plot(grid, 1 + c1 * grid + c2 * grid ** 2, "-", color=colour, linewidth=1)
        axes.errorbar(x, y, yerr=yerr, fmt="o", color=colour, capsize=3, label=label)
    axes.set_xlabel("phi (gas or solid volume fraction)")
    axes.set_ylabel("eta_r (relative viscosity)")
    axes.set_xlim(left=0)
    axes.set_title(title)
    axes.grid(alpha=0.3)
    axes.legend(fontsize=7, loc="upper left")
    figure.tight_layout()
    figure.savefig(out, dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--db", required=True, help="froth SQLite database")
    parser.add_argument("--campaign", required=True, help="campaign name (froth status lists them)")
    parser.add_argument("--out", default="fig10.png", help="output image (PNG, PDF, SVG by extension)")
    args = parser.parse_args()
    try:
        db = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)
        campaign_id, fit_x = campaign_row(db, args.campaign)
    except sqlite3.Error as error:
        sys.exit(f"figure10.py: cannot read '{args.db}': {error}")
    curves = [c for c in stored_curves(db, campaign_id) if len(c[1]) > 0]
    source = "stored curves"
    if not curves:
        curves = curves_from_results(db, campaign_id, fit_x or "particles.phi")
        source = "results (no stored curves)"
    if not curves:
        sys.exit(f"figure10.py: campaign '{args.campaign}' has no finished results yet")
    plot(curves, f"{args.campaign}: eta_r vs phi", args.out)
    print(f"wrote {args.out}: {len(curves)} curves from {source}")


if __name__ == "__main__":
    main()
