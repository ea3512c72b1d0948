#!/usr/bin/python3
"""Exact Stokes resistance of two spheres of radii a1 <= a2 moving along their line of centres,
for shear-free bubbles (inviscid, spherical, non-deforming) and for rigid no-slip spheres, in
bispherical coordinates (Stimson and Jeffery 1926; the method of Haber, Hetsroni and Solan 1973 at
viscosity ratio 0, and of Brenner 1961 / Maude 1961 for rigid spheres). Derivation and validation:
docs/polydispersity-laws.md, section "Bubbles: the squeeze of two unequal shear-free spheres".

Writes tests/reference/data/two_bubble_unequal_squeeze.csv: for beta = a2/a1 = 1, 2, 5 and
h/a1 = 1 down to 1e-4 (4 points per decade) the 2x2 axisymmetric resistance matrix and the relative
squeeze resistance R_rel = f / V_rel (equal and opposite forces +-f, relative approach speed V_rel),
for bubbles and for rigid spheres, with the near-contact two-term form of the bubble R_rel.

    /usr/bin/python3 tests/reference/unequal_bubbles.py    # 80-95 s of CPU (2.5-4 min wall, shared cores)

It checks itself before writing (and exits 1 if a check fails): truncation and precision
convergence, the bubble closed form against the general four-coefficient solve, beta = 1 against
tests/interactions/data/two-sphere-squeeze-exact.csv (both columns, as printed there), the isolated
drags, and the rigid near-contact terms of Jeffrey and Onishi (1984).

Conventions. Sphere 1 (radius a1) is centred on +z, sphere 2 (a2) on -z. U_i and F_i are the z
components of the velocity of sphere i and of the hydrodynamic force on it, F_i = -sum_j R_ij U_j
(mu = 1 in the code; every R scales with mu). R_12 = R_21 < 0 (moving one sphere drags the other
along). With forces +-f pushing the spheres together, U = R^-1 (-f, f), V_rel = U_2 - U_1 and

    R_rel = f / V_rel = (R_11 R_22 - R_12^2) / (R_11 + R_22 + 2 R_12).
"""
import math
import os
import sys
import time

import mpmath as mp

HERE = os.path.dirname(os.path.abspath(__file__))
CSV = os.path.join(HERE, "data", "two_bubble_unequal_squeeze.csv")
EQUAL_TABLE = os.path.join(HERE, "..", "interactions", "data", "two-sphere-squeeze-exact.csv")

BETAS = (1, 2, 5)
GAPS = tuple(10 ** (-k / 4) for k in range(17))  # h/a1 = 1 ... 1e-4, four per decade
DPS = 32  # working digits; main() checks that 48 digits change nothing at the printed precision


# ---- geometry ------------------------------------------------------------------------------------

def geometry(a1, a2, h):
    """Bispherical parameters: focal half-distance c, sphere 1 at xi = alpha, sphere 2 at xi = -beta.
    The centre distance d = a1 + a2 + h = sqrt(c^2 + a1^2) + sqrt(c^2 + a2^2)."""
    a1, a2, h = mp.mpf(a1), mp.mpf(a2), mp.mpf(h)
    d = a1 + a2 + h
    c = mp.sqrt((d - a1 - a2) * (d + a1 + a2) * (d - a1 + a2) * (d + a1 - a2)) / (2 * d)
    return c, mp.asinh(c / a1), mp.asinh(c / a2)


# ---- shear-free bubbles: the closed form -----------------------------------------------------------

def sinh_series(x, step, tol):
    """sum_{j >= 0} 1 / sinh(x + j step), summed until a term is below tol times the sum."""
    total, j = mp.mpf(0), 0
    while True:
        term = 1 / mp.sinh(x + j * step)
        total += term
        if term < tol * total:
            return total
        j += 1


def bubble_matrix(a1, a2, h, tol=mp.mpf("1e-24")):
    """R_ij of two shear-free spheres (mu = 1). The Stimson-Jeffery coefficients of every order n
    decouple for a shear-free sphere (see the docs) and the n sum telescopes to
        R_11 = 4 pi c sum_{j>=0} 1/sinh(alpha + j S), R_22 = 4 pi c sum_{j>=0} 1/sinh(beta + j S),
        R_12 = -4 pi c sum_{j>=1} 1/sinh(j S),      S = alpha + beta:
    4 pi times the capacitance coefficients of the two spheres."""
    c, alpha, beta = geometry(a1, a2, h)
    s = alpha + beta
    r11 = 4 * mp.pi * c * sinh_series(alpha, s, tol)
    r22 = 4 * mp.pi * c * sinh_series(beta, s, tol)
    r12 = -4 * mp.pi * c * sinh_series(s, s, tol)
    return ((r11, r12), (r12, r22))


