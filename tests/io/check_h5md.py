"""Checks a froth H5MD trajectory against the values the C++ test wrote (tests/io/test_h5md.cpp).

usage: check_h5md.py TRAJECTORY.h5md EXPECTED.json
Exits non-zero, listing every failure, when the structure, units, shapes or values are wrong, or when
MDAnalysis (python3-mdanalysis, installed by scripts/setup.sh) cannot be imported or cannot read the
file as it is, without any change to MDAnalysis.
"""
import json
import sys

import h5py
import numpy as np

from checks import check, failures, report


def close(actual, expected, tolerance, message):
    actual = np.asarray(actual, dtype=float)
    expected = np.asarray(expected, dtype=float)
    if actual.shape != expected.shape:
        failures.append(f"{message}: shape {actual.shape} != {expected.shape}")
        return
    error = np.max(np.abs(actual - expected), initial=0.0)
    check(error <= tolerance, f"{message}: max error {error} > {tolerance}")


def as_text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def check_element(group, name, frames, value_shape, dtype, unit, expected):
    """A time-dependent H5MD element: step, time, value; chunked, extensible, compressed."""
    if name not in group:
        failures.append(f"missing element {group.name}/{name}")
        return None
    element = group[name]
    for part in ("step", "time", "value"):
        check(part in element, f"{element.name} has no {part}")
    step, time, value = element["step"], element["time"], element["value"]
    check(step.dtype == np.int64, f"{step.name} is {step.dtype}, not int64")
    check(time.dtype == np.float64, f"{time.name} is {time.dtype}, not float64")
    check(np.array_equal(step[()], [f["step"] for f in expected]), f"{step.name} values")
    check(np.array_equal(time[()], [f["time"] for f in expected]), f"{time.name} values")
    check("unit" not in time.attrs, f"{time.name} has an H5MD unit attribute")
    check(as_text(time.attrs.get("froth_unit", "")) == "time", f"{time.name} froth_unit")
    check(value.shape == (frames,) + value_shape, f"{value.name} shape {value.shape}")
    check(value.dtype == dtype, f"{value.name} is {value.dtype}, not {dtype}")
    check(value.maxshape[0] is None, f"{value.name} is not extensible")
    check(value.chunks is not None, f"{value.name} is not chunked")
    check(value.compression == "gzip" and value.shuffle, f"{value.name} is not shuffled + deflated")
    check("unit" not in value.attrs, f"{value.name} has an H5MD unit attribute, which readers refuse")
    if unit is None:
        check("froth_unit" not in value.attrs, f"{value.name} should have no unit")
    else:
        check(as_text(value.attrs.get("froth_unit", "")) == unit,
              f"{value.name} froth_unit {value.attrs.get('froth_unit')!r} != {unit!r}")
    return value[()]


def check_header(f, expected):
    h5md = f["h5md"]
    check(list(h5md.attrs["version"]) == [1, 1], "h5md version")
    check(as_text(h5md["author"].attrs["name"]) != "", "h5md/author name")
    check(as_text(h5md["creator"].attrs["name"]) == "froth", "h5md/creator name")
    check(as_text(h5md["creator"].attrs["version"]) == expected["creator_version"], "h5md/creator version")
    check(list(h5md["modules/units"].attrs["version"]) == [1, 0], "units module version")
    check(as_text(h5md["modules/units"].attrs.get("system", "")) == "froth case units", "units module system")


def check_particles(f, expected):
    frames, n = len(expected["frames"]), expected["count"]
    all_ = f["particles/all"]
    fr = expected["frames"]
    check(np.array_equal(all_["species"][()], expected["species"]), "species")
    check(np.array_equal(all_["radius"][()], expected["radius"]), "radius")
    check(as_text(all_["radius"].attrs.get("froth_unit", "")) == "length", "radius froth_unit")
    check("unit" not in all_["radius"].attrs, "radius has an H5MD unit attribute")
    lengths = np.array([x["box_lengths"] for x in fr])
    position_tolerance = 4 * np.finfo(np.float32).eps * lengths.max()

    position = check_element(all_, "position", frames, (n, 3), np.float32, "length", fr)
    velocity = check_element(all_, "velocity", frames, (n, 3), np.float32, "length time-1", fr)
    image = check_element(all_, "image", frames, (n, 3), np.int32, None, fr)
    shift = check_element(all_, "lees_edwards_shift", frames, (n,), np.float64, "length", fr)
    close(position, [x["position"] for x in fr], position_tolerance, "position")
    speed = np.abs(np.array([x["velocity"] for x in fr])).max()
    close(velocity, [x["velocity"] for x in fr], 4 * np.finfo(np.float32).eps * speed, "velocity")
    check(np.array_equal(image, [x["image"] for x in fr]), "image")
    check(np.array_equal(shift, [x["lees_edwards_shift"] for x in fr]), "lees_edwards_shift (bit exact)")
    check(np.any(image != 0) and np.any(shift != 0), "the test system should cross boundaries")

    box = all_["box"]
    check(int(np.asarray(box.attrs["dimension"])) == 3, "box dimension")
    check([as_text(b) for b in box.attrs["boundary"]] == ["periodic"] * 3, "box boundary")
    edges = check_element(box, "edges", frames, (3, 3), np.float64, "length", fr)
    expected_edges = [[[x["box_lengths"][0], 0, 0], [x["tilt"], x["box_lengths"][1], 0], [0, 0, x["box_lengths"][2]]]
                      for x in fr]
    check(np.array_equal(edges, expected_edges), "box edges [[Lx,0,0],[tilt,Ly,0],[0,0,Lz]]")

    # The documented unwrapping recipe recovers the continuous trajectory.
    diagonal = np.diagonal(edges, axis1=1, axis2=2)[:, None, :]
    unwrapped = position.astype(float) + image * diagonal
    unwrapped[..., 0] += shift
    close(unwrapped, [x["unwrapped"] for x in fr], position_tolerance + 1e-9 * np.abs(shift).max(), "unwrapped")


