#!/usr/bin/python3
"""Independent reference implementation of froth's model, written from /work/shared/physics.md
sections 2-7 and 9 only (never from the engine's C++), with numpy and a dense solve.

For a few fixed small configurations (tests/reference/configurations below) it writes, into
tests/reference/data/first_step.json:
  * `solve`:    the first step of the inertialess integrators, (R_iso + R_lub) X' = F_direct + F_drive
                solved densely: X' (U', W'), the bulk stress split into eta_r_parts, and the
                per-particle stress tensors;
  * `explicit`: forces and torques on every particle at imposed disturbance velocities and spins
                (what the `inertial` integrator evaluates), with the stress at those velocities.
tests/physics/test_frozen_references.cpp compares froth with these numbers.

Regenerate (only when the model itself changes, together with froth::model_version):
    /usr/bin/python3 tests/reference/froth_reference.py
It is deterministic (fixed seeds, numpy only) and writes the file atomically.
"""
import json
import math
import os
import sys

import numpy as np

GAMMA_E = np.euler_gamma  # physics.md 1 gives 0.5772156649; full precision here
HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "data", "first_step.json")


# ---- geometry (physics.md 1, 2) -------------------------------------------------------------------

def lees_edwards_offset(strain, lengths):
    """x shift of the image across +y: gdot t L_y, taken mod L_x."""
    return math.fmod(strain * lengths[1], lengths[0]) % lengths[0]


def minimum_image(d, lengths, offset):
    """Pair vector x2 - x1 with the Lees-Edwards image: crossing +y shifts x by +offset."""
    d = np.array(d, dtype=float)
    ny = round(d[1] / lengths[1])
    d[0] -= ny * offset
    d[1] -= ny * lengths[1]
    d[0] -= round(d[0] / lengths[0]) * lengths[0]
    d[2] -= round(d[2] / lengths[2]) * lengths[2]
    return d


def wrap(p, lengths, offset):
    """Brings a position into [0, L) in every direction; a y crossing moves x by the offset."""
    p = np.array(p, dtype=float)
    while p[1] < 0:
        p[1] += lengths[1]
        p[0] += offset
    while p[1] >= lengths[1]:
        p[1] -= lengths[1]
        p[0] -= offset
    p[0] %= lengths[0]
    p[2] %= lengths[2]
    return p


def cross_matrix(v):
    """[v]x with [v]x w = v x w."""
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]], dtype=float)


# ---- model (physics.md 4, 5, 6) -------------------------------------------------------------------