# ---- the general Stimson-Jeffery solve (rigid spheres; bubbles as a cross-check) -------------------

def boundary_expansion(n, x, order):
    """order-th xi derivative of g_n(xi), the coefficient of C_{n+1}^{-1/2}(mu) in
    (1 - mu^2) (cosh xi - mu)^{-1/2} = sum_n g_n(xi) C_{n+1}^{-1/2}(mu):
        g_n = n (n+1)/sqrt(2) [exp(-p|xi|)/p - exp(-q|xi|)/q],  p = n - 1/2, q = n + 3/2."""
    p, q = n - mp.mpf(1) / 2, n + mp.mpf(3) / 2
    sign = 1 if (x >= 0 or order % 2 == 0) else -1
    ax = abs(x)
    return sign * n * (n + 1) / mp.sqrt(2) * (
        (-p) ** order * mp.exp(-p * ax) / p - (-q) ** order * mp.exp(-q * ax) / q)


def order_n_forces(n, c, alpha, beta, second):
    """Forces (F_1, F_2) of order n for sphere 1 moving alone (U_1 = 1) and for sphere 2 alone.
    psi = (cosh xi - mu)^{-3/2} sum_n U_n(xi) C_{n+1}^{-1/2}(mu), with U_n written in exponentials
    that are at most 1 on [-beta, alpha] (a well-conditioned basis):
        U_n = A e^{p(xi - alpha)} + B e^{-p(xi + beta)} + C e^{q(xi - alpha)} + D e^{-q(xi + beta)}.
    On a sphere xi_s moving with U: U_n = -(c^2 U/2) g_n and, rigid, U_n' = -(c^2 U/2) g_n';
    shear-free, U_n'' = -(c^2 U/2) g_n''. F_1 = (2 sqrt2 pi / c) sum_n (a_n + b_n + c_n + d_n) in
    the cosh/sinh coefficients, i.e. (4 sqrt2 pi / c) (A e^{-p alpha} + C e^{-q alpha})."""
    p, q = n - mp.mpf(1) / 2, n + mp.mpf(3) / 2
    s = alpha + beta
    ep, eq = mp.exp(-p * s), mp.exp(-q * s)
    k = 2 if second else 1
    rows = mp.matrix([
        [1, ep, 1, eq],
        [p ** k, (-p) ** k * ep, q ** k, (-q) ** k * eq],
        [ep, 1, eq, 1],
        [p ** k * ep, (-p) ** k, q ** k * eq, (-q) ** k],
    ])
    inverse = mp.inverse(rows)
    prefactor = 4 * mp.sqrt(2) * mp.pi / c
    out = []
    for moving, x in ((0, alpha), (1, -beta)):
        rhs = mp.matrix(4, 1)
        rhs[2 * moving] = -c ** 2 / 2 * boundary_expansion(n, x, 0)
        rhs[2 * moving + 1] = -c ** 2 / 2 * boundary_expansion(n, x, k)
        a, b, cc, d = inverse * rhs
        out.append((prefactor * (a * mp.exp(-p * alpha) + cc * mp.exp(-q * alpha)),
                    prefactor * (b * mp.exp(-p * beta) + d * mp.exp(-q * beta))))
    return out


def stimson_jeffery_matrix(a1, a2, h, surface, tol=mp.mpf("1e-20")):
    """R_ij (mu = 1) for surface 'rigid' or 'bubble', summing orders n until three successive
    orders each change every entry by less than tol relative. Returns (R, number of orders)."""
    c, alpha, beta = geometry(a1, a2, h)
    r = [[mp.mpf(0), mp.mpf(0)], [mp.mpf(0), mp.mpf(0)]]
    n, quiet = 1, 0
    while quiet < 3:
        forces = order_n_forces(n, c, alpha, beta, surface == "bubble")
        small = True
        for j in range(2):
            for i in range(2):
                r[i][j] -= forces[j][i]
                small = small and abs(forces[j][i]) < tol * abs(r[i][i])
        quiet = quiet + 1 if small else 0
        n += 1
    return ((r[0][0], r[0][1]), (r[1][0], r[1][1])), n - 1


def squeeze(r):
    """R_rel = f / V_rel for forces +-f pushing the spheres together."""
    (r11, r12), (r21, r22) = r
    return (r11 * r22 - r12 * r21) / (r11 + r22 + r12 + r21)