def check_observables(f, expected):
    frames, n = len(expected["frames"]), expected["count"]
    fr = expected["frames"]
    obs = f["observables"]
    scalars = {"strain": "1", "eta_r": "1", "lees_edwards_offset": "length", "q6_mean": "1"}
    for name, unit in scalars.items():
        value = check_element(obs, name, frames, (), np.float64, unit, fr)
        check(np.array_equal(value, [x[name] for x in fr]), f"observables/{name} values (bit exact)")
    stress = check_element(obs, "stress", frames, (3, 3), np.float64, "force length-2", fr)
    check(np.array_equal(stress, [x["stress"] for x in fr]), "stress [i][j] = Sigma_ij")
    names = [name for name, _ in fr[0]["eta_r_parts"]]
    parts = check_element(obs, "eta_r_parts", frames, (len(names),), np.float64, "1", fr)
    check([as_text(x) for x in obs["eta_r_parts"].attrs["names"]] == names, "eta_r_parts names (in order)")
    check(np.array_equal(parts, [[value for _, value in x["eta_r_parts"]] for x in fr]), "eta_r_parts values")
    particle_stress = check_element(obs, "particle_stress", frames, (n, 3, 3), np.float32, "force length-2", fr)
    close(particle_stress, [x["particle_stress"] for x in fr], 1e-5 * 30, "particle_stress [i][j]")
    q6 = check_element(obs, "q6", frames, (n,), np.float32, "1", fr)
    close(q6, [x["q6"] for x in fr], 1e-6, "q6")


def check_every_quantity_has_a_unit(f):
    def visit(name, item):
        if not isinstance(item, h5py.Dataset):
            return
        check("unit" not in item.attrs, f"{name} has an H5MD unit attribute")
        if name.endswith("/value") and not name.endswith("image/value"):
            check("froth_unit" in item.attrs, f"{name} has no froth_unit")
    f.visititems(visit)


def check_with_mdanalysis(path, expected):
    """Reads the file with stock MDAnalysis, both ways a user would, and compares every frame.

    froth's units are the case's own, which MDAnalysis cannot convert, so both calls say
    convert_units=False; Universe also needs n_atoms, because MDAnalysis 2.4's minimal topology
    otherwise passes convert_units on to a function that does not take it.
    """
    try:
        import MDAnalysis
        from MDAnalysis.coordinates.H5MD import H5MDReader
    except ImportError as error:
        failures.append(f"MDAnalysis is not importable ({error}): run scripts/setup.sh (python3-mdanalysis)")
        return
    fr = expected["frames"]
    reader = H5MDReader(path, convert_units=False)
    compare_with_mdanalysis(reader, fr, expected["count"], "H5MDReader")
    reader.close()
    universe = MDAnalysis.Universe(path, n_atoms=expected["count"], convert_units=False)
    check(universe.trajectory.format == "H5MD", f"Universe read {path} as {universe.trajectory.format}")
    compare_with_mdanalysis(universe.trajectory, fr, expected["count"], "Universe")
    check(universe.trajectory.units == {"time": None, "length": None, "velocity": None, "force": None},
          f"MDAnalysis found units {universe.trajectory.units}: froth writes none it could convert")
    print(f"MDAnalysis {MDAnalysis.__version__} read the trajectory")


def compare_with_mdanalysis(trajectory, fr, count, how):
    check(trajectory.n_frames == len(fr), f"{how}: frames {trajectory.n_frames}")
    check(trajectory.n_atoms == count, f"{how}: atoms {trajectory.n_atoms}")
    for index, ts in enumerate(trajectory):
        close(ts.positions, fr[index]["position"], 1e-5 * max(fr[index]["box_lengths"]), f"{how} frame {index}")
        close(ts.velocities, fr[index]["velocity"], 1e-5 * 10, f"{how} velocities {index}")
        close(ts.dimensions[:3], np.hypot(fr[index]["box_lengths"], [0, fr[index]["tilt"], 0]), 1e-4,
              f"{how} box lengths {index}")
        check(ts.data["step"] == fr[index]["step"], f"{how} step {index}")
        close(ts.data["strain"], fr[index]["strain"], 1e-12, f"{how} observables/strain {index}")


def main():
    path, expected_path = sys.argv[1], sys.argv[2]
    with open(expected_path) as stream:
        expected = json.load(stream)
    with h5py.File(path, "r") as f:
        check_header(f, expected)
        check_particles(f, expected)
        check_observables(f, expected)
        check_every_quantity_has_a_unit(f)
    check_with_mdanalysis(path, expected)
    report("check_h5md")


if __name__ == "__main__":
    main()
