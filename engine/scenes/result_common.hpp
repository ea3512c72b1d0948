#pragma once
// Pieces of result.json shared by every scene (issue 3 contract): identity, cost, solver statistics,
// the model's stated assumptions and, for the `published` preset, the defects it reproduces.
#include <cstdint>
#include <string>

#include "engine/case/case.hpp"
#include "engine/dynamics/conjugate_gradient.hpp"
#include "engine/dynamics/dynamics.hpp"

namespace froth {

// status "ok", case, case_id, engine_version, model assumptions and known defects.
Json base_result(const Case& c);

class SolverStatistics {
 public:
  void add(const SolveReport& report);
  Json to_json() const;
  // Exact state for checkpoints.
  Json state() const;
  void restore(const Json& state);

 private:
  std::int64_t solves_ = 0;
  std::int64_t iterations_ = 0;
  int iterations_max_ = 0;
  double final_residual_ = 0;
  double residual_max_ = 0;
};

// Tracks min gap and overlap statistics over a run (physics.md 7 validity): the gap r - a_i - a_j of
// the pair closest to contact over the run, and its r / (a_i + a_j) as `min_centre_distance_diameters`.
// At equal radii that pair is the one with the smallest centre distance and the ratio is r / d. With
// mixed radii it is the pair with the smallest r / (a_i + a_j) (PairStatistics::contact_closest_*),
// whose gap need not be the smallest absolute gap of the run.
class OverlapStatistics {
 public:
  void add(const PairStatistics& pairs, double radius);
  Json to_json(double radius) const;
  // One radius per particle.
  void add(const PairStatistics& pairs, const std::vector<double>& radii);
  Json to_json(const std::vector<double>& radii) const;
  double min_gap() const { return min_gap_; }
  Json state() const;
  void restore(const Json& state);

 private:
  void add_at_contact(const PairStatistics& pairs, double contact_distance);
  void add_counts(const PairStatistics& pairs);
  double contact_ratio(const std::vector<double>& radii) const;  // of the recorded pair
  Json json_at_contact(double contact_distance) const;

  double min_gap_ = INFINITY;
  int closest_i_ = -1, closest_j_ = -1;
  double deepest_overlap_ = 0;
  int max_overlapping_pairs_ = 0;
  std::int64_t samples_ = 0, samples_with_overlap_ = 0;
  int max_pairs_at_cap_ = 0;
};

// CPU seconds used by this process so far (all threads).
double process_cpu_seconds();

// JSON number or null for non-finite values: NaN never reaches a result file as a number.
Json finite_or_null(double value);

}  // namespace froth
