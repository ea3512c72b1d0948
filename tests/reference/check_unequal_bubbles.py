#!/usr/bin/python3
"""Checks tests/reference/data/two_bubble_unequal_squeeze.csv against an independent recomputation.

The table was written by unequal_bubbles.py in 32-digit mpmath, its bubble columns from the closed
(capacitance) form of the series. This check shares no code with it: it solves the general
Stimson-Jeffery problem order by order in double precision with numpy (every order's 4x4 system at
once), for rigid spheres (no-slip rows) and for bubbles (shear-free rows, not the closed form), and
evaluates the two-term bubble asymptote with its own digamma (the recurrence and asymptotic series a
C++ implementation would use). Every row and column must agree to 1e-9 relative (measured: 1e-10
at h = 1e-4 a1, 1e-14 at h = a1; double-precision conditioning grows like 1/h). It also holds the
documented polynomial stand-in for C(beta) to its stated error.

    /usr/bin/python3 tests/reference/check_unequal_bubbles.py [table.csv]

Exit 0 when the table holds; 1 naming each disagreeing row and column; 2 if the table is missing
or malformed. Run by CTest (tests/CMakeLists.txt); takes about a second.
"""
import math
import os
import sys

try:
    import numpy as np
except ImportError:
    print("check_unequal_bubbles: /usr/bin/python3 lacks numpy: run scripts/setup.sh (python3-numpy)",
          file=sys.stderr)
    sys.exit(2)

HERE = os.path.dirname(os.path.abspath(__file__))
TABLE = os.path.join(HERE, "data", "two_bubble_unequal_squeeze.csv")
COLUMNS = ["beta", "h_over_a1", "bubble_R_rel", "bubble_R11", "bubble_R12", "bubble_R22",
           "rigid_R_rel", "rigid_R11", "rigid_R12", "rigid_R22", "bubble_two_term"]
TOLERANCE = 1e-9
EULER_GAMMA = 0.57721566490153286
EXPECTED_BETAS = {1.0, 2.0, 5.0}
EXPECTED_GAPS = 17  # h/a1 = 1 ... 1e-4, four per decade


def geometry(a1, a2, h):
    d = a1 + a2 + h
    c = math.sqrt((d - a1 - a2) * (d + a1 + a2) * (d - a1 + a2) * (d + a1 - a2)) / (2 * d)
    return c, math.asinh(c / a1), math.asinh(c / a2)


def resistance(a1, a2, h, surface):
    """(R11, R12, R22, R_rel) with mu = 1. psi = (cosh xi - mu)^{-3/2} sum_n U_n C_{n+1}^{-1/2}(mu),
    U_n = A e^{p(xi-alpha)} + B e^{-p(xi+beta)} + C e^{q(xi-alpha)} + D e^{-q(xi+beta)},
    p = n - 1/2, q = n + 3/2; on each sphere U_n = -(c^2 U/2) g_n and U_n' (rigid) or U_n''
    (shear-free) likewise. Three motions: sphere 1 alone, sphere 2 alone, both together; the last
    gives R11 + R12 and R22 + R12 without the cancellation of the near-contact 1/h terms."""
    c, alpha, beta = geometry(a1, a2, h)
    orders = int(math.ceil(21 / min(alpha, beta))) + 10  # e^{-2 n min} < 1e-18
    n = np.arange(1, orders + 1, dtype=float)
    p, q = n - 0.5, n + 1.5
    k = 1 if surface == "rigid" else 2
    ep, eq = np.exp(-p * (alpha + beta)), np.exp(-q * (alpha + beta))
    one = np.ones_like(n)
    m = np.empty((orders, 4, 4))
    m[:, 0] = np.stack([one, ep, one, eq], -1)
    m[:, 1] = np.stack([p ** k, (-p) ** k * ep, q ** k, (-q) ** k * eq], -1)
    m[:, 2] = np.stack([ep, one, eq, one], -1)
    m[:, 3] = np.stack([p ** k * ep, (-p) ** k, q ** k * eq, (-q) ** k], -1)
    w = -c * c / 2 * n * (n + 1) / math.sqrt(2)

    def g(x, order):  # order-th derivative of g_n at xi = +x (x > 0)
        return w * ((-p) ** order * np.exp(-p * x) / p - (-q) ** order * np.exp(-q * x) / q)

    rhs = np.zeros((orders, 4, 3))
    rhs[:, 0, 0], rhs[:, 1, 0] = g(alpha, 0), g(alpha, k)
    rhs[:, 2, 1], rhs[:, 3, 1] = g(beta, 0), (-1) ** k * g(beta, k)  # at xi = -beta
    rhs[:, :, 2] = rhs[:, :, 0] + rhs[:, :, 1]
    x = np.linalg.solve(m, rhs)
    prefactor = 4 * math.sqrt(2) * math.pi / c
    f1 = prefactor * (x[:, 0] * np.exp(-p * alpha)[:, None] + x[:, 2] * np.exp(-q * alpha)[:, None])
    f2 = prefactor * (x[:, 1] * np.exp(-p * beta)[:, None] + x[:, 3] * np.exp(-q * beta)[:, None])
    f1, f2 = f1[::-1].sum(0), f2[::-1].sum(0)  # smallest orders last
    r11, r12, r22 = -f1[0], -f1[1], -f2[1]
    co1, co2 = -f1[2], -f2[2]  # R11 + R12, R22 + R12
    return r11, r12, r22, co1 * co2 / (co1 + co2) - r12