# ---- the near-contact asymptote ------------------------------------------------------------------

def bubble_constant(beta):
    """C(beta) of R_rel = 2 pi mu a* [ln(a*/h) + C(beta)] + O(h ln h), a* = a1 a2/(a1 + a2):
    C = 2 gamma_E + ln 2 - 2 u1 u2/(u1 + u2), u_i = digamma(l_i) + gamma_E, l1 = beta/(1 + beta),
    l2 = 1/(1 + beta). C(1) = 2 gamma_E + 3 ln 2."""
    beta = mp.mpf(beta)
    u1 = mp.digamma(beta / (1 + beta)) + mp.euler
    u2 = mp.digamma(1 / (1 + beta)) + mp.euler
    return 2 * mp.euler + mp.log(2) - 2 * u1 * u2 / (u1 + u2)


def bubble_next_term(beta):
    """(k1, k2) of the next term: R_rel/(2 pi mu a*) = ln(a*/h) + C + (h/a*) [k1 ln(a*/h) + k2]
    + O((h/a*)^2 ln). From the exact series expanded to O(h) (docs)."""
    beta = mp.mpf(beta)
    l1, l2 = beta / (1 + beta), 1 / (1 + beta)
    u1, u2 = mp.digamma(l1) + mp.euler, mp.digamma(l2) + mp.euler
    s3 = l1 ** 3 + l2 ** 3
    dl1 = l1 * l2 * (l2 - l1) / 3  # d(alpha/S)/d(h/a*) at contact
    du1, du2 = mp.psi(1, l1) * dl1, -mp.psi(1, l2) * dl1
    dt = -(u2 ** 2 * du1 + u1 ** 2 * du2) / (u1 + u2) ** 2
    k1 = s3 / 3
    k2 = (s3 * bubble_constant(beta) / 3 + s3 / 6 + 2 * dt
          + 4 * (mp.mpf(1) / 72 - l1 * l2 / 12 + l1 * l2 * u1 * u2 / (6 * (u1 + u2) ** 2)))
    return k1, k2


def bubble_two_term(a1, a2, h):
    a_star = mp.mpf(a1) * a2 / (a1 + a2)
    return 2 * mp.pi * a_star * (mp.log(a_star / h) + bubble_constant(mp.mpf(a2) / a1))


# ---- the table -----------------------------------------------------------------------------------

COLUMNS = ("beta", "h_over_a1",
           "bubble_R_rel", "bubble_R11", "bubble_R12", "bubble_R22",
           "rigid_R_rel", "rigid_R11", "rigid_R12", "rigid_R22",
           "bubble_two_term")

HEADER = """\
# Exact (bispherical, Stimson-Jeffery series) axisymmetric resistance of two spheres of radii a1 <= a2
# translating along their line of centres; beta = a2/a1; h = surface gap; mu = viscosity.
# Written by tests/reference/unequal_bubbles.py (docs/polydispersity-laws.md); checked by
# tests/reference/check_unequal_bubbles.py. Every resistance column is divided by pi mu a1.
# bubble = shear-free inviscid spherical bubbles; rigid = no-slip spheres.
# R11, R12, R22: F_i = -sum_j R_ij U_j, with U_i, F_i the velocity of sphere i and the hydrodynamic
#   force on it along the same axis (sphere 1 = the smaller one). R12 = R21 < 0.
# R_rel = f / V_rel: equal and opposite forces +-f along the line of centres, V_rel = relative approach
#   speed; R_rel = (R11 R22 - R12^2)/(R11 + R22 + 2 R12). Isolated drags included (large h: R_rel ->
#   R0_1 R0_2/(R0_1 + R0_2), R0_i = 4 pi mu a_i bubbles, 6 pi mu a_i rigid).
# bubble_two_term = 2 (a*/a1) [ln(a*/h) + C(beta)], a* = a1 a2/(a1+a2),
#   C = 2 gamma_E + ln 2 - 2 u1 u2/(u1+u2), u1 = digamma(beta/(1+beta)) + gamma_E,
#   u2 = digamma(1/(1+beta)) + gamma_E (the near-contact form of bubble_R_rel/(pi mu a1)).
# At beta = 1: bubble_R_rel = 3 lambda_bubble, rigid_R_rel = 3 lambda_rigid of two-sphere-squeeze-exact.csv.
# h_over_a1 = 10^(-k/4) exactly as printed (the double nearest); resistances to 13 significant digits,
#   truncation and working precision converged to better than 1e-13 relative.
"""


