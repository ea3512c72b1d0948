#pragma once
// Jeffrey & Onishi (1984) near-field resistance of two unequal rigid spheres (as corrected by Townsend
// 2018), the singular terms the sphere models keep, written symmetrically in s = a_1 + a_2 and
// p = a_1 a_2 (docs/polydispersity-laws.md derives each from the lambda = a_2/a_1 forms). With
// xi = 2h/s and L = ln(1/xi), per viscosity:
//   squeeze  6 pi [2 p^2/(s^3 xi) + p (s^2 + 5p)/(5 s^3) L + (s^4 + 14 s^2 p - 63 p^2)/(42 s^3) xi L]   (X^A)
//   slide    6 pi [4 p (2 s^2 - 3p)/(15 s^3) L + 2 (16 s^4 - 109 s^2 p + 180 p^2)/(375 s^3) xi L]      (Y^A)
//   pump     pi [6 p^3/(s Q) L + 9 p^2 (4 s^4 - 15 s^2 p + 10 p^2)/(5 s Q^2) xi L], Q = 2 s^2 - 3 p
// and the lever split (l_1 - l_2)/2 = r (a_1^2 - a_2^2)/Q + 7 h (a_2 - a_1) s^3/(5 Q^2), with which the
// Rayleigh form's slide and pump reproduce Y^B and Y^C through their xi L terms. At a_1 = a_2 = a these
// are physics.md 4's `full` coefficients and split 0.
namespace froth {

struct JeffreyOnishiPair {
  double s, p, Q;
  JeffreyOnishiPair(double radius_1, double radius_2)
      : s(radius_1 + radius_2), p(radius_1 * radius_2), Q(2.0 * s * s - 3.0 * p) {}

  double xi(double gap) const { return 2.0 * gap / s; }
  // Per 6 pi mu.
  double squeeze_singular(double xi) const { return 2.0 * p * p / (s * s * s * xi); }
  double squeeze_log(double L) const { return p * (s * s + 5.0 * p) / (5.0 * s * s * s) * L; }
  double squeeze_xi_log(double xi, double L) const {
    const double s2 = s * s;
    return (s2 * s2 + 14.0 * s2 * p - 63.0 * p * p) / (42.0 * s2 * s) * xi * L;
  }
  // Per 6 pi mu.
  double slide_log(double L) const { return 4.0 * p * (2.0 * s * s - 3.0 * p) / (15.0 * s * s * s) * L; }
  double slide_xi_log(double xi, double L) const {
    const double s2 = s * s;
    return 2.0 * (16.0 * s2 * s2 - 109.0 * s2 * p + 180.0 * p * p) / (375.0 * s2 * s) * xi * L;
  }
  // Per pi mu.
  double pump_log(double L) const { return 6.0 * p * p * p / (s * Q) * L; }
  double pump_xi_log(double xi, double L) const {
    const double s2 = s * s;
    return 9.0 * p * p * (4.0 * s2 * s2 - 15.0 * s2 * p + 10.0 * p * p) / (5.0 * s * Q * Q) * xi * L;
  }
  double lever_split(double r, double gap, double radius_1, double radius_2) const {
    return r * (radius_1 - radius_2) * s / Q + 7.0 * gap * (radius_2 - radius_1) * s * s * s / (5.0 * Q * Q);
  }
};

}  // namespace froth
