// resolve_case: presets and scene defaults filled in, every value validated and normalised
// (physics.md 9, 13; docs/case-reference.md lists every key).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <variant>

#include "engine/case/case.hpp"
#include "engine/case/configuration_file.hpp"
#include "engine/case/particle_sizes.hpp"
#include "engine/case/presets.hpp"
#include "engine/case/schema_reader.hpp"
#include "engine/config/configuration.hpp"
#include "engine/core/vec.hpp"
#include "engine/interactions/direct_force.hpp"
#include "engine/interactions/lubrication.hpp"

namespace froth {
namespace {

using schema::fail;
using schema::Section;

constexpr std::int64_t int_max = std::numeric_limits<int>::max();
constexpr double max_random_phi = 0.64;  // random close packing

// A configuration file named by particles.from, read once (its radius is needed before the presets).
struct FileConfiguration {
  std::string path;
  std::string hash;
  case_file::ConfigurationSummary summary;
};

struct Context {
  std::string scene;
  ParticleKind kind = ParticleKind::bubble;
  std::uint64_t seed = 1;
  // The reference radius a (number mean of the sizes): every length default is a multiple of it.
  double radius = 0.5;
  Json radius_value = 0.5;     // resolved particles.radius: a number or a distribution object
  std::vector<double> radii;   // resolved particles.radii: explicit and unequal, else empty
  std::size_t radii_given = 0; // how many particles.radii held (equal ones resolve away)
  std::optional<FileConfiguration> file;
  std::string preset;
  Json defaults;   // preset_defaults merged with scene_defaults
  Json templates;  // direct_force_templates

