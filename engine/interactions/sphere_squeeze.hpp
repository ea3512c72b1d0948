#pragma once
// The three-term rigid-sphere squeeze factor of physics.md 4, shared by the `full` model and the
// paper's `published` one ("as full"): a_sq = 6 pi mu a [1/(4 xi) + (9/40) L + (3/112) xi L].

namespace froth {

inline double three_term_squeeze_factor(double xi, double L) {
  return 0.25 / xi + (9.0 / 40.0) * L + (3.0 / 112.0) * xi * L;
}

}  // namespace froth