class Model:
    def __init__(self, case, count, volume):
        p, m, f = case["particles"], case["model"], case["flow"]
        self.kind = p["kind"]
        self.a = p["radius"]
        self.mu = f["viscosity"]
        self.gdot = f["shear_rate"]
        self.dof = 6 if self.kind == "sphere" else 3
        self.lubrication = m["lubrication"] if self.kind == "sphere" else m["bubble_squeeze"]
        self.far_field = m["far_field"]
        self.h_min = m["h_min"]
        self.h_cut = m["h_cut"]
        self.gap_floor = m["gap_floor"]
        self.lj = m.get("lj")
        self.elastic = m.get("elastic")
        self.repulsion = m.get("repulsion")
        self.phi = count * (4.0 / 3.0) * math.pi * self.a ** 3 / volume
        self.E_inf = np.zeros((3, 3))
        self.E_inf[0, 1] = self.E_inf[1, 0] = self.gdot / 2

    # far field (section 5)
    def far(self):
        a, mu, phi = self.a, self.mu, self.phi
        drag_phi = 1 + 2.725 * phi - 6.583 * phi ** 2
        spin_phi = 1 + 0.749 * phi - 2.469 * phi ** 2
        stresslet_phi = 1 + 3.64 * phi - 6.95 * phi ** 2
        if self.far_field == "rigid":
            return (6 * math.pi * mu * a * drag_phi, 8 * math.pi * mu * a ** 3 * spin_phi,
                    20.0 / 3.0 * math.pi * mu * a ** 3 * stresslet_phi)
        if self.far_field == "bubble":
            return 4 * math.pi * mu * a * drag_phi, 0.0, 8.0 / 3.0 * math.pi * mu * a ** 3 * stresslet_phi
        assert self.far_field == "none"
        return 0.0, 0.0, 0.0

    def dilute_drag(self):
        return {"rigid": 6, "bubble": 4, "none": 0}[self.far_field] * math.pi * self.mu * self.a

    # pair lubrication (section 4): (a_sq, a_sh, a_pu, a_tw, lever) or None beyond the cutoff
    def gap(self, r):
        h = r - 2 * self.a
        if self.gap_floor == "always":
            return max(h, self.h_min)
        assert self.gap_floor == "overlap"
        return h if h > 0 else self.h_min

    def coefficients(self, r):
        if r - 2 * self.a > self.h_cut:
            return None
        a, mu = self.a, self.mu
        xi = self.gap(r) / a
        L = math.log(1 / xi)
        if self.kind == "sphere":
            a_sq_full = 6 * math.pi * mu * a * (1 / (4 * xi) + 9.0 / 40.0 * L + 3.0 / 112.0 * xi * L)
            if self.lubrication == "full":
                return (a_sq_full, math.pi * mu * a * L,
                        8 * math.pi * mu * a ** 3 * (3.0 / 40.0 * L + 63.0 / 1000.0 * xi * L), 0.0, r / 2)
            if self.lubrication == "lammps":
                return (6 * math.pi * mu * a * (1 / (4 * xi) + 9.0 / 40.0 * L), math.pi * mu * a * L,
                        8 * math.pi * mu * a ** 3 * (3.0 / 160.0 * L), 0.0, a)
            assert self.lubrication == "published"
            return (a_sq_full, math.pi * mu * a * L * (r / 2) ** 2,
                    8 * math.pi * mu * a ** 3 * (3.0 / 160.0 * L + 63.0 / 4000.0 * xi * L), 0.0, a)
        if self.lubrication == "exact":
            c0 = 2 * (GAMMA_E + math.log(2)) - self.dilute_drag() / (2 * math.pi * mu * a)
            return math.pi * mu * a * (L + c0), 0.0, 0.0, 0.0, r / 2
        assert self.lubrication == "published"
        return math.pi * mu * a * (2 * L + 4 * (GAMMA_E + math.log(2))), 0.0, 0.0, 0.0, a

    def rayleigh_terms(self, n, coefficients):
        """[(c_k, B_k, d_k)]: q_k = B_k X'_pair + d_k, X'_pair = (U'1, W'1, U'2, W'2) (or (U'1, U'2))."""
        a_sq, a_sh, a_pu, a_tw, lever = coefficients
        N = np.outer(n, n)
        P = np.eye(3) - N
        E = self.E_inf
        Z = np.zeros((3, 3))
        terms = []
        if self.dof == 3:
            terms.append((a_sq, np.hstack([n, -n])[None, :], np.array([-2 * lever * n @ E @ n])))
            return terms
        nx = cross_matrix(n)   # (W x n) = -n x W = -[n]x W
        z = np.zeros(3)
        terms.append((a_sq, np.hstack([n, z, -n, z])[None, :], np.array([-2 * lever * n @ E @ n])))
        terms.append((a_sh, np.hstack([P, -lever * nx, -P, -lever * nx]), -2 * lever * P @ E @ n))
        terms.append((a_pu, np.hstack([Z, P, Z, -P]), np.zeros(3)))
        terms.append((a_tw, np.hstack([z, n, z, -n])[None, :], np.zeros(1)))
        return terms

    def pair_resistance(self, n, coefficients):
        """Hessian R (2 dof x 2 dof) and drive (value of -grad D at X' = 0)."""
        R = np.zeros((2 * self.dof, 2 * self.dof))
        drive = np.zeros(2 * self.dof)
        for c, B, d in self.rayleigh_terms(n, coefficients):
            R += c * B.T @ B
            drive -= c * B.T @ d
        return R, drive

    # direct forces (section 6): magnitude along n, > 0 repulsive; by law name
    def direct(self, r):
        out = {}
        a = self.a
        if self.lj and self.lj.get("epsilon", 0) > 0 and r < self.lj["cutoff"]:
            eps, s = self.lj["epsilon"], self.lj["sigma"]
            out["lj"] = 4 * eps / r * (9 * (s / r) ** 9 - 6 * (s / r) ** 6)
        if self.elastic and self.elastic.get("E", 0) > 0:
            e = self.elastic
            onset = 2 * a + self.h_min if e["onset"] == "film" else 2 * a
            if r < onset:
                delta = min((2 * a + self.h_min - r) / 2, e["delta_max"])
                force = e["E"] * delta * math.sqrt(a * (2 * self.h_min + delta))
                out["elastic"] = force if e["sign"] == "repulsive" else -force
        if self.repulsion and self.repulsion.get("strength", 0) > 0:
            h = r - 2 * a
            if h < self.repulsion["range"]:
                out["repulsion"] = self.repulsion["strength"] * math.exp(-self.repulsion["kappa"] * h)
        return out