  bool bubble() const { return kind == ParticleKind::bubble; }
  const char* kind_name() const { return bubble() ? "bubble" : "sphere"; }
};

// `overlay` into `base`: objects merge key by key, anything else replaces.
void merge_into(Json& base, const Json& overlay) {
  for (const auto& [key, value] : overlay.items()) {
    if (value.is_object() && base.contains(key) && base[key].is_object())
      merge_into(base[key], value);
    else
      base[key] = value;
  }
}

bool nearly_equal(double x, double y) { return std::abs(x - y) <= 1e-12 * std::max(std::abs(x), std::abs(y)); }

bool same_derived_value(const Json& given, const Json& derived) {
  if (derived.is_array()) {
    if (!given.is_array() || given.size() != derived.size()) return false;
    for (std::size_t i = 0; i < derived.size(); ++i)
      if (!same_derived_value(given[i], derived[i])) return false;
    return true;
  }
  if (derived.is_number() && given.is_number()) return nearly_equal(given.get<double>(), derived.get<double>());
  return given == derived;
}

// A key the resolver derives (count, phi, box_lengths, ...) may be given, e.g. by re-resolving a
// resolved case, but only with the derived value.
void check_derived(const Section& s, const std::string& key, const Json& derived, const std::string& from) {
  if (s.has(key) && !same_derived_value(s.user(key), derived))
    fail(s.path(key), "is derived from " + from + " (" + derived.dump() + "); omit it", s.user(key));
}

// ---- particles --------------------------------------------------------------------------------

std::vector<double> read_box_lengths(const Json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 3) fail(path, "must be [Lx, Ly, Lz]", value);
  std::vector<double> lengths;
  for (std::size_t i = 0; i < 3; ++i) lengths.push_back(schema::positive(value[i], path + "[" + std::to_string(i) + "]"));
  return lengths;
}

double volume_fraction(int count, double radius, const std::vector<double>& box_lengths) {
  return count * sphere_volume(radius) / (box_lengths[0] * box_lengths[1] * box_lengths[2]);
}

// phi = sum (4/3) pi a_i^3 / V with every particle's radius; the monodisperse form where they are equal.
double volume_fraction(int count, const Context& c, const std::vector<double>& radii,
                       const std::vector<double>& box_lengths) {
  if (equal_radii(radii)) return volume_fraction(count, c.radius, box_lengths);
  return total_sphere_volume(radii) / (box_lengths[0] * box_lengths[1] * box_lengths[2]);
}

// Reads the file of particles.from once, before anything else about the particles: its radius is the
// case's default radius.
FileConfiguration read_from_file(const Section& p) {
  const std::string why = "cannot be combined with particles.from (the file gives the positions and box)";
  for (const char* key : {"positions", "box", "replicate"}) p.forbid(key, why);
  p.forbid("radii", "cannot be combined with particles.from (the file gives the radii, as its dataset radii)");
  const Json& from = p.user("from");
  if (!from.is_string() || from.get_ref<const std::string&>().empty())
    fail(p.path("from"), "must be a file path", from);
  FileConfiguration file;
  file.path = from.get_ref<const std::string&>();
  try {
    const std::string bytes = case_file::read_bytes(file.path);
    file.hash = case_file::hex16(case_file::fnv1a64(bytes));
    file.summary = case_file::summarize_configuration(file.path, bytes);
  } catch (const std::runtime_error& e) {
    fail(p.path("from"), e.what());
  }
  if (file.summary.count < 1) fail(p.path("from"), "the configuration holds no particle");
  return file;
}

void resolve_from_file(const Section& p, const Context& c, Json& out) {
  const FileConfiguration& file = *c.file;
  const case_file::ConfigurationSummary& summary = file.summary;
  std::vector<double> lengths;
  try {
    lengths = read_box_lengths(Json(summary.box_lengths), "box_lengths");
  } catch (const CaseError& e) {
    fail(p.path("from"), std::string("the configuration's ") + e.what());
  }
  if (p.has("from_hash") && p.user("from_hash") != file.hash)
    fail(p.path("from_hash"), "does not match the content of " + file.path + " (" + file.hash + "): the file changed",
         p.user("from_hash"));
  out["from"] = file.path;
  out["from_hash"] = file.hash;
  out["count"] = summary.count;
  out["box_lengths"] = lengths;
  out["phi"] = volume_fraction(summary.count, c, summary.radii, lengths);
  check_derived(p, "count", out["count"], "the configuration file");
  check_derived(p, "phi", out["phi"], "the configuration file");
  check_derived(p, "box_lengths", out["box_lengths"], "the configuration file");
}

void resolve_inline_positions(const Section& p, const Context& c, Json& out) {
  p.forbid("replicate", "only with particles.box and particles.phi (inline positions are not replicated)");
  p.forbid("from_hash", "only with particles.from");
  const Json& positions = p.user("positions");
  const std::string path = p.path("positions");
  if (!positions.is_array() || positions.empty()) fail(path, "must be a non-empty array of [x, y, z]", positions);
  if (positions.size() > static_cast<std::size_t>(int_max)) fail(path, "too many positions");
  Json normalised = Json::array();
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const std::string at = path + "[" + std::to_string(i) + "]";
    const Json& xyz = positions[i];
    if (!xyz.is_array() || xyz.size() != 3) fail(at, "must be [x, y, z]", xyz);
    normalised.push_back({schema::number(xyz[0], at), schema::number(xyz[1], at), schema::number(xyz[2], at)});
  }
  std::vector<double> lengths;
  if (p.has("box")) {
    const Json& box = p.user("box");
    lengths = box.is_array() ? read_box_lengths(box, p.path("box"))
                             : std::vector<double>(3, schema::positive(box, p.path("box")));
    check_derived(p, "box_lengths", Json(lengths), "particles.box");
  } else if (p.has("box_lengths")) {
    lengths = read_box_lengths(p.user("box_lengths"), p.path("box_lengths"));
  } else {
    fail(p.path("box"), "required with particles.positions (a number or [Lx, Ly, Lz])");
  }
  const int count = static_cast<int>(normalised.size());
  if (c.radii_given > 0 && c.radii_given != normalised.size())
    fail(p.path("radii"), "must hold one radius per position (" + std::to_string(count) + ")", p.user("radii"));
  out["positions"] = normalised;
  out["count"] = count;
  out["box_lengths"] = lengths;
  out["phi"] = volume_fraction(count, c, c.radii, lengths);
  check_derived(p, "count", out["count"], "particles.positions");
  check_derived(p, "phi", out["phi"], "particles.positions and the box");
}

// What the configuration builder is asked for a size distribution (it counts the base box in
// diameters 2a): either `count`, or a base box of edge `box` (length units) holding about phi box^3 / <v>.
ConfigurationRequest configuration_request(const Context& c, double phi, std::variant<int, double> count_or_box) {
  ConfigurationRequest request;
  request.radius = c.radius;
  request.sizes = size_distribution_from_resolved(c.radius_value);
  request.phi = phi;
  request.seed = c.seed;
  if (std::holds_alternative<int>(count_or_box))
    request.count = std::get<int>(count_or_box);
  else
    request.box = std::get<double>(count_or_box) / (2 * c.radius);
  return request;
}

