#include "sweep/tradeoff.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "sweep/curves.hpp"

namespace froth::sweep {
namespace {

std::string value_text(const Json* value) {
  if (!value) return "—";
  if (value->is_string()) return value->get<std::string>();
  return value->dump();
}

std::string last_component(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

bool is_system_path(const ReferenceSpec& spec, const std::string& path) {
  return std::find(spec.system.begin(), spec.system.end(), path) != spec.system.end();
}

std::vector<const SweepAxis*> knob_axes(const Campaign& campaign, int sweep_index) {
  std::vector<const SweepAxis*> axes;
  for (const SweepAxis& axis : campaign.sweeps[static_cast<std::size_t>(sweep_index)])
    if (!is_system_path(*campaign.reference, axis.path)) axes.push_back(&axis);
  return axes;
}

bool all_objects(const SweepAxis& axis) {
  return std::all_of(axis.values.begin(), axis.values.end(), [](const Json& v) { return v.is_object(); });
}

// The keys an object-valued axis sets (flattened below its path).
std::set<std::string> object_leaves(const SweepAxis& axis) {
  std::set<std::string> leaves;
  for (const Json& value : axis.values)
    for (const auto& [leaf, item] : flatten(value)) leaves.insert(leaf);
  return leaves;
}

// `particles.count`; an object-valued axis names the keys it sets: `run.{density,integrator}`.
std::string knob_name(const std::vector<const SweepAxis*>& axes) {
  std::string name;
  for (const SweepAxis* axis : axes) {
    if (!name.empty()) name += " x ";
    name += axis->path;
    if (!all_objects(*axis)) continue;
    std::string keys;
    for (const std::string& leaf : object_leaves(*axis)) keys += (keys.empty() ? "" : ",") + leaf;
    name += ".{" + keys + "}";
  }
  return name;
}

// The knob's value(s) as resolved in this case. An object-valued axis shows the keys its values set.
std::string setting_label(const Json& resolved, const std::vector<const SweepAxis*>& axes) {
  std::string label;
  for (const SweepAxis* axis : axes) {
    std::string part;
    if (all_objects(*axis)) {
      for (const std::string& leaf : object_leaves(*axis)) {
        if (!part.empty()) part += ' ';
        part += leaf + "=" + value_text(find_at_path(resolved, axis->path + "." + leaf));
      }
    } else {
      part = value_text(find_at_path(resolved, axis->path));
    }
    if (!label.empty()) label += ", ";
    label += part;
  }
  return label;
}

// Numeric sort key of a one-axis scalar knob, else none.
std::optional<double> numeric_value(const Json& resolved, const std::vector<const SweepAxis*>& axes) {
  if (axes.size() != 1 || all_objects(*axes.front())) return std::nullopt;
  const Json* value = find_at_path(resolved, axes.front()->path);
  if (!value || !value->is_number()) return std::nullopt;
  return value->get<double>();
}

std::string system_label(const Json& values) {
  std::string label;
  for (const auto& [path, value] : values.items()) {
    if (!label.empty()) label += ' ';
    label += value.is_string() ? value.get<std::string>() : last_component(path) + "=" + value.dump();
  }
  return label;
}

// One setting: the replicas of one case (the resolved case without its seed).
struct Group {
  std::string identity;
  std::vector<const db::CaseOutcome*> members;
};

void add_to_groups(std::vector<Group>& groups, const db::CaseOutcome& outcome) {
  Json identity = outcome.resolved;
  if (identity.is_object()) identity.erase("seed");
  const std::string key = identity.dump();
  auto found = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return g.identity == key; });
  if (found == groups.end()) {
    groups.push_back({key, {}});
    found = groups.end() - 1;
  }
  found->members.push_back(&outcome);
}

struct KnobGroups {
  std::string name;
  int sweep_index = 0;  // the first entry of this knob in the system (its axes label the settings)
  std::vector<Group> settings;
};

struct SystemGroups {
  Json values;
  std::vector<Group> references;
  std::vector<KnobGroups> knobs;
};

std::string reference_entries(const ReferenceSpec& spec) {
  return spec.sweeps == 1 ? "sweeps[0]" : "sweeps[0.." + std::to_string(spec.sweeps - 1) + "]";
}

Json system_values(const ReferenceSpec& spec, const db::CaseOutcome& outcome) {
  Json values = Json::object();
  for (const std::string& path : spec.system) {
    const Json* value = find_at_path(outcome.resolved, path);
    if (!value)
      throw ReferenceError("reference.system: `" + path + "` is not a key of the resolved case " + outcome.case_id +
                           " (from sweeps[" + std::to_string(outcome.sweep_index) + "])");
    values[path] = *value;
  }
  return values;
}

std::vector<SystemGroups> group_by_system(const Campaign& campaign, const std::vector<db::CaseOutcome>& outcomes) {
  const ReferenceSpec& spec = *campaign.reference;
  std::vector<SystemGroups> systems;
  for (const db::CaseOutcome& outcome : outcomes) {
    if (outcome.sweep_index < 0 || outcome.sweep_index >= static_cast<int>(campaign.sweeps.size()))
      throw ReferenceError("case " + outcome.case_id + " comes from sweeps[" + std::to_string(outcome.sweep_index) +
                           "], which the campaign does not have");
    Json values = system_values(spec, outcome);
    auto system = std::find_if(systems.begin(), systems.end(), [&](const SystemGroups& s) { return s.values == values; });
    if (system == systems.end()) {
      systems.push_back({values, {}, {}});
      system = systems.end() - 1;
    }
    if (outcome.sweep_index < spec.sweeps) {
      add_to_groups(system->references, outcome);
      continue;
    }
    const std::string name = knob_name(knob_axes(campaign, outcome.sweep_index));
    auto knob = std::find_if(system->knobs.begin(), system->knobs.end(), [&](const KnobGroups& k) { return k.name == name; });
    if (knob == system->knobs.end()) {
      system->knobs.push_back({name, outcome.sweep_index, {}});
      knob = system->knobs.end() - 1;
    }
    add_to_groups(knob->settings, outcome);
  }
  for (const SystemGroups& system : systems) {
    if (system.references.empty())
      throw ReferenceError("system " + system_label(system.values) + " has no reference case: the reference entries " +
                           reference_entries(spec) + " give none with " + system.values.dump());
    if (system.references.size() > 1)
      throw ReferenceError("system " + system_label(system.values) + " has " + std::to_string(system.references.size()) +
                           " different reference cases in " + reference_entries(spec) +
                           ": the reference entries must give one case (and its replicas) per system");
  }
  return systems;
}

TradeoffSetting make_setting(const Group& group, const std::vector<const SweepAxis*>& axes, bool is_reference) {
  TradeoffSetting setting;
  setting.label = setting_label(group.members.front()->resolved, axes);
  setting.is_reference = is_reference;
  setting.mean = combine_replicas(group.members);
  return setting;
}

void compare(TradeoffSetting& setting, const ReplicaMean& reference, const AgreementRule& rule) {
  if (setting.mean.status != SettingStatus::done || reference.status != SettingStatus::done) return;
  if (setting.is_reference) {
    setting.agreement = Agreement{0, 0, std::nullopt, std::nullopt, rule.relative_tolerance * std::abs(*reference.eta_r), true};
  } else {
    setting.agreement =
        compare_to_reference(*setting.mean.eta_r, setting.mean.eta_r_stderr, *reference.eta_r, reference.eta_r_stderr, rule);
  }
  if (setting.mean.cpu_seconds && reference.cpu_seconds && *reference.cpu_seconds > 0)
    setting.cost_vs_reference = *setting.mean.cpu_seconds / *reference.cpu_seconds;
}

}  // namespace