# ---- one evaluation (physics.md 3, 7) -------------------------------------------------------------

def pairs_of(positions, lengths, offset):
    count = len(positions)
    for i in range(count):
        for j in range(i + 1, count):
            r = minimum_image(positions[j] - positions[i], lengths, offset)
            yield i, j, r


def evaluate(case, positions, strain, imposed=None):
    """The first evaluation of a step: solve (imposed None) or forces at imposed X' (flat, dof N)."""
    lengths = np.array(case["particles"]["box_lengths"], dtype=float)
    volume = float(np.prod(lengths))
    count = len(positions)
    model = Model(case, count, volume)
    dof = model.dof
    offset = lees_edwards_offset(strain, lengths)
    R0, RT0, RS0 = model.far()
    matrix = np.zeros((dof * count, dof * count))
    load = np.zeros(dof * count)
    lubricated, direct_pairs = [], []
    for i, j, r in pairs_of(positions, lengths, offset):
        distance = float(np.linalg.norm(r))
        n = r / distance
        laws = model.direct(distance)
        if laws:
            total = sum(laws.values())
            load[dof * i:dof * i + 3] += -total * n
            load[dof * j:dof * j + 3] += total * n
            direct_pairs.append((i, j, r, n, laws))
        coefficients = model.coefficients(distance)
        if coefficients is None:
            continue
        R, drive = model.pair_resistance(n, coefficients)
        index = np.r_[dof * i:dof * i + dof, dof * j:dof * j + dof]
        matrix[np.ix_(index, index)] += R
        load[index] += drive
        lubricated.append((i, j, r, index, R, drive))
    for i in range(count):
        matrix[dof * i:dof * i + 3, dof * i:dof * i + 3] += R0 * np.eye(3)
        if dof == 6:
            matrix[dof * i + 3:dof * i + 6, dof * i + 3:dof * i + 6] += RT0 * np.eye(3)
    if imposed is None:
        X = np.linalg.solve(matrix, load)
    else:
        X = np.array(imposed, dtype=float)

    # stress: (1/V) sum_pairs r (x) f_12 (f_12 on 1) + (1/V) sum_i RS0 E_inf
    parts = {"stresslet": count * RS0 * model.E_inf / volume, "lubrication": np.zeros((3, 3))}
    per_particle = [RS0 * model.E_inf.copy() for _ in range(count)]
    for i, j, r, index, R, drive in lubricated:
        f1 = (drive - R @ X[index])[:3]
        virial = np.outer(r, f1)
        parts["lubrication"] += virial / volume
        per_particle[i] += virial / 2
        per_particle[j] += virial / 2
    for i, j, r, n, laws in direct_pairs:
        for name, magnitude in laws.items():
            virial = np.outer(r, -magnitude * n)
            parts.setdefault(name, np.zeros((3, 3)))
            parts[name] += virial / volume
            per_particle[i] += virial / 2
            per_particle[j] += virial / 2
    particle_volume = (4.0 / 3.0) * math.pi * model.a ** 3
    per_particle = [s / particle_volume for s in per_particle]
    scale = model.mu * model.gdot
    eta_parts = {name: float(s[0, 1] / scale) for name, s in parts.items()}
    eta_parts["solvent"] = 1.0
    result = {
        "eta_r": float(sum(eta_parts.values())),
        "eta_r_parts": eta_parts,
        "stress_parts": {name: s.tolist() for name, s in parts.items()},
        "particle_stress": [s.tolist() for s in per_particle],
        "lubricated_pairs": len(lubricated),
        "direct_pairs": len(direct_pairs),
    }
    if imposed is None:
        result["velocities"] = [X[dof * i:dof * i + 3].tolist() for i in range(count)]
        if dof == 6:
            result["spins"] = [X[dof * i + 3:dof * i + 6].tolist() for i in range(count)]
        residual = np.linalg.norm(matrix @ X - load) / np.linalg.norm(load)
        result["dense_solve_relative_residual"] = float(residual)
        result["condition_number"] = float(np.linalg.cond(matrix))
    else:
        generalised = load - matrix @ X   # every force and torque at the imposed X'
        result["forces"] = [generalised[dof * i:dof * i + 3].tolist() for i in range(count)]
        if dof == 6:
            result["torques"] = [generalised[dof * i + 3:dof * i + 6].tolist() for i in range(count)]
    return result