// The builder's plan for a size distribution (the resolved count and box are what it will build); a
// request it refuses is invalid input.
template <class Plan>
auto planned(Plan&& plan) {
  try {
    return plan();
  } catch (const std::invalid_argument& e) {
    fail("particles", e.what());
  }
}

double read_phi(const Section& p, const std::string& needed_by) {
  if (!p.has("phi")) fail(p.path("phi"), "required with " + needed_by);
  return schema::open_interval(p.user("phi"), p.path("phi"), 0, max_random_phi);
}

void resolve_replicated_box(const Section& p, const Context& c, Json& out) {
  p.forbid("from_hash", "only with particles.from");
  const Json& box_value = p.user("box");
  if (box_value.is_array())
    fail(p.path("box"), "must be a number, the edge of the cubic base box ([Lx, Ly, Lz] is for particles.positions)",
         box_value);
  const double box = schema::positive(box_value, p.path("box"));
  const int replicate = static_cast<int>(schema::integer(p.value_or("replicate", Json(1)), p.path("replicate"), 1, 1000));
  const double phi = read_phi(p, "particles.box");
  const double per_box = c.radius_value.is_number()
                             ? std::round(phi * box * box * box / sphere_volume(c.radius))
                             : planned([&] { return configuration_layout(configuration_request(c, phi, box)).base_count; });
  if (per_box < 1) fail(p.path("phi"), "gives no particle in the base box (phi box^3 / v < 0.5)", p.user("phi"));
  const double count = per_box * replicate * replicate * replicate;
  if (count > static_cast<double>(int_max)) fail(p.path("replicate"), "gives too many particles", p.user("replicate"));
  out["phi"] = phi;
  out["box"] = box;
  out["replicate"] = replicate;
  out["count"] = static_cast<int>(count);
  out["box_lengths"] = std::vector<double>(3, box * replicate);
  check_derived(p, "count", out["count"], "round(phi box^3 / v) replicate^3");
  check_derived(p, "box_lengths", out["box_lengths"], "box replicate");
}

void resolve_count_and_phi(const Section& p, const Context& c, Json& out) {
  p.forbid("replicate", "needs particles.box (the edge of the base box to replicate)");
  p.forbid("from_hash", "only with particles.from");
  const int count = static_cast<int>(schema::integer(p.user("count"), p.path("count"), 1, int_max));
  const double phi = read_phi(p, "particles.count");
  // A size distribution's box holds the volume of the radii drawn for this seed: phi is exact. Drawing
  // them here is bounded far above any runnable N (10^7 particles need 6-100 GB, memory_estimate.cpp).
  constexpr int max_drawn_count = 10'000'000;
  if (!c.radius_value.is_number() && count > max_drawn_count)
    fail(p.path("count"),
         "must be at most " + std::to_string(max_drawn_count) +
             " with a size distribution (its radii are drawn to size the box)",
         p.user("count"));
  const double edge = c.radius_value.is_number() ? std::cbrt(count * sphere_volume(c.radius) / phi)
                                                 : planned([&] { return configuration_box_edge(configuration_request(c, phi, count)); });
  out["phi"] = phi;
  out["count"] = count;
  out["box_lengths"] = std::vector<double>(3, edge);
  check_derived(p, "box_lengths", out["box_lengths"], "count v / phi");
}

void resolve_shear_particles(const Section& p, const Context& c, Json& out) {
  if (p.has("from")) return resolve_from_file(p, c, out);
  if (p.has("positions")) return resolve_inline_positions(p, c, out);
  if (p.has("box")) return resolve_replicated_box(p, c, out);
  if (p.has("count")) return resolve_count_and_phi(p, c, out);
  if (p.has("phi")) fail(p.path("count"), "required with particles.phi (or give particles.box)");
  fail("particles", "must give phi and count, phi and box (with replicate), from, or positions with box");
}

// Squeeze and push place their own bodies.
void resolve_scene_particles(const Section& p, const Context& c, Json& out) {
  const std::string why = "not used by scene " + c.scene + " (it places its own bodies)";
  for (const char* key : {"box", "replicate", "from", "from_hash", "positions"}) p.forbid(key, why);
  if (c.scene == "squeeze") {
    if (c.radii_given > 0 && c.radii_given != static_cast<std::size_t>(squeeze_body_count))
      fail(p.path("radii"), "must hold the radii of the two bodies, [a1, a2]", p.user("radii"));
    out["count"] = squeeze_body_count;
    out["phi"] = 0.0;  // no box: the far field sees a dilute pair (physics.md 13)
    out["box_lengths"] = Json::array();
  } else {
    std::vector<double> lengths;
    for (const double n : push_box_in_diameters) lengths.push_back(tidy_default(n * 2 * c.radius));
    out["count"] = static_cast<int>(push_positions_in_diameters.size());
    out["box_lengths"] = lengths;
    out["phi"] = volume_fraction(out["count"], c.radius, lengths);
  }
  const std::string from = "scene " + c.scene;
  for (const char* key : {"count", "phi", "box_lengths"}) check_derived(p, key, out[key], from);
}

