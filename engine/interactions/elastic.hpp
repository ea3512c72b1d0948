#pragma once
// Elastic film deflection (paper Eq. 3.14 repaired, physics.md 6). From the onset the film is held at
// h_min and each surface deflects by delta = min((2a + h_min - r)/2, delta_max);
// F = E delta sqrt(a (2 h_min + delta)). Energy = integral of F from r to the onset (zero there,
// continuous, linear beyond the cap), so force = -d energy / dr wherever the law acts.
// Unequal radii (docs/polydispersity-laws.md): the film distance is a_1 + a_2 + h_min (onset
// `overlap`: a_1 + a_2), delta = min((a_1 + a_2 + h_min - r)/2, delta_max) and the radius in the
// contact law is the pair's a_12 = 2 a_1 a_2 / (a_1 + a_2) (Hertz's reduced radius, doubled so that
// a_12 = a at equal radii).
// Case schema (model.elastic): E >= 0 (0: off), delta_max > 0, onset film | overlap, sign repulsive |
// published. On for bubbles in both presets (E 100, delta_max 0.05 a); the published preset takes the
// paper's code: onset overlap and the attractive sign (two known defects).
#include <algorithm>
#include <cmath>

#include "engine/case/case.hpp"
#include "engine/case/presets.hpp"
#include "engine/case/schema_reader.hpp"
#include "engine/interactions/direct_law.hpp"

namespace froth {

class ElasticDeflection {
 public:
  static constexpr std::string_view name = "elastic";

  static DirectLawSchema schema() {
    return {.name = std::string(name),
            .keys = {"E", "delta_max", "onset", "sign"},
            .strength_key = "E",
            .switched_on = [](const DirectLawContext& c) -> Json {
              const bool published = c.preset == "published";
              return {{"E", 100.0},
                      {"delta_max", tidy_default(0.05 * c.radius)},
                      {"onset", published ? "overlap" : "film"},
                      {"sign", published ? "published" : "repulsive"}};
            },
            .on_by_default = [](const DirectLawContext& c) { return c.kind == ParticleKind::bubble; },
            .resolve = resolve,
            .known_defects = known_defects};
  }

  static ElasticDeflection from_params(const Json& p, const Case& c) {
    const std::string onset = p.at("onset"), sign = p.at("sign");
    if (onset != "film" && onset != "overlap")
      throw CaseError("model.elastic.onset", "must be film | overlap, not '" + onset + "'");
    if (sign != "repulsive" && sign != "published")
      throw CaseError("model.elastic.sign", "must be repulsive | published, not '" + sign + "'");
    return ElasticDeflection(p.at("E"), p.at("delta_max"), onset == "overlap", sign == "published",
                             c.particles.radius, c.model.h_min);
  }

  ElasticDeflection(double modulus, double delta_max, bool overlap_onset, bool published_sign, double radius,
                    double h_min)
      : signed_modulus_(published_sign ? -modulus : modulus),
        h_min_(h_min),
        delta_max_(delta_max),
        overlap_onset_(overlap_onset),
        radius_(radius),
        reference_(pair(radius, radius)) {}

  double normal_force(double r, double radius_1, double radius_2) const {
    const Pair q = pair_of(radius_1, radius_2);
    if (r >= q.onset) return 0.0;
    return signed_modulus_ * magnitude_per_modulus(q, std::min(deflection(q, r), delta_max_));
  }
  double energy(double r, double radius_1, double radius_2) const {
    const Pair q = pair_of(radius_1, radius_2);
    if (r >= q.onset) return 0.0;
    return signed_modulus_ * (primitive(q, deflection(q, r)) - q.onset_primitive);
  }
  double cutoff(double radius_1, double radius_2) const { return pair_of(radius_1, radius_2).onset; }
  DirectLawReach reach() const { return {.per_contact_distance = 1.0, .beyond_contact = overlap_onset_ ? 0.0 : h_min_}; }
  bool at_cap(double r, double radius_1, double radius_2) const {
    const Pair q = pair_of(radius_1, radius_2);
    return r < q.onset && deflection(q, r) >= delta_max_;
  }
  double reference_radius() const { return radius_; }

 private:
  static Json resolve(const Json& o, const std::string& path, const DirectLawContext&) {
    const double modulus = schema::non_negative(o["E"], path + ".E");
    const double delta_max = schema::positive(o["delta_max"], path + ".delta_max");
    const std::string onset = schema::choice(o["onset"], path + ".onset", {"film", "overlap"});
    const std::string sign = schema::choice(o["sign"], path + ".sign", {"repulsive", "published"});
    if (modulus == 0) return nullptr;
    return {{"E", modulus}, {"delta_max", delta_max}, {"onset", onset}, {"sign", sign}};
  }
  static void known_defects(const Json& p, Json& list) {
    if (p.at("sign") == "published") list.push_back("elastic deflection force attractive (sign as coded)");
    if (p.at("onset") == "overlap") list.push_back("elastic force only on overlap (Eq. 3.14c as coded)");
  }

  // What the law needs of a pair: its film distance, onset, contact radius and the energy at onset.
  struct Pair {
    double film_distance, onset, radius, onset_primitive;
  };

  Pair pair(double radius_1, double radius_2) const {
    Pair q;
    const double contact = radius_1 + radius_2;
    q.film_distance = contact + h_min_;
    q.onset = overlap_onset_ ? contact : q.film_distance;
    q.radius = radius_1 == radius_2 ? radius_1 : 2.0 * radius_1 * radius_2 / contact;
    q.onset_primitive = 0;
    q.onset_primitive = primitive(q, deflection(q, q.onset));
    return q;
  }
  Pair pair_of(double radius_1, double radius_2) const {
    return radius_1 == radius_ && radius_2 == radius_ ? reference_ : pair(radius_1, radius_2);
  }

  static double deflection(const Pair& q, double r) { return 0.5 * (q.film_distance - r); }
  double magnitude_per_modulus(const Pair& q, double delta) const {
    return delta * std::sqrt(q.radius * (2.0 * h_min_ + delta));
  }
  // P(delta) = integral over r of F/E, as a function of the uncapped deflection: dr = -2 d delta.
  // Below the cap: 2 int_0^delta d sqrt(a (2 h_min + d)) dd; beyond it the force is constant.
  double primitive(const Pair& q, double delta) const {
    const double capped = std::min(delta, delta_max_);
    const double beyond = std::max(delta - delta_max_, 0.0);
    return 2.0 * (uncapped_primitive(q, capped) - uncapped_primitive(q, 0.0)) +
           2.0 * magnitude_per_modulus(q, delta_max_) * beyond;
  }
  // int d sqrt(a u) dd with u = 2 h_min + d: sqrt(a) [(2/5) u^(5/2) - (4/3) h_min u^(3/2)].
  double uncapped_primitive(const Pair& q, double delta) const {
    const double u = 2.0 * h_min_ + delta;
    const double u32 = u * std::sqrt(u);
    return std::sqrt(q.radius) * (0.4 * u32 * u - (4.0 / 3.0) * h_min_ * u32);
  }

  double signed_modulus_, h_min_, delta_max_;
  bool overlap_onset_;
  double radius_;
  Pair reference_;
};

}  // namespace froth