# ---- configurations --------------------------------------------------------------------------------

def build_positions(rng, a, lengths, strain, gaps, boundary_pairs, background):
    """Pairs at prescribed surface gaps (some straddling the Lees-Edwards boundary y = 0 and the x
    and z faces), plus well separated background particles. Positions are wrapped into the box."""
    offset = lees_edwards_offset(strain, lengths)
    placed = []   # unwrapped centres, checked for clashes by minimum image

    def clashes(p, limit):
        return any(np.linalg.norm(minimum_image(p - q, lengths, offset)) < limit for q in placed)

    for k, gap in enumerate(gaps):
        for _ in range(10000):
            n = rng.normal(size=3)
            n /= np.linalg.norm(n)
            half = (2 * a + gap) / 2 * n
            centre = rng.uniform(0, 1, 3) * lengths
            if k < boundary_pairs:
                # straddle y = 0 so the pair is an image pair across the shifted boundary
                centre[1] = 0.0
                n[1] = abs(n[1]) + 0.5
                n /= np.linalg.norm(n)
                half = (2 * a + gap) / 2 * n
            p1, p2 = centre - half, centre + half
            if not clashes(p1, 2.9 * a) and not clashes(p2, 2.9 * a):
                placed.extend([p1, p2])
                break
        else:
            raise RuntimeError("could not place pair %d" % k)
    for _ in range(background):
        for _ in range(10000):
            p = rng.uniform(0, 1, 3) * lengths
            if not clashes(p, 2.3 * a):
                placed.append(p)
                break
    return [wrap(p, lengths, offset) for p in placed]