Json resolve_particles(const Section& p, const Context& c) {
  Json out = {{"kind", c.kind_name()}, {"radius", c.radius_value}};
  if (!c.radii.empty()) out["radii"] = c.radii;
  if (c.scene == "shear")
    resolve_shear_particles(p, c, out);
  else
    resolve_scene_particles(p, c, out);
  return out;
}

// ---- particle sizes (issue 17): resolved first, the defaults are multiples of the reference radius

// particles.radii: explicit radii, one per inline position or per squeeze body. The reference radius
// is their mean; particles.radius, if given, must be that mean. Equal radii are the monodisperse case.
void resolve_explicit_radii(const Section& p, Context& c) {
  const std::string path = p.path("radii");
  if (c.scene == "push") p.forbid("radii", "not used by scene push (it places four equal bubbles)");
  if (c.scene == "shear" && !p.has("positions"))
    p.forbid("radii",
             "only with particles.positions (particles.from reads the file's radii; a built configuration draws "
             "them from a size distribution in particles.radius)");
  const Json& value = p.user("radii");
  if (!value.is_array() || value.empty()) fail(path, "must be a non-empty array of radii (each > 0)", value);
  std::vector<double> radii;
  for (std::size_t i = 0; i < value.size(); ++i)
    radii.push_back(schema::positive(value[i], path + "[" + std::to_string(i) + "]"));
  c.radii_given = radii.size();
  double sum = 0;
  for (double r : radii) sum += r;
  const bool equal = equal_radii(radii);
  c.radius = equal ? radii.front() : tidy_default(sum / static_cast<double>(radii.size()));
  c.radius_value = c.radius;
  if (!equal) c.radii = std::move(radii);
  check_derived(p, "radius", c.radius_value, "the mean of particles.radii");
}

// With particles.from the file gives the radii: particles.radius defaults to the radius the file
// records (its reference radius; else the mean of its radii) and, if given, must equal it.
void resolve_file_radius(const Section& p, Context& c) {
  const case_file::ConfigurationSummary& s = c.file->summary;
  std::optional<double> file_radius = s.radius;
  if (!file_radius && !s.radii.empty()) file_radius = reference_radius(Json(radius_statistics(s.radii).mean));
  if (p.has("radius") && !p.user("radius").is_number())
    fail(p.path("radius"), "must be a number with particles.from (the file gives the radii)", p.user("radius"));
  c.radius = schema::positive(p.value_or("radius", Json(file_radius.value_or(0.5))), p.path("radius"));
  c.radius_value = c.radius;
  if (file_radius && !nearly_equal(*file_radius, c.radius))
    fail(p.path("radius"), "must equal the configuration's radius " + schema::format_number(*file_radius),
         Json(c.radius));
}

void resolve_sizes(const Section& p, Context& c) {
  if (c.scene == "shear" && p.has("from")) c.file = read_from_file(p);
  if (p.has("radii")) return resolve_explicit_radii(p, c);
  if (c.file) return resolve_file_radius(p, c);
  c.radius_value = resolve_radius(p.value_or("radius", Json(0.5)), "particles.radius");
  if (!c.radius_value.is_number() && c.scene != "shear")
    fail("particles.radius",
         "a size distribution needs scene shear (scene " + c.scene + " places its own bodies" +
             (c.scene == "squeeze" ? "; give their radii as particles.radii)" : ")"),
         p.user("radius"));
  c.radius = reference_radius(c.radius_value);
}

// ---- model ------------------------------------------------------------------------------------

// A direct force's parameters before validation: null (off), or the case's object merged into the
// default object (the law's switched-on parameters where the default is off). The law's own schema
// (engine/interactions/<law>.hpp) accepts the keys and validates the values.
Json force_object(const Section& model, const DirectLawSchema& law, const Context& c) {
  const Json& fallback = c.defaults["model"][law.name];
  if (!model.has(law.name)) return fallback;
  const Json& given = model.user(law.name);
  if (given.is_null()) return nullptr;
  if (!given.is_object()) fail(model.path(law.name), "must be an object or null", given);
  const Section check_keys(&given, model.path(law.name), law.keys);
  Json merged = fallback.is_null() ? c.templates[law.name] : fallback;
  merge_into(merged, given);
  return merged;
}