std::string to_string(SettingStatus status) {
  switch (status) {
    case SettingStatus::done: return "done";
    case SettingStatus::pending: return "pending";
    case SettingStatus::failed: return "failed";
  }
  return "pending";
}

ReplicaMean combine_replicas(const std::vector<const db::CaseOutcome*>& replicas) {
  ReplicaMean mean;
  mean.replicas = static_cast<int>(replicas.size());
  std::vector<const db::CaseOutcome*> done;
  for (const db::CaseOutcome* replica : replicas) {
    const bool finished = replica->status == db::CaseStatus::done;
    if (replica->status == db::CaseStatus::failed || (finished && !replica->eta_r)) {
      ++mean.replicas_failed;
      if (!mean.error) mean.error = replica->error.value_or(finished ? "no finite eta_r" : "failed");
    } else if (finished) {
      done.push_back(replica);
    }
  }
  mean.replicas_done = static_cast<int>(done.size());
  if (mean.replicas_failed > 0) mean.status = SettingStatus::failed;
  else if (done.empty() || mean.replicas_done < mean.replicas) mean.status = SettingStatus::pending;
  else mean.status = SettingStatus::done;
  if (mean.status != SettingStatus::done) return mean;  // never a number for an incomplete setting

  const double n = static_cast<double>(done.size());
  auto mean_of = [&](auto field) -> std::optional<double> {
    double sum = 0;
    for (const db::CaseOutcome* replica : done) {
      const std::optional<double> value = field(*replica);
      if (!value) return std::nullopt;
      sum += *value;
    }
    return sum / n;
  };
  mean.eta_r = mean_of([](const db::CaseOutcome& c) { return c.eta_r; });
  // Two estimates of the mean's error: the replicas' scatter (honest about seeds, but itself
  // uncertain with 2-3 replicas) and the runs' own block errors propagated (blind to seeds). The
  // larger is reported, so neither optimism wins.
  std::optional<double> scatter, propagated;
  if (done.size() >= 2) {
    double squares = 0;
    for (const db::CaseOutcome* replica : done) squares += std::pow(*replica->eta_r - *mean.eta_r, 2);
    scatter = std::sqrt(squares / (n - 1) / n);
  }
  const bool every_stderr = std::all_of(done.begin(), done.end(), [](const db::CaseOutcome* c) { return c->eta_r_stderr.has_value(); });
  if (every_stderr) {
    double squares = 0;
    for (const db::CaseOutcome* replica : done) squares += std::pow(*replica->eta_r_stderr, 2);
    propagated = std::sqrt(squares) / n;
  }
  if (scatter && propagated) mean.eta_r_stderr = std::max(*scatter, *propagated);
  else mean.eta_r_stderr = scatter ? scatter : propagated;
  mean.cpu_seconds = mean_of([](const db::CaseOutcome& c) { return c.cpu_seconds; });
  mean.wall_seconds = mean_of([](const db::CaseOutcome& c) { return c.wall_seconds; });
  mean.steps = mean_of([](const db::CaseOutcome& c) { return c.steps; });
  mean.solver_iterations_mean = mean_of([](const db::CaseOutcome& c) { return c.solver_iterations_mean; });
  mean.solver_iterations_total = mean_of([](const db::CaseOutcome& c) { return c.solver_iterations_total; });
  return mean;
}