class Pair:
    """Both resistance matrices of one (beta, h/a1), a1 = 1, mu = 1."""

    def __init__(self, beta, gap):
        self.beta, self.gap = beta, gap
        self.bubble = bubble_matrix(1, beta, gap)
        self.rigid, self.orders = stimson_jeffery_matrix(1, beta, gap, "rigid")

    def row(self):
        values = [squeeze(self.bubble), self.bubble[0][0], self.bubble[0][1], self.bubble[1][1],
                  squeeze(self.rigid), self.rigid[0][0], self.rigid[0][1], self.rigid[1][1],
                  bubble_two_term(1, self.beta, self.gap)]
        return ",".join([str(self.beta), repr(self.gap)] +
                        [mp.nstr(v / mp.pi, 13, min_fixed=-4, max_fixed=6) for v in values])


def write_atomically(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


# ---- self-checks -----------------------------------------------------------------------------------

class Checks:
    def __init__(self):
        self.failed = 0

    def close(self, what, got, want, rel):
        err, rel = abs(got - want) / abs(want), float(rel)
        ok = err <= rel
        self.failed += 0 if ok else 1
        print(f"  {'ok  ' if ok else 'FAIL'} {what}: {mp.nstr(got, 14)} vs {mp.nstr(want, 14)}"
              f" (rel {mp.nstr(err, 2)}, limit {rel:g})", flush=True)


def check_equal_spheres(checks):
    """beta = 1 against the shared reference table, to the digits it prints (12 significant)."""
    print("beta = 1 against", EQUAL_TABLE)
    with open(EQUAL_TABLE) as f:
        lines = [line for line in f if not line.startswith("#")][1:]
    for line in lines:
        xi, lam_rigid, lam_bubble = (mp.mpf(v) for v in line.split(",")[:3])
        bubble = squeeze(bubble_matrix(1, 1, xi)) / (3 * mp.pi)
        rigid = squeeze(stimson_jeffery_matrix(1, 1, xi, "rigid")[0]) / (3 * mp.pi)
        checks.close(f"xi {mp.nstr(xi, 3)} bubble lambda", bubble, lam_bubble, 6e-12)
        checks.close(f"xi {mp.nstr(xi, 3)} rigid lambda", rigid, lam_rigid, 6e-12)


def check_convergence(checks, pairs):
    """Closed bubble form against the general solve; truncation and working precision."""
    print("bubble closed form against the general Stimson-Jeffery solve")
    for beta, gap in ((2, GAPS[4]), (5, GAPS[8]), (5, GAPS[16])):
        closed = pairs[beta, gap].bubble
        general, n = stimson_jeffery_matrix(1, beta, gap, "bubble")
        for i, j in ((0, 0), (0, 1), (1, 1)):
            checks.close(f"beta {beta} h {gap:.3g} R{i + 1}{j + 1} ({n} orders)", general[i][j],
                         closed[i][j], 1e-16)
    print("truncation: per-order tolerance 1e-12 against the table's 1e-20, at h = 1e-4 a1")
    for beta in BETAS:
        pair = pairs[beta, GAPS[-1]]
        coarse, n = stimson_jeffery_matrix(1, beta, pair.gap, "rigid", tol=mp.mpf("1e-12"))
        checks.close(f"rigid beta {beta} R_rel, {n} against {pair.orders} orders", squeeze(coarse),
                     squeeze(pair.rigid), 1e-9)
        coarse = bubble_matrix(1, beta, pair.gap, tol=mp.mpf("1e-12"))
        checks.close(f"bubble beta {beta} R_rel, tolerance 1e-12 against 1e-24", squeeze(coarse),
                     squeeze(pair.bubble), 1e-9)
    print(f"working precision: {DPS} against 48 digits, at h = 1e-4 a1")
    for beta in (1, 5):
        pair = pairs[beta, GAPS[-1]]
        with mp.workdps(48):
            rigid, _ = stimson_jeffery_matrix(1, beta, pair.gap, "rigid", tol=mp.mpf("1e-30"))
            bubble = bubble_matrix(1, beta, pair.gap, tol=mp.mpf("1e-40"))
            want = squeeze(rigid), squeeze(bubble)
        checks.close(f"rigid beta {beta} R_rel", squeeze(pair.rigid), want[0], 1e-16)
        checks.close(f"bubble beta {beta} R_rel", squeeze(pair.bubble), want[1], 1e-16)


def check_isolated(checks):
    """Far apart (h = 1e6 a1): each sphere has its isolated drag R0_i (Hadamard-Rybczynski
    4 pi mu a_i, Stokes 6 pi mu a_i), and R12 -> -R0_1 R0_2/(4 pi mu d), the Stokeslet of one
    sphere moving the other (d = centre distance)."""
    print("isolated limit (h = 1e6 a1)")
    gap = mp.mpf(10) ** 6
    for beta in BETAS:
        d = 1 + beta + gap
        for name, r, r0 in (("bubble", bubble_matrix(1, beta, gap), 4 * mp.pi),
                            ("rigid", stimson_jeffery_matrix(1, beta, gap, "rigid")[0], 6 * mp.pi)):
            checks.close(f"beta {beta} {name} R11/R0_1", r[0][0] / r0, 1, 1e-9)
            checks.close(f"beta {beta} {name} R22/R0_2", r[1][1] / (r0 * beta), 1, 1e-9)
            checks.close(f"beta {beta} {name} R12 4 pi d/(-R0_1 R0_2)",
                         r[0][1] * 4 * mp.pi * d / (-r0 * r0 * beta), 1, 1e-9)


def check_jeffrey_onishi(checks, pairs):
    """Rigid near contact: with x = 2h/(a1+a2), g1 = 2 beta^2/(1+beta)^3 and
    g2 = beta (1 + 7 beta + beta^2)/(5 (1+beta)^3), R11/(6 pi a1) - g1/x - g2 ln(1/x) tends to a
    constant (Jeffrey and Onishi's A11^X), and so do the same remainders of -R12/(6 pi a1) and
    R_rel/(6 pi a1). Between the two smallest gaps of the table g2 ln(1/x) changes by 0.58 g2
    (0.16 at beta 2) while the remainder may change only by its O(x ln x) term (< 1e-3)."""
    print("rigid near contact against the leading terms of Jeffrey and Onishi (1984)")
    for beta in (2, 5):
        g1 = mp.mpf(2) * beta ** 2 / (1 + beta) ** 3
        g2 = mp.mpf(beta) * (1 + 7 * beta + beta ** 2) / (5 * (1 + beta) ** 3)
        rest = {}
        for gap in GAPS[-2:]:
            x = 2 * mp.mpf(gap) / (1 + beta)
            r = pairs[beta, gap].rigid
            for name, value in (("R11", r[0][0]), ("-R12", -r[0][1]), ("R_rel", squeeze(r))):
                rest[name, gap] = value / (6 * mp.pi) - g1 / x - g2 * mp.log(1 / x)
        for name in ("R11", "-R12", "R_rel"):
            a, b = rest[name, GAPS[-2]], rest[name, GAPS[-1]]
            checks.close(f"beta {beta} {name} remainder at h {GAPS[-1]:.3g} against {GAPS[-2]:.3g}",
                         b, a, 1e-3 / abs(a))


def check_asymptote(checks):
    """exact - two-term against the derived next term (h/a*)(k1 ln(a*/h) + k2), whose own error is
    O((h/a*)^2 ln): at h = 1e-5 and 1e-6 a1 the next term must be right to 1e-4 relative."""
    print("bubble asymptote: exact - two-term against the next term (h/a*)(k1 ln(a*/h) + k2)")
    for beta in BETAS:
        a_star = mp.mpf(beta) / (1 + beta)
        k1, k2 = bubble_next_term(beta)
        for gap in (mp.mpf("1e-5"), mp.mpf("1e-6")):
            exact = squeeze(bubble_matrix(1, beta, gap)) / (2 * mp.pi * a_star)
            two = bubble_two_term(1, beta, gap) / (2 * mp.pi * a_star)
            eta = gap / a_star
            checks.close(f"beta {beta} h {mp.nstr(gap, 2)} remainder", exact - two,
                         eta * (k1 * mp.log(1 / eta) + k2), 1e-4)


def main():
    mp.mp.dps = DPS
    start = time.time()
    print("computing the table", flush=True)
    pairs = {(beta, gap): Pair(beta, gap) for beta in BETAS for gap in GAPS}
    print(f"  {time.time() - start:.0f} s", flush=True)
    checks = Checks()
    check_equal_spheres(checks)
    check_convergence(checks, pairs)
    check_isolated(checks)
    check_jeffrey_onishi(checks, pairs)
    check_asymptote(checks)
    if checks.failed:
        print(f"{checks.failed} checks failed: table not written", file=sys.stderr)
        return 1
    text = HEADER + ",".join(COLUMNS) + "\n" + "".join(
        pairs[beta, gap].row() + "\n" for beta in BETAS for gap in GAPS)
    write_atomically(CSV, text)
    print(f"wrote {CSV} ({len(pairs)} rows) in {time.time() - start:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
