"""Reading a campaign's results; shared by the analysis scripts (not a script itself).

`froth_table` asks `froth table --format json` for the per-point numbers the engine's own code computes
(replica means, fits, the steady-window drift test), so no script re-implements them; `replica_mean`
averages one field over a point's replicas as the study tables print it.
"""
import json
import math
import os
import subprocess
import sys

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_FROTH = os.path.join(REPO, "build", "froth")


def froth_table(script, froth, db, campaign, conditions=(), weighting="none"):
    """The parsed `froth table CAMPAIGN --format json` (one --where per condition), or exits saying why."""
    command = [froth, "table", campaign, "--db", db, "--format", "json", "--weighting", weighting]
    for condition in conditions:
        command += ["--where", condition]
    try:
        done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    except OSError as error:
        sys.exit(f"{script}: cannot run {froth}: {error.strerror} (build it, or pass --froth)")
    if done.returncode != 0:
        sys.exit(f"{script}: {' '.join(command)} failed: {done.stderr.strip()}")
    return json.loads(done.stdout)


def replica_mean(cases, field):
    """(mean, standard error) of FIELD over the done cases; one replica: its own block error for eta_r."""
    values = [c[field] for c in cases if c["status"] == "done" and c[field] is not None]
    if not values:
        return None, None
    if len(values) > 1:
        return float(np.mean(values)), float(np.std(values, ddof=1) / math.sqrt(len(values)))
    return values[0], (cases[0]["stderr"] if field == "eta_r" else None)


def drift_text(relative_change):
    """' drifting N %' as the tables print it: one decimal below 10 %."""
    percent = 100 * relative_change
    return f" drifting {percent:+.1f} %" if abs(percent) < 9.95 else f" drifting {percent:+.0f} %"