Json resolve_direct_force(const Section& model, const DirectLawSchema& law, const Context& c) {
  const Json o = force_object(model, law, c);
  if (o.is_null()) return nullptr;
  return law.resolve(o, model.path(law.name), {.preset = c.preset, .kind = c.kind, .radius = c.radius, .scene = c.scene});
}

std::vector<std::string_view> lubrication_choices(ParticleKind kind) {
  static const std::vector<std::string> spheres = lubrication_model_names(ParticleKind::sphere);
  static const std::vector<std::string> bubbles = lubrication_model_names(ParticleKind::bubble);
  const std::vector<std::string>& names = kind == ParticleKind::sphere ? spheres : bubbles;
  return {names.begin(), names.end()};
}

std::string coefficient_reason(const Context& c, const std::string& model, const std::string& far_field,
                               double xi_limit) {
  const std::string limit = schema::approximate(xi_limit) + " a";
  if (!c.bubble() && c.scene == "squeeze")
    return "the sphere squeeze coefficient of model " + model + " is <= 0 beyond " + limit;
  if (!c.bubble()) return "the sphere coefficients' ln(a/h) is <= 0 from h = a";
  if (model == "published") return "the published bubble squeeze coefficient is <= 0 beyond " + limit;
  return "the exact bubble squeeze coefficient with far_field " + far_field + " is <= 0 beyond " + limit;
}

// physics.md 4: no active coefficient may be <= 0 at any gap where it is evaluated.
void check_coefficient_signs(const Section& m, const Context& c, const std::string& model,
                             const std::string& far_field, double h_min, double h_cut, const Json& scene_params) {
  // Two bodies squeezed head on never slide, pump or twist: only a_sq counts there.
  const double xi_limit = c.scene == "squeeze" ? squeeze_xi_limit(c.kind, model, far_field)
                                               : lubrication_xi_limit(c.kind, model, far_field);
  const double limit = xi_limit * c.radius;
  const std::string why = coefficient_reason(c, model, far_field, xi_limit);
  schema::require_below(h_min, limit, m.path("h_min"), why, Json(h_min));
  if (c.scene == "squeeze") {
    // The bodies approach from the initial gap: larger gaps are never evaluated.
    const double initial_gap = scene_params["initial_gap"];
    if (initial_gap <= h_cut) {
      schema::require_below(initial_gap, limit, "scene_params.initial_gap", why, Json(initial_gap));
      return;
    }
  }
  schema::require_below(h_cut, limit, m.path("h_cut"), why, Json(h_cut));
}

// Erratum switches (physics.md 9): one term of a lubrication model in the other preset's form, so each
// erratum can be repaired (or made) on its own. A switch is resolved only where it departs from the
// model's own form: the same physics keeps one case_id, as epsilon 0 resolves to null.
void resolve_erratum_switches(const Section& m, const Context& c, const std::string& lubrication_model, Json& out) {
  const std::string lever =
      schema::choice(m.value_or("lever_arm", Json(own_lever_arm(lubrication_model))), m.path("lever_arm"),
                     {"midpoint", "contact"});
  if (lever != own_lever_arm(lubrication_model)) out["lever_arm"] = lever;
  for (const char* term : {"sphere_slide", "sphere_pump"}) {
    if (!m.has(term)) continue;
    if (c.bubble()) m.forbid(term, "applies to spheres only (bubbles have no slide or pump term)");
    if (lubrication_model == "lammps")
      m.forbid(term, "switches a term between the full and published models; lubrication lammps is stock LAMMPS as it is");
    const std::string form = schema::choice(m.user(term), m.path(term), {"full", "published"});
    if (form != lubrication_model) out[term] = form;
  }
}

