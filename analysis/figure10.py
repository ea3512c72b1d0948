#!/usr/bin/env python3
"""Figure 10 of the paper from a froth database: eta_r vs phi, error bars, fitted quadratics.

    /usr/bin/python3 analysis/figure10.py --db froth.db --campaign figure10-study --out fig10.png

Reads the campaign's stored curves (tables curves, curve_points, fits: what `froth sweep` stores).
Curves are split into one row of panels per preset and shear rate (the curve keys model.preset and
flow.shear_rate, where the campaign varies them), and each row has the paper's two panels:
  a: the bubble curves, one per Lennard-Jones pair;
  b: one bubble curve (--bubble-lj, the paper's chosen (0.008, 0.9)) against hard spheres.
Einstein 1 + 2.5 phi and Taylor 1 + phi are drawn as thin references. Points whose replicas all
failed are absent; the fit lines are the stored fits (the campaign's fit.weighting, default none:
ordinary least squares through (0, 1), as the paper). A campaign whose curves carry no particle kind
(or any other curve keys) gets a single panel with every curve.

A campaign without stored curves falls back to its finished results, grouped by every user key that
varies except phi and the seed, fitted here by ordinary least squares through (0, 1).
"""
import argparse
import json
import sqlite3
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FACET_KEYS = ("model.preset", "flow.shear_rate")
PANEL_KEYS = ("particles.kind", "model.lj.epsilon", "model.lj.sigma")


class Curve:
    def __init__(self, label, keys, x, y, e, fit):
        self.label, self.keys, self.x, self.y, self.e, self.fit = label, keys, x, y, e, fit

    def kind(self):
        return self.keys.get("particles.kind")

    def lj(self):
        eps, sigma = self.keys.get("model.lj.epsilon"), self.keys.get("model.lj.sigma")
        return None if not isinstance(eps, (int, float)) else (eps, sigma)


def campaign_row(db, name):
    row = db.execute("SELECT campaign_id, fit_x FROM campaigns WHERE name = ?", (name,)).fetchone()
    if row is None:
        names = [r[0] for r in db.execute("SELECT name FROM campaigns ORDER BY name")]
        sys.exit(f"figure10.py: no campaign '{name}' in the database (it has: {', '.join(names) or 'none'})")
    return row


def point_columns(points):
    x = np.array([p[0] for p in points], dtype=float)
    y = np.array([p[1] for p in points], dtype=float)
    e = np.array([np.nan if p[2] is None else p[2] for p in points], dtype=float)
    return x, y, e


def stored_curves(db, campaign_id):
    curves = []
    for index, label, keys in db.execute(
            "SELECT curve_index, label, group_keys FROM curves WHERE campaign_id = ? ORDER BY curve_index",
            (campaign_id,)):
        points = db.execute(
            "SELECT x, eta_r, eta_r_stderr FROM curve_points WHERE campaign_id = ? AND curve_index = ? "
            "AND eta_r IS NOT NULL ORDER BY x", (campaign_id, index)).fetchall()
        fit = db.execute("SELECT c1, c2, rms_residual, weighted FROM fits WHERE campaign_id = ? AND curve_index = ?",
                         (campaign_id, index)).fetchone()
        if fit is not None and (fit[0] is None or fit[1] is None):
            fit = None
        if points:
            curves.append(Curve(label, json.loads(keys or "{}"), *point_columns(points), fit))
    return curves


def flatten(tree, prefix=""):
    if not isinstance(tree, dict):
        return {prefix: json.dumps(tree, sort_keys=True)}
    flat = {}
    for key, value in tree.items():
        flat.update(flatten(value, f"{prefix}.{key}" if prefix else key))
    return flat


def lookup(tree, dotted):
    for key in dotted.split("."):
        tree = tree[key]
    return tree


def quadratic_through_one(x, y):
    """Ordinary least squares of y - 1 = c1 x + c2 x^2; None with fewer than two points."""
    if len(x) < 2:
        return None
    (c1, c2), *_ = np.linalg.lstsq(np.column_stack([x, x * x]), y - 1, rcond=None)
    rms = float(np.sqrt(np.mean((1 + c1 * x + c2 * x * x - y) ** 2)))
    return float(c1), float(c2), rms, 0


def curves_from_results(db, campaign_id, fit_x):
    rows = db.execute(
        "SELECT cc.user_case, c.resolved, r.eta_r FROM campaign_cases cc JOIN cases c USING (case_id) "
        "JOIN results r USING (case_id) WHERE cc.campaign_id = ? AND r.eta_r IS NOT NULL", (campaign_id,)).fetchall()
    cases = [(flatten(json.loads(user)), float(lookup(json.loads(resolved), fit_x)), eta) for user, resolved, eta in rows]
    keys = sorted({k for flat, *_ in cases for k in flat} - {fit_x, "seed"})
    varying = [k for k in keys if len({flat.get(k) for flat, *_ in cases}) > 1]
    groups, keys_of = {}, {}
    for flat, x, eta in cases:
        label = " ".join(f"{k.split('.')[-1]}={flat.get(k, '-')}".replace('"', "") for k in varying) or "all"
        groups.setdefault(label, {}).setdefault(x, []).append(eta)
        # The curve keys the panels are split by (kind, preset, shear rate, LJ pair), as stored curves carry.
        keys_of[label] = {k: json.loads(v) for k, v in flat.items() if k in varying or k in PANEL_KEYS}
    curves = []
    for label, by_x in sorted(groups.items()):
        points = []
        for x in sorted(by_x):
            etas = np.array(by_x[x])
            points.append((x, float(etas.mean()), float(np.std(etas, ddof=1) / np.sqrt(len(etas))) if len(etas) > 1 else None))
        x, y, e = point_columns(points)
        curves.append(Curve(label, keys_of[label], x, y, e, quadratic_through_one(x, y)))
    return curves


