#include "engine/scenes/result_common.hpp"

#include <sys/resource.h>

#include <cmath>

#include "engine/config/size_distribution.hpp"
#include "engine/dynamics/block_kernels.hpp"
#include "engine/interactions/direct_force.hpp"
#include "engine/interactions/lubrication.hpp"
#include "engine/version.hpp"

namespace froth {

namespace {

Json assumptions(const Case& c) {
  Json list = Json::array();
  if (c.model.far_field == "bubble")
    list.push_back("far field `bubble`: the phi corrections of drag and stresslet are borrowed from the "
                   "rigid-sphere fits (physics.md 5)");
  if (c.model.far_field != "none")
    list.push_back("FLD isotropic far field: a mean-field drag, not full many-body hydrodynamics");
  return list;
}

// The known defects (physics.md 9) of every term this case actually computes, whatever its preset: a
// `corrected` case that selects `bubble_squeeze: published` carries that model's defects too.
void bubble_defects(const Case& c, Json& list) {
  if (c.model.bubble_squeeze == "published")
    list.push_back("bubble squeeze coefficient twice the exact value (paper Eq. 3.8)");
  if (lever_arm_of(c) == "contact")
    list.push_back("bubble squeeze drive at the contact-point lever l = a, not r/2: not frame invariant "
                   "(moves eta_r by 1-2 %, physics.md 4)");
  if (c.model.far_field == "rigid") list.push_back("bubbles carry the rigid-sphere far field (paper's code)");
  if (c.model.gap_floor == "overlap")
    list.push_back("gap floor only once bubbles overlap (paper's code): below h_min the true gap is used");
}

void sphere_defects(const Case& c, Json& list) {
  // After the erratum switches: each term as the case computes it.
  if (slide_form_of(c) == "published")
    list.push_back("slide coefficient a_sh (r/2)^2 applied per velocity at the contact point: 4x too weak at d = 1");
  if (pump_form_of(c) == "published")
    list.push_back("pump coefficient a quarter of Jeffrey and Onishi's log term (3/160 for 3/40)");
  if (c.model.lubrication == "lammps") {
    list.push_back("stock LAMMPS pump coefficient: a quarter of Jeffrey and Onishi's log term (3/160 for 3/40)");
    list.push_back("stock LAMMPS drops the xi L terms of squeeze and pump");
  }
  if (lever_arm_of(c) == "contact")
    list.push_back("contact-point lever l = a, not r/2: the slide drive is not frame invariant");
  // Lubrication with a gap floor cannot keep sheared spheres apart (physics.md 6). The two-body
  // scenes push on purpose and report their overlaps.
  if (!c.model.direct_force(ContactRepulsion::name) && c.scene == "shear")
    list.push_back("no contact repulsion: sheared spheres interpenetrate (paper's code relied on the gap floor)");
}

Json known_defects(const Case& c) {
  Json list = Json::array();
  if (c.is_bubble())
    bubble_defects(c, list);
  else
    sphere_defects(c, list);
  // Each direct force law lists its own (engine/interactions/<law>.hpp).
  for (const DirectLawSchema& law : direct_law_schemas())
    if (const Json* params = c.model.direct_force(law.name); params && law.known_defects) law.known_defects(*params, list);
  return list;
}

}  // namespace

Json finite_or_null(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

Json base_result(const Case& c) {
  Json result = Json::object();
  result["status"] = "ok";
  result["reason"] = nullptr;
  result["scene"] = c.scene;
  result["case_id"] = c.case_id;
  result["engine_version"] = engine_version();
  // Which build of the solver kernels ran (speed only: both give the same bits).
  result["kernels"] = block_kernels::instruction_set();
  result["model_version"] = model_version;
  result["case"] = c.resolved;
  result["assumptions"] = assumptions(c);
  result["known_defects"] = known_defects(c);
  result["warnings"] = Json::array();
  return result;
}

void SolverStatistics::add(const SolveReport& report) {
  ++solves_;
  iterations_ += report.iterations;
  iterations_max_ = std::max(iterations_max_, report.iterations);
  final_residual_ = report.relative_residual;
  residual_max_ = std::max(residual_max_, report.relative_residual);
}

Json SolverStatistics::to_json() const {
  return {{"solves", solves_},
          {"iterations_mean", solves_ ? static_cast<double>(iterations_) / solves_ : 0.0},
          {"iterations_max", iterations_max_},
          {"iterations_total", iterations_},
          {"final_residual", final_residual_},
          {"max_residual", residual_max_}};
}

void OverlapStatistics::add(const PairStatistics& pairs, double radius) { add_at_contact(pairs, 2 * radius); }

void OverlapStatistics::add(const PairStatistics& pairs, const std::vector<double>& radii) {
  // At equal radii the closest pair is the one closest to contact: the one-radius form, bit for bit.
  if (equal_radii(radii)) return add_at_contact(pairs, radii.empty() ? 0.0 : 2 * radii.front());
  // Mixed radii: the pair closest to contact, smallest r / (a_i + a_j), in the sample and over the run.
  const int i = pairs.contact_closest_i, j = pairs.contact_closest_j;
  if (i >= 0 && j >= 0) {
    const double contact = radii.at(i) + radii.at(j);
    const bool first = closest_i_ < 0 || closest_j_ < 0;
    const double best = first ? INFINITY : contact_ratio(radii);
    if (pairs.min_contact_ratio < best) {
      min_gap_ = pairs.min_contact_ratio * contact - contact;
      closest_i_ = i;
      closest_j_ = j;
    }
  }
  add_counts(pairs);
}

double OverlapStatistics::contact_ratio(const std::vector<double>& radii) const {
  const double contact = radii.at(closest_i_) + radii.at(closest_j_);
  return (min_gap_ + contact) / contact;
}

Json OverlapStatistics::to_json(double radius) const { return json_at_contact(2 * radius); }

Json OverlapStatistics::to_json(const std::vector<double>& radii) const {
  const bool paired = closest_i_ >= 0 && closest_j_ >= 0;
  return json_at_contact(paired ? radii.at(closest_i_) + radii.at(closest_j_) : 0.0);
}

void OverlapStatistics::add_at_contact(const PairStatistics& pairs, double contact_distance) {
  const double gap = pairs.min_centre_distance - contact_distance;
  if (gap < min_gap_) {
    min_gap_ = gap;
    closest_i_ = pairs.closest_i;
    closest_j_ = pairs.closest_j;
  }
  add_counts(pairs);
}

void OverlapStatistics::add_counts(const PairStatistics& pairs) {
  ++samples_;
  deepest_overlap_ = std::max(deepest_overlap_, pairs.deepest_overlap);
  max_overlapping_pairs_ = std::max(max_overlapping_pairs_, pairs.overlapping_pairs);
  if (pairs.overlapping_pairs > 0) ++samples_with_overlap_;
  max_pairs_at_cap_ = std::max(max_pairs_at_cap_, pairs.pairs_at_cap);
}

Json OverlapStatistics::json_at_contact(double contact_distance) const {
  return {{"min_gap", finite_or_null(min_gap_)},
          {"min_centre_distance_diameters", finite_or_null((min_gap_ + contact_distance) / contact_distance)},
          {"closest_pair", {closest_i_, closest_j_}},
          {"deepest_overlap", deepest_overlap_},
          {"max_overlapping_pairs", max_overlapping_pairs_},
          {"fraction_of_samples_with_overlap",
           samples_ ? static_cast<double>(samples_with_overlap_) / samples_ : 0.0},
          {"max_pairs_at_elastic_cap", max_pairs_at_cap_}};
}

Json SolverStatistics::state() const {
  return {solves_, iterations_, iterations_max_, final_residual_, residual_max_};
}

void SolverStatistics::restore(const Json& state) {
  solves_ = state.at(0);
  iterations_ = state.at(1);
  iterations_max_ = state.at(2);
  final_residual_ = state.at(3);
  residual_max_ = state.at(4);
}

Json OverlapStatistics::state() const {
  // min_gap_ is +inf before the first sample: stored as null.
  return {finite_or_null(min_gap_), closest_i_, closest_j_, deepest_overlap_, max_overlapping_pairs_,
          samples_, samples_with_overlap_, max_pairs_at_cap_};
}

void OverlapStatistics::restore(const Json& state) {
  min_gap_ = state.at(0).is_null() ? INFINITY : state.at(0).get<double>();
  closest_i_ = state.at(1);
  closest_j_ = state.at(2);
  deepest_overlap_ = state.at(3);
  max_overlapping_pairs_ = state.at(4);
  samples_ = state.at(5);
  samples_with_overlap_ = state.at(6);
  max_pairs_at_cap_ = state.at(7);
}

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

}  // namespace froth