Json resolve_model(const Section& m, const Context& c, const Json& scene_params) {
  const Json& d = c.defaults["model"];
  Json out = {{"preset", c.preset}};
  std::string lubrication_model;
  if (c.bubble()) {
    m.forbid("lubrication", "applies to spheres only (bubbles take model.bubble_squeeze)");
    lubrication_model = schema::choice(m.value_or("bubble_squeeze", d["bubble_squeeze"]), m.path("bubble_squeeze"),
                                       lubrication_choices(c.kind));
    out["bubble_squeeze"] = lubrication_model;
  } else {
    m.forbid("bubble_squeeze", "applies to bubbles only (spheres take model.lubrication)");
    lubrication_model = schema::choice(m.value_or("lubrication", d["lubrication"]), m.path("lubrication"),
                                       lubrication_choices(c.kind));
    out["lubrication"] = lubrication_model;
  }
  const Json& far_field_value = m.value_or("far_field", d["far_field"]);
  const std::string far_field = schema::choice(far_field_value, m.path("far_field"), {"rigid", "bubble", "none"});
  if (!c.bubble() && far_field == "bubble")
    fail(m.path("far_field"), "bubble is for bubbles only (it leaves sphere spins unresisted)", far_field_value);
  if (far_field == "none" && c.scene != "squeeze")
    fail(m.path("far_field"), "none is only allowed in scene squeeze (an isolated particle needs a drag)",
         far_field_value);
  resolve_erratum_switches(m, c, lubrication_model, out);
  out["far_field"] = far_field;
  out["gap_floor"] = schema::choice(m.value_or("gap_floor", d["gap_floor"]), m.path("gap_floor"), {"always", "overlap"});

  const double h_min = schema::positive(m.value_or("h_min", d["h_min"]), m.path("h_min"));
  const Json& h_cut_value = m.value_or("h_cut", d["h_cut"]);
  double h_cut = std::numeric_limits<double>::infinity();
  if (h_cut_value.is_null()) {
    if (c.scene != "squeeze") fail(m.path("h_cut"), "must be a number (null, no cutoff, only in scene squeeze)", h_cut_value);
  } else {
    h_cut = schema::positive(h_cut_value, m.path("h_cut"));
    schema::require_below(h_min, h_cut, m.path("h_min"), "model.h_cut", Json(h_min));
  }
  check_coefficient_signs(m, c, lubrication_model, far_field, h_min, h_cut, scene_params);
  out["h_min"] = h_min;
  out["h_cut"] = std::isinf(h_cut) ? Json(nullptr) : Json(h_cut);
  for (const DirectLawSchema& law : direct_law_schemas()) out[law.name] = resolve_direct_force(m, law, c);
  return out;
}

// ---- flow, run, solver, output, scene_params -----------------------------------------------------

Json resolve_flow(const Section& f, const Context& c) {
  const Json& d = c.defaults["flow"];
  const Json& rate_value = f.value_or("shear_rate", d["shear_rate"]);
  const double shear_rate = schema::non_negative(rate_value, f.path("shear_rate"));
  if (c.scene == "shear" && shear_rate == 0) fail(f.path("shear_rate"), "must be > 0 in scene shear", rate_value);
  if (c.scene != "shear" && shear_rate != 0)
    fail(f.path("shear_rate"), "must be 0 in scene " + c.scene + " (it imposes no shear)", rate_value);
  return {{"shear_rate", shear_rate}, {"viscosity", schema::positive(f.value_or("viscosity", d["viscosity"]), f.path("viscosity"))}};
}

// A run by strain takes strain / (shear_rate dt) steps; counted in 64 bits, so more than
// max_run_steps is refused before it could overflow (it would run 0 steps and blame steady_from).
void check_step_count(const Json& resolved, const Section& top) {
  const Json& run = resolved["run"];
  if (!run.contains("strain")) return;
  const double steps = run["strain"].get<double>() / (resolved["flow"]["shear_rate"].get<double>() * run["dt"].get<double>());
  if (!(steps <= static_cast<double>(max_run_steps))) {
    const std::string path = top.has("run") ? "run.dt" : "run";
    schema::fail(path, "run.strain / (flow.shear_rate run.dt) must be at most " + schema::approximate(static_cast<double>(max_run_steps)) +
                           " steps (got " + schema::approximate(steps) + ")");
  }
}