def digamma(x):
    """psi(x) for x > 0: recurrence up to x >= 10, then the asymptotic series (error < 1e-12)."""
    shift = 0.0
    while x < 10:
        shift -= 1 / x
        x += 1
    y = 1 / (x * x)
    return shift + math.log(x) - 0.5 / x - y * (1 / 12 - y * (1 / 120 - y * (1 / 252 - y / 240)))


def two_term(beta, h):
    """2 (a*/a1) [ln(a*/h) + C(beta)] for a1 = 1 (R_rel/(pi mu a1) near contact)."""
    a_star = beta / (1 + beta)
    return 2 * a_star * (math.log(a_star / h) + constant(beta))


# The polynomial stand-in for C(beta) that docs/polydispersity-laws.md offers (exact at beta = 1 and
# beta -> infinity): C ~ 2 gamma_E + ln 2 + 2 ln 2 w + w (1 - w) P(w), w = 4 beta/(1 + beta)^2.
CONSTANT_FIT = (-0.564274, -0.202941, -0.101115, 0.006549, -0.039813)
CONSTANT_FIT_ERROR = 3e-6  # documented maximum |error| for beta in [1, 20] (measured 2.5e-6)


def constant(beta):
    u1 = digamma(beta / (1 + beta)) + EULER_GAMMA
    u2 = digamma(1 / (1 + beta)) + EULER_GAMMA
    return 2 * EULER_GAMMA + math.log(2) - 2 * u1 * u2 / (u1 + u2)


def constant_fit(beta):
    w = 4 * beta / (1 + beta) ** 2
    poly = sum(c * w ** i for i, c in enumerate(CONSTANT_FIT))
    return 2 * EULER_GAMMA + math.log(2) + 2 * math.log(2) * w + w * (1 - w) * poly


def read_table(path):
    with open(path) as f:
        lines = [line.strip() for line in f if line.strip() and not line.startswith("#")]
    if not lines or lines[0].split(",") != COLUMNS:
        raise ValueError(f"{path}: the header line must be {','.join(COLUMNS)}")
    rows = [[float(v) for v in line.split(",")] for line in lines[1:]]
    if any(len(r) != len(COLUMNS) for r in rows):
        raise ValueError(f"{path}: every row needs {len(COLUMNS)} values")
    betas = {r[0] for r in rows}
    if betas != EXPECTED_BETAS or len(rows) != EXPECTED_GAPS * len(EXPECTED_BETAS):
        raise ValueError(f"{path}: expected beta 1, 2, 5 with {EXPECTED_GAPS} gaps each, "
                         f"found beta {sorted(betas)} and {len(rows)} rows")
    return rows


def main(argv):
    path = argv[1] if len(argv) > 1 else TABLE
    try:
        rows = read_table(path)
    except (OSError, ValueError) as error:
        print(f"check_unequal_bubbles: {error}", file=sys.stderr)
        return 2
    failures, worst = 0, 0.0
    for row in rows:
        beta, h = row[0], row[1]
        b11, b12, b22, b_rel = resistance(1.0, beta, h, "bubble")
        r11, r12, r22, r_rel = resistance(1.0, beta, h, "rigid")
        fresh = [b_rel, b11, b12, b22, r_rel, r11, r12, r22]
        fresh = [v / math.pi for v in fresh] + [two_term(beta, h)]
        for name, table_value, value in zip(COLUMNS[2:], row[2:], fresh):
            error = abs(table_value - value) / abs(value)
            worst = max(worst, error)
            if not error <= TOLERANCE:
                failures += 1
                print(f"FAIL beta {beta:g} h/a1 {h:g} {name}: table {table_value!r}, "
                      f"recomputed {value!r} (relative {error:.2e} > {TOLERANCE:g})")
    print(f"{len(rows)} rows x {len(COLUMNS) - 2} columns of {path}: worst relative difference "
          f"{worst:.2e} (limit {TOLERANCE:g}), {failures} failures")
    fit_error = max(abs(constant_fit(b) - constant(b)) for b in (20 ** (k / 200) for k in range(201)))
    if not fit_error <= CONSTANT_FIT_ERROR:
        failures += 1
        print("FAIL", end=" ")
    print(f"polynomial fit of C(beta), beta 1..20: worst error {fit_error:.2e} (limit {CONSTANT_FIT_ERROR:g})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