Agreement compare_to_reference(double eta_r, std::optional<double> stderr_value, double reference_eta_r,
                               std::optional<double> reference_stderr, const AgreementRule& rule) {
  Agreement agreement;
  agreement.difference = eta_r - reference_eta_r;
  agreement.difference_percent = 100 * agreement.difference / reference_eta_r;
  if (stderr_value && reference_stderr)
    agreement.combined_stderr = std::sqrt(*stderr_value * *stderr_value + *reference_stderr * *reference_stderr);
  if (agreement.combined_stderr && *agreement.combined_stderr > 0)
    agreement.difference_sigmas = agreement.difference / *agreement.combined_stderr;
  agreement.allowed = std::max(rule.relative_tolerance * std::abs(reference_eta_r),
                               rule.sigmas * agreement.combined_stderr.value_or(0));
  agreement.agrees = std::abs(agreement.difference) <= agreement.allowed;
  return agreement;
}

std::optional<std::size_t> cheapest_agreeing(const std::vector<TradeoffSetting>& settings) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < settings.size(); ++i) {
    const TradeoffSetting& s = settings[i];
    const bool agrees = s.agreement && s.agreement->agrees;
    if (s.mean.status != SettingStatus::done || !agrees || !s.mean.cpu_seconds) continue;
    if (!best || *s.mean.cpu_seconds < *settings[*best].mean.cpu_seconds) best = i;
  }
  return best;
}

std::vector<TradeoffSystem> build_tradeoff(const Campaign& campaign, const std::vector<db::CaseOutcome>& outcomes,
                                           const AgreementRule& rule) {
  if (!campaign.reference)
    throw CampaignError("reference", "campaign '" + campaign.name +
                                         "' has no \"reference\" block naming its systems and reference entries");
  std::vector<TradeoffSystem> systems;
  for (const SystemGroups& groups : group_by_system(campaign, outcomes)) {
    TradeoffSystem system;
    system.values = groups.values;
    system.label = system_label(groups.values);
    system.reference = combine_replicas(groups.references.front().members);
    for (const KnobGroups& knob_groups : groups.knobs) {
      const auto axes = knob_axes(campaign, knob_groups.sweep_index);
      TradeoffKnob knob;
      knob.name = knob_groups.name;
      knob.settings.push_back(make_setting(groups.references.front(), axes, true));
      for (const Group& group : knob_groups.settings) knob.settings.push_back(make_setting(group, axes, false));
      for (TradeoffSetting& setting : knob.settings) compare(setting, system.reference, rule);
      // A numeric knob reads best in order of its value; others keep the reference first.
      std::vector<std::optional<double>> keys;
      const Json& reference_case = groups.references.front().members.front()->resolved;
      keys.push_back(numeric_value(reference_case, axes));
      for (const Group& group : knob_groups.settings) keys.push_back(numeric_value(group.members.front()->resolved, axes));
      if (std::all_of(keys.begin(), keys.end(), [](const auto& k) { return k.has_value(); })) {
        std::vector<std::size_t> order(knob.settings.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return *keys[a] < *keys[b]; });
        std::vector<TradeoffSetting> sorted;
        for (const std::size_t i : order) sorted.push_back(knob.settings[i]);
        knob.settings = std::move(sorted);
      }
      if (const auto best = cheapest_agreeing(knob.settings)) knob.settings[*best].cheapest_agreeing = true;
      system.knobs.push_back(std::move(knob));
    }
    systems.push_back(std::move(system));
  }
  return systems;
}

}  // namespace froth::sweep