Json resolve_run(const Section& r, const Context& c) {
  const Json& d = c.defaults["run"];
  Json out;
  out["dt"] = schema::positive(r.value_or("dt", d["dt"]), r.path("dt"));
  out["integrator"] = schema::choice(r.value_or("integrator", d["integrator"]), r.path("integrator"),
                                     {"euler", "midpoint", "inertial"});
  out["sample_every"] = schema::integer(r.value_or("sample_every", d["sample_every"]), r.path("sample_every"), 1, int_max);
  out["density"] = schema::positive(r.value_or("density", d["density"]), r.path("density"));
  const Json& overlap_value = r.value_or("max_overlap_distance", d["max_overlap_distance"]);
  const double max_overlap = schema::non_negative(overlap_value, r.path("max_overlap_distance"));
  schema::require_below(max_overlap, 2 * c.radius, r.path("max_overlap_distance"), "a centre distance below d = 2a; 0: never",
                        overlap_value);
  out["max_overlap_distance"] = max_overlap;
  if (!scene_runs_by_strain(c.scene)) {
    const std::string why = "does not apply to scene " + c.scene + " (its run ends by scene_params)";
    for (const char* key : {"strain", "steady_from", "block_strain"}) r.forbid(key, why);
    return out;
  }
  const double strain = schema::positive(r.value_or("strain", d["strain"]), r.path("strain"));
  const Json steady_default = tidy_default(0.2 * strain);
  const Json& steady_value = r.value_or("steady_from", steady_default);
  const double steady_from = schema::non_negative(steady_value, r.path("steady_from"));
  schema::require_below(steady_from, strain, r.path("steady_from"), "run.strain", steady_value);
  out["strain"] = strain;
  out["steady_from"] = steady_from;
  out["block_strain"] = schema::positive(r.value_or("block_strain", d["block_strain"]), r.path("block_strain"));
  return out;
}

// preconditioner, predictor and block_precision enter the resolved case only away from their
// defaults: cases that do not choose them keep the case_id they had before the keys existed.
// Float pair blocks leave a residual floor of about 3e-8 (bench/README.md): the solver reaches
// tolerances down to 1e-6 with a margin (engine/dynamics/block_matrix.hpp), not below.
Json resolve_solver(const Section& s, const Context& c) {
  const Json& d = c.defaults["solver"];
  Json out = {{"tolerance", schema::open_interval(s.value_or("tolerance", d["tolerance"]), s.path("tolerance"), 0, 1)},
              {"max_iterations", schema::integer(s.value_or("max_iterations", d["max_iterations"]), s.path("max_iterations"), 1, int_max)}};
  const SolverSpec defaults;
  if (s.has("preconditioner")) {
    const std::string kind = schema::choice(s.user("preconditioner"), s.path("preconditioner"), {"block_jacobi", "ssor"});
    if (kind != defaults.preconditioner) out["preconditioner"] = kind;
  }
  if (s.has("predictor")) {
    const std::string kind = schema::choice(s.user("predictor"), s.path("predictor"), {"previous", "latest", "linear"});
    if (kind != defaults.predictor) out["predictor"] = kind;
  }
  if (s.has("block_precision")) {
    const std::string kind = schema::choice(s.user("block_precision"), s.path("block_precision"), {"double", "float"});
    const double tolerance = out["tolerance"];
    if (kind == "float" && tolerance < single_precision_minimum_tolerance)
      throw CaseError(s.path("block_precision"), block_precision_refusal(tolerance));
    if (kind != defaults.block_precision) out["block_precision"] = kind;
  }
  return out;
}

Json resolve_output(const Section& o, const Context& c) {
  const Json& d = c.defaults["output"];
  return {{"trajectory_every", schema::integer(o.value_or("trajectory_every", d["trajectory_every"]), o.path("trajectory_every"), 0, int_max)},
          {"checkpoint_every", schema::integer(o.value_or("checkpoint_every", d["checkpoint_every"]), o.path("checkpoint_every"), 0, int_max)}};
}

Json optional_duration(const Section& s, const Json& fallback) {
  const Json& value = s.value_or("duration", fallback);
  return value.is_null() ? Json(nullptr) : Json(schema::positive(value, s.path("duration")));
}

Json resolve_scene_params(const Json* user, const Context& c) {
  const Json& d = c.defaults["scene_params"];
  if (c.scene == "shear") {
    const Section s(user, "scene_params", {});  // checks the type
    if (user != nullptr && user->is_object() && !user->empty())
      fail("scene_params." + user->begin().key(), "unknown key (scene shear takes no scene_params)");
    return Json::object();
  }
  if (c.scene == "push") {
    const Section s(user, "scene_params", {"force", "duration"});
    return {{"force", schema::positive(s.value_or("force", d["force"]), s.path("force"))},
            {"duration", optional_duration(s, d["duration"])}};
  }
  const Section s(user, "scene_params", {"force", "initial_gap", "duration", "end_gap"});
  Json out = {{"force", schema::positive(s.value_or("force", d["force"]), s.path("force"))},
              {"initial_gap", schema::positive(s.value_or("initial_gap", d["initial_gap"]), s.path("initial_gap"))},
              {"duration", optional_duration(s, d["duration"])}};
  if (c.bubble()) {
    s.forbid("end_gap", "applies to spheres only (bubbles run to contact or scene_params.duration)");
    return out;
  }
  const Json& end_value = s.value_or("end_gap", d["end_gap"]);
  const double end_gap = schema::positive(end_value, s.path("end_gap"));
  schema::require_below(end_gap, out["initial_gap"], s.path("end_gap"), "scene_params.initial_gap", end_value);
  out["end_gap"] = end_gap;
  return out;
}

