"""Shared plumbing of the LAMMPS cross-check and the speed benchmark.

One configuration (froth config), the matching froth case and LAMMPS input, running both with one
thread, and the same steady-state block averaging froth applies (physics.md 7, 12).
Needs /usr/bin/python3 (h5py, numpy).
"""
import json
import math
import os
import re
import shutil
import subprocess
import time

import h5py
import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_FROTH = os.path.join(REPO, "build-bench", "froth")

RADIUS = 0.5
VISCOSITY = 1.0
SHEAR_RATE = 1.0
H_MIN = 0.005           # gap floor; LAMMPS cutinner = 2a + h_min
H_CUT = 0.25            # outer lubrication cutoff as a gap; LAMMPS cutoff = 2a + h_cut
REPULSION = {"strength": 50.0, "kappa": 100.0, "range": 0.06}  # yukawa/colloid A=50 kappa=100 cut 1.06
SAMPLE_EVERY = 10


def lammps_binary():
    for name in ("lmp", "lmp_serial", "lmp_stable", "lammps"):
        path = shutil.which(name)
        if path:
            return path
    raise SystemExit("no LAMMPS binary on PATH: run bench/lammps/install.sh")


def single_thread_env(threads=1):
    env = dict(os.environ)
    env["OMP_NUM_THREADS"] = str(threads)
    return env


# ---- configuration -------------------------------------------------------------------------------

def make_configuration(froth, phi, count, seed, path):
    if not os.path.exists(path):
        subprocess.run([froth, "config", "--phi", str(phi), "--count", str(count), "--seed", str(seed),
                        "--out", path], check=True, stdout=subprocess.DEVNULL, env=single_thread_env())
    with h5py.File(path, "r") as f:
        positions = np.array(f["positions"][:], dtype=float)
        box = np.array(f.attrs["box_lengths"], dtype=float)
        radius = float(f.attrs["radius"][0])
    return positions, box, radius


# ---- froth ---------------------------------------------------------------------------------------

def froth_case(config_path, dt, strain, integrator, blocks, density=1.0, tolerance=1e-4):
    steady_from = 0.2 * strain
    return {
        "scene": "shear",
        "seed": 1,
        "particles": {"kind": "sphere", "radius": RADIUS, "from": os.path.abspath(config_path)},
        "model": {"lubrication": "lammps", "far_field": "rigid", "h_min": H_MIN, "h_cut": H_CUT,
                  "repulsion": dict(REPULSION)},
        "flow": {"shear_rate": SHEAR_RATE, "viscosity": VISCOSITY},
        "run": {"dt": dt, "strain": strain, "integrator": integrator, "sample_every": SAMPLE_EVERY,
                "steady_from": steady_from, "block_strain": (strain - steady_from) / blocks,
                "density": density},
        "solver": {"tolerance": tolerance},
    }


def same_file_content(path, text):
    return os.path.exists(path) and open(path).read() == text


def run_froth(froth, case, work_dir, measure_memory=False, reuse=True, threads=1):
    """Runs one case (one thread unless told); a finished run of the identical case in work_dir is reused."""
    os.makedirs(work_dir, exist_ok=True)
    case_path = os.path.join(work_dir, "case.json")
    out_dir = os.path.join(work_dir, "out")
    text = json.dumps(case, indent=1)
    saved = os.path.join(work_dir, "run.json")
    if reuse and same_file_content(case_path, text):
        # A run without run.json (older script) lacks the memory measurement.
        for previous in (saved,) if measure_memory else (saved, os.path.join(out_dir, "result.json")):
            if os.path.exists(previous):
                with open(previous) as f:
                    return json.load(f)
    with open(case_path, "w") as f:
        f.write(text)
    command = [froth, "run", case_path, "--out", out_dir, "--threads", str(threads), "--quiet"]
    if measure_memory:
        command = ["/usr/bin/time", "-v"] + command
    start = time.time()
    done = subprocess.run(command, env=single_thread_env(threads), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True)
    elapsed = time.time() - start
    if done.returncode != 0:
        raise RuntimeError("froth run failed in %s:\n%s" % (work_dir, done.stderr[-3000:]))
    with open(os.path.join(out_dir, "result.json")) as f:
        result = json.load(f)
    result["process_seconds"] = elapsed
    if measure_memory:
        match = re.search(r"Maximum resident set size \(kbytes\): (\d+)", done.stderr)
        result["max_rss_kb"] = int(match.group(1)) if match else None
    result.pop("series", None)
    with open(saved, "w") as f:
        json.dump(result, f, indent=1)
    return result


