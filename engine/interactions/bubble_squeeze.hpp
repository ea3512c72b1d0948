#pragma once
// The squeeze of two unequal shear-free spheres (docs/polydispersity-laws.md, the bubbles section):
// with equal and opposite forces +-f along the line of centres and relative approach speed V_rel,
//   R_rel = f / V_rel = 2 pi mu a* [ln(a*/h) + C(beta)] + O(h ln h),  a* = a_1 a_2 / (a_1 + a_2),
// the whole two-body resistance (the isolated drags included). At a_1 = a_2 = a it is physics.md 4's
// pi mu a [ln(a/h) + 2 (gamma_E + ln 2)].
namespace froth {

// C(beta), beta = a_2 / a_1 (symmetric: C(beta) = C(1/beta)); C(1) = 2 gamma_E + 3 ln 2.
double bubble_squeeze_constant(double radius_1, double radius_2);

// R_rel per viscosity, divided by 2 pi a*: ln(a*/h) + C(beta).
double bubble_squeeze_log_and_constant(double radius_1, double radius_2, double gap);

// The digamma function psi(x) for x > 0 (error below 1e-14 for x >= 0.01).
double digamma(double x);

}  // namespace froth
