"""Finding and reading a froth run's files; shared by the analysis scripts (not a script itself).

A run folder holds result.json and, when the case wrote one, trajectory.h5md (H5MD, layout in
engine/io/h5md.hpp); runs made before the .h5md name have trajectory.h5, which is read the same way.
"""
import json
import pathlib
import sys

TRAJECTORY = "trajectory.h5md"
LEGACY_TRAJECTORY = "trajectory.h5"


def trajectory_path(location):
    """DIR/trajectory.h5md (or DIR/trajectory.h5 of an older run), or the file LOCATION itself."""
    path = pathlib.Path(location)
    if not path.is_dir():
        return path
    if not (path / TRAJECTORY).exists() and (path / LEGACY_TRAJECTORY).exists():
        return path / LEGACY_TRAJECTORY
    return path / TRAJECTORY


def fail(script, message):
    sys.exit(f"{script}: {message}")


def read_result(script, location):
    """result.json of a run folder, or exits naming what is missing."""
    path = pathlib.Path(location)
    if path.is_dir():
        path = path / "result.json"
    try:
        with open(path) as stream:
            return json.load(stream)
    except OSError as error:
        fail(script, f"cannot read {path}: {error.strerror} (a run folder of `froth run` holds result.json)")
    except json.JSONDecodeError as error:
        fail(script, f"{path} is not JSON: {error}")


def save(figure, out):
    """Saves in the format of OUT's extension (png, pdf, svg) and says where."""
    figure.savefig(out, dpi=150 if str(out).lower().endswith(".png") else None, bbox_inches="tight")
    print(f"wrote {out}")