def facets(curves):
    """{(preset, shear_rate) or (): [curves]} in a stable order."""
    groups = {}
    for curve in curves:
        key = tuple((k, curve.keys[k]) for k in FACET_KEYS if k in curve.keys)
        groups.setdefault(key, []).append(curve)
    return dict(sorted(groups.items(), key=lambda item: json.dumps(item[0])))


def short_label(curve, facet_key):
    """The curve's label without the facet's own words (preset and shear rate name the row)."""
    words = curve.label.split()
    drop = {str(v) for _, v in facet_key} | {f"shear_rate={v:g}" for k, v in facet_key if k == "flow.shear_rate"}
    # The time step follows the shear rate (gdot dt fixed), so it names the row too.
    prefixes = ("preset=", "shear_rate=", "dt=")
    return " ".join(w for w in words if w not in drop and not w.startswith(prefixes)) or curve.label


def draw_curve(axes, curve, colour, label):
    yerr = None if np.all(np.isnan(curve.e)) else np.nan_to_num(curve.e)
    if curve.fit is not None:
        c1, c2, rms = curve.fit[:3]
        label = f"{label}: 1 + {c1:.3g} phi + {c2:.3g} phi^2 (rms {rms:.2g})"
        grid = np.linspace(0, max(curve.x.max(), 1e-9) * 1.05, 200)
        axes.plot(grid, 1 + c1 * grid + c2 * grid ** 2, "-", color=colour, linewidth=1)
    axes.errorbar(curve.x, curve.y, yerr=yerr, fmt="o", color=colour, capsize=3, markersize=4, label=label)


def draw_panel(axes, curves, facet_key, title):
    top = max([c.x.max() for c in curves] + [0.5])
    grid = np.linspace(0, top * 1.05, 50)
    axes.plot(grid, 1 + 2.5 * grid, ":", color="0.4", linewidth=0.8, label="Einstein 1 + 2.5 phi")
    axes.plot(grid, 1 + grid, "--", color="0.6", linewidth=0.8, label="Taylor 1 + phi")
    for number, curve in enumerate(curves):
        draw_curve(axes, curve, "black" if curve.kind() == "sphere" else f"C{number % 10}", short_label(curve, facet_key))
    axes.set_xlabel("phi (gas or solid volume fraction)")
    axes.set_ylabel("eta_r (relative viscosity)")
    axes.set_xlim(left=0)
    axes.set_title(title, fontsize=9)
    axes.grid(alpha=0.3)
    axes.legend(fontsize=6, loc="upper left")


def panels_of(curves, bubble_lj):
    """The paper's panels (a: bubbles per LJ pair; b: one bubble curve and the spheres), or one panel."""
    bubbles = [c for c in curves if c.kind() == "bubble"]
    spheres = [c for c in curves if c.kind() == "sphere"]
    if not bubbles and not spheres:
        return [("", curves)]
    chosen = [c for c in bubbles if c.lj() and np.allclose(c.lj(), bubble_lj)]
    panels = []
    if bubbles:
        panels.append(("a: bubbles, per LJ (epsilon, sigma)", bubbles))
    if spheres or chosen:
        panels.append((f"b: bubbles LJ {bubble_lj} vs hard spheres", chosen + spheres))
    return panels


def facet_title(facet_key):
    return ", ".join(f"{k.split('.')[-1]} {v}" for k, v in facet_key) or "all curves"


def plot(curves, campaign, bubble_lj, out):
    rows = [(key, panels_of(members, bubble_lj)) for key, members in facets(curves).items()]
    columns = max(len(panels) for _, panels in rows)
    figure, axes = plt.subplots(len(rows), columns, figsize=(6.4 * columns, 4.6 * len(rows)), squeeze=False)
    for r, (key, panels) in enumerate(rows):
        for c in range(columns):
            if c >= len(panels):
                axes[r][c].axis("off")
                continue
            title, members = panels[c]
            draw_panel(axes[r][c], members, key, f"{campaign}: {facet_title(key)}" + (f"\n{title}" if title else ""))
    figure.tight_layout()
    figure.savefig(out, dpi=110)
    return len(rows), columns


def parse_lj(text):
    try:
        epsilon, sigma = (float(v) for v in text.split(","))
        return epsilon, sigma
    except ValueError:
        raise argparse.ArgumentTypeError(f"--bubble-lj takes EPSILON,SIGMA (e.g. 0.008,0.9), got '{text}'")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--db", required=True, help="froth SQLite database")
    parser.add_argument("--campaign", required=True, help="campaign name (froth status lists them)")
    parser.add_argument("--out", default="fig10.png", help="output image (PNG, PDF, SVG by extension)")
    parser.add_argument("--bubble-lj", type=parse_lj, default=(0.008, 0.9),
                        help="the LJ pair of the bubble curve set against the spheres in panel b (default 0.008,0.9)")
    args = parser.parse_args()
    try:
        db = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)
        campaign_id, fit_x = campaign_row(db, args.campaign)
        curves = stored_curves(db, campaign_id)
        source = "stored curves"
        if not curves:
            curves = curves_from_results(db, campaign_id, fit_x or "particles.phi")
            source = "results (no stored curves)"
    except sqlite3.Error as error:
        sys.exit(f"figure10.py: cannot read '{args.db}': {error}")
    if not curves:
        sys.exit(f"figure10.py: campaign '{args.campaign}' has no finished results yet")
    rows, columns = plot(curves, args.campaign, args.bubble_lj, args.out)
    print(f"wrote {args.out}: {len(curves)} curves from {source} in {rows} x {columns} panels")


if __name__ == "__main__":
    main()
