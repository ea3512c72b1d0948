#include "sweep/campaign.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <sstream>

#include "engine/case/case.hpp"
#include "sweep/tradeoff.hpp"

namespace froth::sweep {
namespace {

const std::set<std::string> campaign_keys = {"name", "description", "base", "sweeps", "replicas", "fit", "reference"};

std::string quoted(const std::string& key) { return "[\"" + key + "\"]"; }

std::vector<std::string> split_path(const std::string& dotted) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = dotted.find('.', start);
    parts.push_back(dotted.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

// True when `path` is `prefix` or lies inside it (component-wise: `model.lj` is not in `model.l`).
bool path_within(const std::string& path, const std::string& prefix) {
  return path == prefix || (path.size() > prefix.size() && path.compare(0, prefix.size(), prefix) == 0 &&
                            path[prefix.size()] == '.');
}

void merge_into(Json& target, const Json& value) {
  if (!target.is_object() || !value.is_object()) {
    target = value;
    return;
  }
  for (const auto& [key, item] : value.items()) merge_into(target[key], item);
}

std::vector<SweepAxis> parse_sweep(const Json& entry, const std::string& where) {
  if (!entry.is_object()) throw CampaignError(where, "must be an object of \"dotted.path\": [values]");
  std::vector<SweepAxis> axes;
  for (const auto& [path, values] : entry.items()) {
    const std::string at = where + quoted(path);
    if (path.empty() || path.front() == '.' || path.back() == '.' || path.find("..") != std::string::npos)
      throw CampaignError(at, "not a dotted path into the case");
    if (!values.is_array() || values.empty())
      throw CampaignError(at, "must be a non-empty array of values");
    axes.push_back({path, std::vector<Json>(values.begin(), values.end())});
  }
  return axes;
}

// The next combination, last axis fastest; false after the last one.
bool advance(std::vector<int>& odometer, const std::vector<SweepAxis>& axes) {
  for (std::size_t axis = axes.size(); axis-- > 0;) {
    if (++odometer[axis] < static_cast<int>(axes[axis].values.size())) return true;
    odometer[axis] = 0;
  }
  return false;
}

std::string describe_choices(const ExpandedCase& expanded, const Campaign& campaign) {
  std::ostringstream text;
  text << "sweeps[" << expanded.sweep_index << "]";
  const auto& axes = campaign.sweeps[static_cast<std::size_t>(expanded.sweep_index)];
  const char* separator = ": ";
  for (std::size_t axis = 0; axis < expanded.choices.size(); ++axis) {
    text << separator << expanded.choices[axis].path << "="
         << axes[axis].values[static_cast<std::size_t>(expanded.choices[axis].value_index)].dump();
    separator = ", ";
  }
  if (expanded.replica > 0) text << separator << "replica " << expanded.replica;
  return text.str();
}

bool is_dotted_path(const std::string& path) {
  return !path.empty() && path.front() != '.' && path.back() != '.' && path.find("..") == std::string::npos;
}

// "reference": {"system": [paths], "sweeps": [0, 1, ...]}: the leading entries hold the references,
// so a knob setting equal to a reference is recorded (deduplicated) as the reference.
ReferenceSpec parse_reference(const Json& block, const std::vector<std::vector<SweepAxis>>& sweeps) {
  if (!block.is_object())
    throw CampaignError("reference", "must be an object {\"system\": [paths], \"sweeps\": [0, ...]}");
  for (const auto& [key, value] : block.items())
    if (key != "system" && key != "sweeps") throw CampaignError("reference." + key, "unknown key (expected system, sweeps)");
  ReferenceSpec spec;
  const Json* system = block.contains("system") ? &block["system"] : nullptr;
  if (!system || !system->is_array() || system->empty())
    throw CampaignError("reference.system", "required: a non-empty array of dotted paths, e.g. [\"particles.kind\", \"particles.phi\"]");
  for (std::size_t i = 0; i < system->size(); ++i) {
    const Json& path = (*system)[i];
    const std::string at = "reference.system[" + std::to_string(i) + "]";
    if (!path.is_string() || !is_dotted_path(path.get<std::string>())) throw CampaignError(at, "not a dotted path into the case");
    if (std::find(spec.system.begin(), spec.system.end(), path.get<std::string>()) != spec.system.end())
      throw CampaignError(at, "repeated");
    spec.system.push_back(path);
  }
  const Json* entries = block.contains("sweeps") ? &block["sweeps"] : nullptr;
  if (!entries || !entries->is_array() || entries->empty())
    throw CampaignError("reference.sweeps", "required: the indices of the sweep entries holding the reference cases, e.g. [0]");
  for (std::size_t i = 0; i < entries->size(); ++i) {
    const Json& index = (*entries)[i];
    if (!index.is_number_integer() || index.get<std::int64_t>() != static_cast<std::int64_t>(i))
      throw CampaignError("reference.sweeps[" + std::to_string(i) + "]",
                          "the reference entries must be the first entries of sweeps, in order (expected " +
                              std::to_string(i) + ", got " + index.dump() + ")");
  }
  spec.sweeps = static_cast<int>(entries->size());
  if (spec.sweeps >= static_cast<int>(sweeps.size()))
    throw CampaignError("reference.sweeps", "leaves no sweep entry to vary a knob");
  for (std::size_t entry = static_cast<std::size_t>(spec.sweeps); entry < sweeps.size(); ++entry) {
    const bool varies_a_knob = std::any_of(sweeps[entry].begin(), sweeps[entry].end(), [&](const SweepAxis& axis) {
      return std::find(spec.system.begin(), spec.system.end(), axis.path) == spec.system.end();
    });
    if (!varies_a_knob)
      throw CampaignError("sweeps[" + std::to_string(entry) + "]",
                          "varies no knob: every axis is a reference.system path (a reference case belongs in the reference entries)");
  }
  return spec;
}

// Before anything runs: every system the cases form must find its one reference case.
void check_reference_fits(const Campaign& campaign, const std::vector<ResolvedCase>& cases) {
  std::vector<db::CaseOutcome> outcomes;
  for (const ResolvedCase& c : cases) {
    db::CaseOutcome outcome;
    outcome.case_id = c.case_id;
    outcome.user_case = c.expanded.user_case;
    outcome.resolved = c.resolved;
    outcome.sweep_index = c.expanded.sweep_index;
    outcome.replica = c.expanded.replica;
    outcomes.push_back(std::move(outcome));
  }
  try {
    build_tradeoff(campaign, outcomes);
  } catch (const ReferenceError& error) {
    throw CampaignError("reference", error.what());
  }
}

// Campaign names become file, Slurm script and job names: no separators, spaces or leading dots.
void check_campaign_name(const std::string& name) {
  const auto allowed = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'; };
  const bool ok = name.size() <= 100 && std::isalnum(static_cast<unsigned char>(name.front())) &&
                  std::all_of(name.begin(), name.end(), allowed);
  if (!ok)
    throw CampaignError("name", "must be 1 to 100 letters, digits, '-', '_' or '.', starting with a letter or digit "
                                "(it names files and cluster jobs) (got " + Json(name).dump() + ")");
}

// Before anything is allocated: the expansion's size, counted without overflow.
void check_case_count(const Campaign& campaign) {
  std::int64_t total = 0;
  for (std::size_t index = 0; index < campaign.sweeps.size(); ++index) {
    std::int64_t product = campaign.replicas;
    for (const auto& axis : campaign.sweeps[index]) {
      product *= static_cast<std::int64_t>(axis.values.size());
      if (product > max_campaign_cases) break;
    }
    total += product;
    if (total > max_campaign_cases)
      throw CampaignError(index == 0 ? "sweeps" : "sweeps[" + std::to_string(index) + "]",
                          "the campaign expands to more than " + std::to_string(max_campaign_cases) +
                              " cases (values per axis multiply, times replicas); split it into several campaigns");
  }
}

}  // namespace

const Json* find_at_path(const Json& root, const std::string& dotted) {
  const Json* node = &root;
  for (const std::string& key : split_path(dotted)) {
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &(*node)[key];
  }
  return node;
}

void apply_at_path(Json& target, const std::string& dotted, const Json& value) {
  Json* node = &target;
  for (const std::string& key : split_path(dotted)) {
    if (!node->is_object()) *node = Json::object();
    node = &(*node)[key];
  }
  merge_into(*node, value);
}

Campaign parse_campaign(const Json& definition) {
  if (!definition.is_object()) throw CampaignError("", "a campaign is a JSON object");
  for (const auto& [key, value] : definition.items())
    if (!campaign_keys.contains(key))
      throw CampaignError(key, "unknown key (expected name, description, base, sweeps, replicas, fit, reference)");
  Campaign campaign;
  campaign.definition = definition;
  if (!definition.contains("name") || !definition["name"].is_string() ||
      definition["name"].get<std::string>().empty())
    throw CampaignError("name", "required: a non-empty string naming the campaign");
  campaign.name = definition["name"];
  check_campaign_name(campaign.name);
  if (definition.contains("description")) {
    if (!definition["description"].is_string()) throw CampaignError("description", "must be a string");
    campaign.description = definition["description"];
  }
  if (definition.contains("base")) {
    if (!definition["base"].is_object()) throw CampaignError("base", "must be an object (a case)");
    campaign.base = definition["base"];
  }
  if (definition.contains("sweeps")) {
    const Json& sweeps = definition["sweeps"];
    if (!sweeps.is_array() || sweeps.empty()) throw CampaignError("sweeps", "must be a non-empty array");
    for (std::size_t index = 0; index < sweeps.size(); ++index)
      campaign.sweeps.push_back(parse_sweep(sweeps[index], "sweeps[" + std::to_string(index) + "]"));
  } else {
    campaign.sweeps.push_back({});  // the base case alone
  }
  if (definition.contains("replicas")) {
    const Json& replicas = definition["replicas"];
    if (!replicas.is_number_integer() || replicas.get<std::int64_t>() < 1 ||
        replicas.get<std::int64_t>() > max_campaign_cases)
      throw CampaignError("replicas", "must be an integer in [1, " + std::to_string(max_campaign_cases) +
                                          "] (got " + replicas.dump() + ")");
    campaign.replicas = replicas.get<int>();
  }
  if (definition.contains("fit")) {
    const Json& fit = definition["fit"];
    if (!fit.is_object()) throw CampaignError("fit", "must be an object {\"x\": \"dotted.path\"}");
    for (const auto& [key, value] : fit.items())
      if (key != "x") throw CampaignError("fit." + key, "unknown key (expected x)");
    if (!fit.contains("x") || !fit["x"].is_string() || fit["x"].get<std::string>().empty())
      throw CampaignError("fit.x", "required: the dotted path of the abscissa, e.g. \"particles.phi\"");
    campaign.fit_x = fit["x"];
  }
  if (definition.contains("reference")) campaign.reference = parse_reference(definition["reference"], campaign.sweeps);
  check_case_count(campaign);
  return campaign;
}

std::vector<ExpandedCase> expand_campaign(const Campaign& campaign) {
  std::vector<ExpandedCase> cases;
  for (std::size_t sweep = 0; sweep < campaign.sweeps.size(); ++sweep) {
    const auto& axes = campaign.sweeps[sweep];
    std::vector<int> odometer(axes.size(), 0);
    while (true) {
      ExpandedCase expanded;
      expanded.user_case = campaign.base;
      expanded.sweep_index = static_cast<int>(sweep);
      for (std::size_t axis = 0; axis < axes.size(); ++axis) {
        apply_at_path(expanded.user_case, axes[axis].path,
                      axes[axis].values[static_cast<std::size_t>(odometer[axis])]);
        expanded.choices.push_back({axes[axis].path, odometer[axis]});
      }
      for (int replica = 0; replica < campaign.replicas; ++replica) {
        expanded.replica = replica;
        cases.push_back(expanded);
      }
      if (!advance(odometer, axes)) break;
    }
  }
  return cases;
}

std::string campaign_path_of(const ExpandedCase& expanded, const Campaign& campaign,
                             const std::string& case_path) {
  const std::string where = "sweeps[" + std::to_string(expanded.sweep_index) + "]";
  // The deepest axis containing the path owns the error (later axes win ties: they were applied last).
  const AxisChoice* owner = nullptr;
  for (const AxisChoice& choice : expanded.choices)
    if (path_within(case_path, choice.path) && (!owner || choice.path.size() >= owner->path.size()))
      owner = &choice;
  if (owner)
    return where + quoted(owner->path) + "[" + std::to_string(owner->value_index) + "]" +
           case_path.substr(owner->path.size());
  if (case_path == "seed" && expanded.replica > 0) return "replicas (seed of replica " +
                                                         std::to_string(expanded.replica) + ")";
  std::string path = case_path.empty() ? "base" : "base." + case_path;
  if (!expanded.choices.empty() || expanded.replica > 0)
    path += " (in the case from " + describe_choices(expanded, campaign) + ")";
  return path;
}

namespace {

// fit.x must name a number of the cases (as the curves read it, sweep/curves.cpp), else the fit
// table would be empty without a word.
void check_fit_path(const std::string& path, const std::vector<ResolvedCase>& cases) {
  for (const ResolvedCase& c : cases)
    for (const Json* value : {find_at_path(c.resolved, path), find_at_path(c.expanded.user_case, path)})
      if (value && value->is_number()) return;
  throw CampaignError("fit.x", "names no number of any case (got \"" + path +
                                   "\"); give the dotted path of a swept or resolved number, e.g. \"particles.phi\"");
}

}  // namespace

std::vector<ResolvedCase> expand_and_resolve(const Campaign& campaign, const CaseResolver& resolver) {
  std::vector<ResolvedCase> resolved_cases;
  // One line per distinct (path, reason), naming the first case that hit it and how many did.
  std::vector<std::string> errors;
  std::map<std::string, std::pair<std::size_t, int>> seen_errors;  // key -> (line, cases)
  std::set<std::string> seen_ids;
  auto report = [&](const std::string& key, const std::string& message) {
    auto [slot, fresh] = seen_errors.emplace(key, std::make_pair(errors.size(), 0));
    if (fresh) errors.push_back(message);
    ++slot->second.second;
  };
  Json first_replica_resolved;
  for (ExpandedCase& expanded : expand_campaign(campaign)) {
    try {
      if (expanded.replica > 0) {
        if (first_replica_resolved.is_null()) continue;  // replica 0 was invalid: reported once
        const Json* seed = find_at_path(first_replica_resolved, "seed");
        if (!seed || !seed->is_number_integer())
          throw CampaignError("replicas", "the resolved case has no integer seed to vary");
        expanded.user_case["seed"] = seed->get<std::int64_t>() + expanded.replica;
      }
      Json resolved = resolver.resolve(expanded.user_case);
      if (expanded.replica == 0) first_replica_resolved = resolved;
      std::string id = resolver.case_id(resolved);
      if (!seen_ids.insert(id).second) continue;  // the same case twice: one computation
      resolved_cases.push_back({std::move(expanded), std::move(resolved), std::move(id)});
    } catch (const CaseError& error) {
      if (expanded.replica == 0) first_replica_resolved = nullptr;
      const std::string message = error.what();
      const std::string reason = message.substr(std::min(message.size(), error.path().size() + 2));
      const std::string path = campaign_path_of(expanded, campaign, error.path());
      report(path.substr(0, path.find(" (in the case")) + ": " + reason, path + ": " + reason);
    } catch (const CampaignError& error) {
      report(error.what(), error.what());
    }
  }
  if (!errors.empty()) {
    std::string all;
    for (const auto& [key, seen] : seen_errors)
      if (seen.second > 1) errors[seen.first] += " [" + std::to_string(seen.second) + " cases]";
    for (const std::string& error : errors) all += (all.empty() ? "" : "\n") + error;
    throw CampaignError("", all);
  }
  if (campaign.reference) check_reference_fits(campaign, resolved_cases);
  if (campaign.fit_x) check_fit_path(*campaign.fit_x, resolved_cases);
  return resolved_cases;
}

}  // namespace froth::sweep