def configurations():
    """Each: a case (every key explicit, no preset defaults relied on), the box strain at the start
    (nonzero: the Lees-Edwards image is shifted), positions, and imposed X' for `explicit`."""
    out = []

    def add(name, case, strain, gaps, boundary_pairs, background, seed):
        rng = np.random.default_rng(seed)
        a = case["particles"]["radius"]
        lengths = np.array(case["particles"]["box"], dtype=float)
        positions = build_positions(rng, a, lengths, strain, gaps, boundary_pairs, background)
        dof = 6 if case["particles"]["kind"] == "sphere" else 3
        gdot = case["flow"]["shear_rate"]
        # imposed disturbance velocities of order gdot a, spins of order gdot
        imposed = rng.normal(size=(len(positions), dof)) * gdot
        imposed[:, :3] *= a
        case["particles"]["positions"] = [p.tolist() for p in positions]
        out.append({"name": name, "case": case, "initial_strain": strain, "imposed": imposed.ravel().tolist()})

    def sphere_case(a, mu, gdot, lengths, lubrication, gap_floor, h_min, h_cut, lj=None, elastic=None,
                    repulsion=None, far_field="rigid"):
        return {"scene": "shear",
                "particles": {"kind": "sphere", "radius": a, "box": lengths},
                "model": {"preset": "corrected", "lubrication": lubrication, "far_field": far_field,
                          "h_min": h_min, "h_cut": h_cut, "gap_floor": gap_floor,
                          "lj": lj, "elastic": elastic, "repulsion": repulsion},
                "flow": {"viscosity": mu, "shear_rate": gdot},
                "run": {"integrator": "euler", "dt": 1e-3, "strain": 0.01, "max_overlap_distance": 0.0},
                "solver": {"tolerance": 1e-14, "max_iterations": 20000}}

    def bubble_case(a, mu, gdot, lengths, squeeze, far_field, gap_floor, h_min, h_cut, lj=None, elastic=None,
                    repulsion=None):
        c = sphere_case(a, mu, gdot, lengths, None, gap_floor, h_min, h_cut, lj, elastic, repulsion, far_field)
        c["particles"]["kind"] = "bubble"
        del c["model"]["lubrication"]
        c["model"]["bubble_squeeze"] = squeeze
        return c

    # gaps in units of a (negative: overlap), the first `boundary_pairs` across y = 0
    sphere_gaps = [0.004, 0.03, -0.02, 0.2, 0.45, 0.08, 0.012]
    a = 0.7
    L = [4.6 * 2 * a, 4.1 * 2 * a, 3.7 * 2 * a]
    add("sphere_full_all_forces",
        sphere_case(a, 1.3, 0.8, L, "full", "always", 0.01 * a, 0.5 * a,
                    lj={"epsilon": 0.05, "sigma": 1.7 * a, "cutoff": 2.6 * a},
                    elastic={"E": 80.0, "delta_max": 0.05 * a, "onset": "film", "sign": "repulsive"},
                    repulsion={"strength": 40.0, "kappa": 60.0 / a, "range": 0.1 * a}),
        0.37, [g * a for g in sphere_gaps], 3, 6, 11)
    add("sphere_lammps_repulsion",
        sphere_case(0.5, 1.0, 1.0, [4.3, 3.9, 4.1], "lammps", "always", 0.005, 0.25,
                    repulsion={"strength": 50.0, "kappa": 100.0, "range": 0.06}),
        1.9, [g * 0.5 for g in sphere_gaps], 3, 6, 12)
    add("sphere_published_overlap_floor",
        sphere_case(0.6, 0.7, 1.6, [4.4 * 1.2, 4.0 * 1.2, 3.8 * 1.2], "published", "overlap", 0.02 * 0.6,
                    0.6 * 0.6),
        2.6, [g * 0.6 for g in sphere_gaps], 3, 5, 13)
    bubble_gaps = [0.006, -0.03, 0.02, -0.12, 0.3, 0.9, 0.05, 0.004]
    a = 0.45
    add("bubble_exact_bubble_far_field",
        bubble_case(a, 1.7, 0.6, [5.0 * 2 * a, 4.4 * 2 * a, 4.0 * 2 * a], "exact", "bubble", "always",
                    0.01 * a, 1.2 * a,
                    lj={"epsilon": 0.03, "sigma": 1.8 * a, "cutoff": 2.8 * a},
                    elastic={"E": 150.0, "delta_max": 0.05 * a, "onset": "film", "sign": "repulsive"}),
        0.81, [g * a for g in bubble_gaps], 3, 6, 21)
    add("bubble_exact_rigid_far_field",
        bubble_case(0.5, 0.9, 1.3, [4.7, 4.2, 3.9], "exact", "rigid", "always", 0.008, 0.3,
                    repulsion={"strength": 20.0, "kappa": 80.0, "range": 0.08}),
        3.3, [g * 0.5 for g in bubble_gaps], 3, 6, 22)
    add("bubble_published_overlap_floor",
        bubble_case(0.55, 1.2, 0.9, [4.8 * 1.1, 4.3 * 1.1, 4.1 * 1.1], "published", "rigid", "overlap",
                    0.01 * 0.55, 0.5 * 0.55,
                    lj={"epsilon": 0.008, "sigma": 1.8 * 0.55, "cutoff": 2.7 * 0.55},
                    elastic={"E": 100.0, "delta_max": 0.05 * 0.55, "onset": "overlap", "sign": "published"}),
        1.45, [g * 0.55 for g in bubble_gaps], 3, 6, 23)
    return out


def main():
    if len(sys.argv) > 1:
        raise SystemExit(__doc__)
    entries = []
    for entry in configurations():
        case = entry["case"]
        positions = [np.array(p) for p in case["particles"]["positions"]]
        case["particles"]["box_lengths"] = case["particles"]["box"]
        solve = evaluate(case, positions, entry["initial_strain"])
        explicit = evaluate(case, positions, entry["initial_strain"], entry["imposed"])
        del case["particles"]["box_lengths"]
        entries.append({**entry, "solve": solve, "explicit": explicit})
        print("%-34s N = %2d  lubricated pairs %2d  direct pairs %2d  eta_r %.12g  cond %.3g" %
              (entry["name"], len(positions), solve["lubricated_pairs"], solve["direct_pairs"], solve["eta_r"],
               solve["condition_number"]), file=sys.stderr)
    document = {"generator": "tests/reference/froth_reference.py (numpy %s)" % np.__version__,
                "spec": "/work/shared/physics.md sections 2-7, 9", "configurations": entries}
    temporary = DATA + ".tmp"
    with open(temporary, "w") as f:
        json.dump(document, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(temporary, DATA)


if __name__ == "__main__":
    main()