def froth_overlap_text(result):
    o = result.get("overlaps", {})
    return "%d pairs max, min r %.4f d" % (o.get("max_overlapping_pairs", 0),
                                          o.get("min_centre_distance_diameters") or float("nan"))


# ---- LAMMPS --------------------------------------------------------------------------------------

def write_lammps_data(path, positions, box, radius, density=1.0):
    lines = ["LAMMPS data file written by bench/benchlib.py (froth cross-check)", "",
             "%d atoms" % len(positions), "1 atom types", "",
             "0.0 %.17g xlo xhi" % box[0], "0.0 %.17g ylo yhi" % box[1], "0.0 %.17g zlo zhi" % box[2],
             "0.0 0.0 0.0 xy xz yz", "", "Atoms # sphere", ""]
    wrapped = np.mod(positions, box)
    for i, (x, y, z) in enumerate(wrapped):
        lines.append("%d 1 %.17g %.17g %.17g %.17g %.17g" % (i + 1, 2 * radius, density, x, y, z))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def lammps_input(style, dt, steps, box, dump_every):
    """style: lubricateU (inertialess, two CG solves a step) or lubricate (explicit, nve/sphere)."""
    d = 2 * RADIUS
    cutinner = d + H_MIN
    cutoff = d + H_CUT
    yukawa = "yukawa/colloid %.17g %.17g" % (REPULSION["kappa"], d + REPULSION["range"])
    if style == "lubricateU":
        # lubricateU must come last: it solves for the velocities that balance every other force.
        pair = "%s lubricateU %g 1 %.17g %.17g %g 1 1" % (yukawa, VISCOSITY, cutinner, cutoff, SHEAR_RATE)
        integrate = "fix integrate all nve/noforce"
        # nve/noforce moves step 1 with the velocities read in: without the imposed flow every particle
        # misses one step of affine motion while the box tilts, shifting each image pair across y by
        # gdot L_y dt in x for the whole run (found by lammps/trajectory_divergence.py).
        velocities = "velocity all ramp vx 0.0 %.17g y 0.0 %.17g sum no units box" % (SHEAR_RATE * box[1], box[1])
    elif style == "lubricate":
        pair = "%s lubricate %g 1 1 %.17g %.17g 1 1" % (yukawa, VISCOSITY, cutinner, cutoff)
        integrate = "fix integrate all nve/sphere"
        # Start on the imposed flow (the start-up is discarded anyway).
        velocities = "velocity all ramp vx 0.0 %.17g y 0.0 %.17g sum no units box" % (SHEAR_RATE * box[1], box[1])
    else:
        raise ValueError(style)
    return "\n".join([
        "units lj",
        "atom_style sphere",
        "dimension 3",
        "boundary p p p",
        # newton on makes pair lubricate's global pressure wrong (physics.md 12).
        "newton off",
        "comm_modify vel yes",
        "read_data data.lmp",
        "neighbor 0.3 bin",
        "neigh_modify delay 0 every 1 check yes",
        "pair_style hybrid/overlay " + pair,
        "pair_coeff * * yukawa/colloid %.17g %.17g" % (REPULSION["strength"], d + REPULSION["range"]),
        "pair_coeff * * " + style,
        velocities,
        integrate,
        "fix shear all deform 1 xy erate %g remap v flip yes" % SHEAR_RATE,
        "compute p all pressure NULL virial",
        "fix stress all ave/time %d 1 %d c_p[4] file stress.txt" % (SAMPLE_EVERY, SAMPLE_EVERY),
        "dump frames all custom %d dump.txt id x y z" % dump_every,
        "dump_modify frames sort id",
        "thermo %d" % max(SAMPLE_EVERY, steps // 20),
        "thermo_style custom step c_p[4]",
        "timestep %.17g" % dt,
        "run %d" % steps,
        "",
    ])


def run_lammps(style, positions, box, radius, dt, strain, blocks, work_dir, density=1.0, reuse=True):
    """Runs LAMMPS with one thread; a finished run of the identical input in work_dir is reused."""
    os.makedirs(work_dir, exist_ok=True)
    steps = int(round(strain / (SHEAR_RATE * dt)))
    dump_every = max(SAMPLE_EVERY, (steps // 50) // SAMPLE_EVERY * SAMPLE_EVERY)
    script = lammps_input(style, dt, steps, box, dump_every)
    log_path = os.path.join(work_dir, "log.lammps")
    finished = os.path.exists(log_path) and "Loop time of" in open(log_path).read()
    elapsed = None
    if not (reuse and finished and same_file_content(os.path.join(work_dir, "in.lmp"), script)):
        write_lammps_data(os.path.join(work_dir, "data.lmp"), positions, box, radius, density)
        with open(os.path.join(work_dir, "in.lmp"), "w") as f:
            f.write(script)
        start = time.time()
        done = subprocess.run([lammps_binary(), "-in", "in.lmp", "-log", "log.lammps", "-screen", "none"],
                              cwd=work_dir, env=single_thread_env(), stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True)
        elapsed = time.time() - start
        log = open(log_path).read()
        if done.returncode != 0 or "ERROR" in log:
            tail = "\n".join(log.splitlines()[-15:])
            raise RuntimeError("LAMMPS %s failed in %s:\n%s\n%s" % (style, work_dir, tail, done.stderr[-2000:]))
    log = open(log_path).read()
    loop = re.search(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps", log)
    wall = float(loop.group(1))
    # The machine is shared: CPU time (wall x LAMMPS's CPU-use share) is the fair cost measure.
    share = re.search(r"([0-9.]+)% CPU use with", log)
    cpu = wall * float(share.group(1)) / 100 if share else None
    samples = read_stress_samples(os.path.join(work_dir, "stress.txt"), dt)
    estimate = steady_state_viscosity(samples, 0.2 * strain, (strain - 0.2 * strain) / blocks, strain)
    estimate.update({"code": "LAMMPS " + style, "steps": steps, "wall_seconds": wall, "cpu_seconds": cpu,
                     "process_seconds": elapsed,
                     "overlaps": count_dump_overlaps(os.path.join(work_dir, "dump.txt"), radius)})
    return estimate


def read_stress_samples(path, dt):
    """(strain, eta_r) pairs; eta_r = 1 - P_xy / (mu gdot) (physics.md 12)."""
    samples = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        step, pxy = line.split()[:2]
        # The virial of step s is computed at the positions of step s, which froth stamps with
        # strain s dt too (the strain at the start of the step that records it).
        strain = int(step) * dt * SHEAR_RATE
        samples.append((strain, 1.0 - float(pxy) / (VISCOSITY * SHEAR_RATE)))
    return samples


def steady_state_viscosity(samples, steady_from, block_strain, end_strain):
    """The same estimate as engine/observables/viscosity.cpp: mean of steady samples, stderr of block means."""
    complete = max(0, int(math.floor((end_strain - steady_from) / block_strain + 1e-9)))
    steady = [(s, v) for s, v in samples if s >= steady_from - 1e-12]
    if not steady:
        return {"eta_r": float("nan"), "eta_r_stderr": None, "blocks": 0, "samples": 0}
    sums = [0.0] * complete
    counts = [0] * complete
    for s, v in steady:
        block = int(math.floor((s - steady_from) / block_strain + 1e-9))
        if block < complete:
            sums[block] += v
            counts[block] += 1
    means = [sums[b] / counts[b] for b in range(complete) if counts[b]]
    stderr = float(np.std(means, ddof=1) / math.sqrt(len(means))) if len(means) >= 2 else None
    return {"eta_r": float(np.mean([v for _, v in steady])), "eta_r_stderr": stderr, "blocks": len(means),
            "samples": len(steady)}


def paired_difference(froth_out_dir, lammps_dir, dt, steady_from, block_strain, end_strain):
    """froth - LAMMPS sample by sample (same steps), block-averaged like eta_r. Both codes follow nearly
    the same trajectory, so this is a far sharper test than comparing the two block errors."""
    with open(os.path.join(froth_out_dir, "result.json")) as f:
        froth = {int(round(s / (dt * SHEAR_RATE))): v for s, v in json.load(f)["series"]}
    lammps = {int(round(s / (dt * SHEAR_RATE))): v
              for s, v in read_stress_samples(os.path.join(lammps_dir, "stress.txt"), dt)}
    diffs = [(k * dt * SHEAR_RATE, froth[k] - lammps[k]) for k in sorted(lammps) if k in froth and froth[k] is not None]
    return steady_state_viscosity(diffs, steady_from, block_strain, end_strain)


def read_dump_frames(path):
    with open(path) as f:
        lines = f.read().splitlines()
    i = 0
    while i < len(lines):
        assert lines[i].startswith("ITEM: TIMESTEP")
        step = int(lines[i + 1])
        count = int(lines[i + 3])
        bounds = [list(map(float, lines[i + 5 + k].split())) for k in range(3)]
        xy = bounds[0][2] if len(bounds[0]) > 2 else 0.0
        # Triclinic dumps give bounding-box bounds: undo the tilt to get xlo/xhi.
        xlo = bounds[0][0] - min(0.0, xy)
        xhi = bounds[0][1] - max(0.0, xy)
        lengths = np.array([xhi - xlo, bounds[1][1] - bounds[1][0], bounds[2][1] - bounds[2][0]])
        atoms = np.array([list(map(float, l.split()[1:4])) for l in lines[i + 9:i + 9 + count]])
        yield step, atoms, lengths, xy
        i += 9 + count


def count_dump_overlaps(path, radius):
    """Pairs with r < 2a per dumped frame (triclinic minimum image): max count and min centre distance."""
    max_pairs, min_distance, frames, frames_with = 0, float("inf"), 0, 0
    for _, x, lengths, xy in read_dump_frames(path):
        frames += 1
        pairs = 0
        for i in range(len(x) - 1):
            d = x[i + 1:] - x[i]
            shift_y = np.round(d[:, 1] / lengths[1])
            d[:, 0] -= shift_y * xy
            d[:, 1] -= shift_y * lengths[1]
            d[:, 2] -= np.round(d[:, 2] / lengths[2]) * lengths[2]
            d[:, 0] -= np.round(d[:, 0] / lengths[0]) * lengths[0]
            r = np.sqrt((d * d).sum(axis=1))
            pairs += int((r < 2 * radius).sum())
            min_distance = min(min_distance, float(r.min()))
        max_pairs = max(max_pairs, pairs)
        frames_with += pairs > 0
    return {"max_overlapping_pairs": max_pairs, "min_centre_distance_diameters": min_distance / (2 * radius),
            "frames": frames, "fraction_of_frames_with_overlap": frames_with / frames if frames else 0.0}


def lammps_overlap_text(estimate):
    o = estimate["overlaps"]
    return "%d pairs max, min r %.4f d" % (o["max_overlapping_pairs"], o["min_centre_distance_diameters"])


# ---- reporting -----------------------------------------------------------------------------------

def cost_seconds(run):
    """CPU seconds of the stepping loop when known (fair under a shared machine), else wall seconds."""
    return run["cpu_seconds"] if run.get("cpu_seconds") else run["wall_seconds"]


def eta_text(eta, stderr):
    return "%.4f +- %s" % (eta, "%.4f" % stderr if stderr is not None else "n/a")


def agreement(a, b):
    """(difference, combined stderr, within?) of two estimates."""
    diff = a["eta_r"] - b["eta_r"]
    if a.get("eta_r_stderr") is None or b.get("eta_r_stderr") is None:
        return diff, None, None
    combined = math.hypot(a["eta_r_stderr"], b["eta_r_stderr"])
    return diff, combined, abs(diff) <= 2 * combined