// A squeezed bubble pair ends at contact; a direct force can hold it apart for ever.
void check_squeeze_has_an_end(const Json& resolved, const Context& c) {
  if (c.scene != "squeeze" || !c.bubble() || !resolved["scene_params"]["duration"].is_null()) return;
  const Json& m = resolved["model"];
  const auto& laws = direct_law_schemas();
  if (std::any_of(laws.begin(), laws.end(), [&](const DirectLawSchema& law) { return !m[law.name].is_null(); }))
    fail("scene_params.duration", "required for bubbles in scene squeeze when a direct force is on (the run has no other end)");
}

// The keys of `model`: the model's own and one per direct force law.
std::vector<std::string> model_keys() {
  std::vector<std::string> keys = {"preset",      "lubrication", "bubble_squeeze", "lever_arm", "sphere_slide",
                                   "sphere_pump", "far_field",   "h_min",          "h_cut",     "gap_floor"};
  for (const DirectLawSchema& law : direct_law_schemas()) keys.push_back(law.name);
  return keys;
}

const Json* section_value(const Section& top, const std::string& key) {
  return top.has(key) ? &top.user(key) : nullptr;
}

}  // namespace

Json resolve_case(const Json& user_case) {
  if (!user_case.is_object()) fail("case", "must be a JSON object", user_case);
  const Section top(&user_case, "",
                    {"scene", "seed", "particles", "model", "flow", "run", "solver", "output", "scene_params"});
  if (!top.has("scene")) fail("scene", "required (one of shear, squeeze, push)");
  if (!top.has("particles")) fail("particles", "required (at least particles.kind)");

  Context c;
  c.scene = schema::choice(top.user("scene"), "scene", {"shear", "squeeze", "push"});
  const Section particles(&top.user("particles"), "particles",
                          {"kind", "radius", "radii", "phi", "count", "box", "replicate", "from", "from_hash",
                           "positions", "box_lengths"});
  if (!particles.has("kind")) fail("particles.kind", "required (one of bubble, sphere)");
  c.kind = schema::choice(particles.user("kind"), "particles.kind", {"bubble", "sphere"}) == "bubble"
               ? ParticleKind::bubble
               : ParticleKind::sphere;
  resolve_sizes(particles, c);
  const Section model(section_value(top, "model"), "model", model_keys());
  c.preset = schema::choice(model.value_or("preset", Json("corrected")), "model.preset", {"corrected", "published"});
  c.defaults = preset_defaults(c.preset, c.kind, c.radius);
  merge_into(c.defaults, scene_defaults(c.scene, c.kind, c.radius));
  c.templates = direct_force_templates(c.preset, c.kind, c.radius);

  Json resolved;
  resolved["scene"] = c.scene;
  resolved["seed"] = schema::integer(top.value_or("seed", c.defaults["seed"]), "seed", 0,
                                     std::numeric_limits<std::int64_t>::max());
  c.seed = resolved["seed"].get<std::uint64_t>();  // a size distribution's radii are drawn with it
  resolved["particles"] = resolve_particles(particles, c);
  resolved["flow"] = resolve_flow(Section(section_value(top, "flow"), "flow", {"shear_rate", "viscosity"}), c);
  resolved["run"] = resolve_run(Section(section_value(top, "run"), "run",
                                        {"dt", "strain", "integrator", "sample_every", "steady_from", "block_strain",
                                         "density", "max_overlap_distance"}),
                                c);
  check_step_count(resolved, top);
  resolved["solver"] = resolve_solver(Section(section_value(top, "solver"), "solver", {"tolerance", "max_iterations", "preconditioner", "predictor", "block_precision"}), c);
  resolved["output"] = resolve_output(
      Section(section_value(top, "output"), "output", {"trajectory_every", "checkpoint_every"}), c);
  resolved["scene_params"] = resolve_scene_params(section_value(top, "scene_params"), c);
  resolved["model"] = resolve_model(model, c, resolved["scene_params"]);
  check_squeeze_has_an_end(resolved, c);
  return resolved;
}

}  // namespace froth
