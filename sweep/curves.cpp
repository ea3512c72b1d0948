#include "sweep/curves.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <functional>
#include <set>
#include <stdexcept>

#include "sweep/campaign.hpp"
#include "sweep/fit.hpp"

namespace froth::sweep {
namespace {

using Leaves = std::map<std::string, Json>;

void flatten_into(const Json& value, const std::string& prefix, std::vector<std::pair<std::string, Json>>& out) {
  if (value.is_object() && !value.empty()) {
    for (const auto& [key, item] : value.items()) flatten_into(item, prefix.empty() ? key : prefix + "." + key, out);
    return;
  }
  out.emplace_back(prefix, value);
}

bool within(const std::string& path, const std::string& prefix) {
  return path == prefix || (path.size() > prefix.size() && path.compare(0, prefix.size(), prefix) == 0 &&
                            path[prefix.size()] == '.');
}

// The leaves that identify a curve: all but the abscissa and the seed.
Leaves curve_leaves(const Json& value, const std::string& x_path) {
  Leaves leaves;
  for (auto& [path, item] : flatten(value))
    if (!within(path, x_path) && path != "seed") leaves.emplace(path, item);
  return leaves;
}

std::optional<double> abscissa(const db::CaseOutcome& outcome, const std::string& x_path) {
  for (const Json* value : {find_at_path(outcome.resolved, x_path), find_at_path(outcome.user_case, x_path)})
    if (value && value->is_number() && std::isfinite(value->get<double>())) return value->get<double>();
  return std::nullopt;
}

Json value_or_absent(const Leaves& leaves, const std::string& path) {
  const auto found = leaves.find(path);
  return found == leaves.end() ? Json("<absent>") : found->second;
}

// Resolved leaves that tell curves apart. A leaf that varies among cases with the same user keys is
// derived from x or the seed (e.g. a particle count from phi and the box) and does not split curves.
std::set<std::string> grouping_paths(const std::vector<Leaves>& resolved, const std::vector<std::string>& user_keys) {
  std::set<std::string> all;
  for (const Leaves& leaves : resolved)
    for (const auto& [path, value] : leaves) all.insert(path);
  std::set<std::string> varying, derived;
  std::map<std::string, std::map<std::string, std::string>> first_value;  // user key -> path -> value
  for (std::size_t i = 0; i < resolved.size(); ++i)
    for (const std::string& path : all) {
      const std::string value = value_or_absent(resolved[i], path).dump();
      const std::string& reference = value_or_absent(resolved[0], path).dump();
      if (value != reference) varying.insert(path);
      auto [slot, fresh] = first_value[user_keys[i]].emplace(path, value);
      if (!fresh && slot->second != value) derived.insert(path);
    }
  std::set<std::string> paths;
  for (const std::string& path : varying)
    if (!derived.contains(path)) paths.insert(path);
  return paths;
}

std::string last_component(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

std::string label_part(const std::string& path, const Json& value) {
  if (value.is_string()) return value.get<std::string>();
  return last_component(path) + "=" + value.dump();
}

// Short labels from the user keys that take two or more values across curves (strings first, bare).
std::vector<std::string> curve_labels(const std::vector<Leaves>& user_by_curve, const std::vector<Leaves>& group_by_curve) {
  std::map<std::string, std::set<std::string>> values;
  for (const Leaves& leaves : user_by_curve)
    for (const auto& [path, value] : leaves) values[path].insert(value.dump());
  auto make_label = [](const Leaves& leaves, const std::function<bool(const std::string&)>& shown) {
    std::vector<std::string> words, named;
    for (const auto& [path, value] : leaves)
      if (shown(path)) (value.is_string() ? words : named).push_back(label_part(path, value));
    words.insert(words.end(), named.begin(), named.end());
    std::string label;
    for (const std::string& word : words) label += (label.empty() ? "" : " ") + word;
    return label;
  };
  std::vector<std::string> labels;
  for (const Leaves& leaves : user_by_curve)
    labels.push_back(make_label(leaves, [&](const std::string& path) { return values[path].size() >= 2; }));
  // Same label for different curves: fall back to the resolved keys that group them.
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (std::count(labels.begin(), labels.end(), labels[i]) < 2) continue;
    const std::string shared = labels[i];
    for (std::size_t j = i; j < labels.size(); ++j)
      if (labels[j] == shared) {
        const std::string extra = make_label(group_by_curve[j], [](const std::string&) { return true; });
        labels[j] = shared.empty() ? extra : shared + " " + extra;
      }
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].empty()) labels[i] = "all";
    if (std::count(labels.begin(), labels.end(), labels[i]) >= 2)
      for (std::size_t j = i + 1, copy = 2; j < labels.size(); ++j)
        if (labels[j] == labels[i]) labels[j] += " #" + std::to_string(copy++);
  }
  return labels;
}

void mark_drift(db::CurvePoint& point, const std::vector<const db::CaseOutcome*>& done,
                const std::map<std::string, SteadyTrend>& trends) {
  double relative_change = 0;
  int tested = 0;
  for (const db::CaseOutcome* member : done) {
    const auto found = trends.find(member->case_id);
    if (found == trends.end()) continue;
    ++tested;
    relative_change += found->second.change / *member->eta_r;
    if (found->second.drifting) ++point.replicas_drifting;
  }
  if (tested > 0) point.drift_relative_change = relative_change / tested;
}

db::CurvePoint average_replicas(double x, const std::vector<const db::CaseOutcome*>& members,
                                const std::map<std::string, SteadyTrend>& trends) {
  db::CurvePoint point;
  point.x = x;
  point.replicas = static_cast<int>(members.size());
  std::vector<const db::CaseOutcome*> done;
  for (const db::CaseOutcome* member : members) {
    if (member->status == db::CaseStatus::failed) ++point.replicas_failed;
    if (member->status == db::CaseStatus::done && member->eta_r) done.push_back(member);
  }
  point.replicas_done = static_cast<int>(done.size());
  if (done.empty()) return point;
  mark_drift(point, done, trends);
  double sum = 0;
  for (const db::CaseOutcome* member : done) sum += *member->eta_r;
  const double n = static_cast<double>(done.size());
  point.eta_r = sum / n;
  if (done.size() == 1) {
    point.eta_r_stderr = done.front()->eta_r_stderr;
  } else {
    double squares = 0;
    for (const db::CaseOutcome* member : done) squares += (*member->eta_r - *point.eta_r) * (*member->eta_r - *point.eta_r);
    point.eta_r_stderr = std::sqrt(squares / (n - 1) / n);
  }
  return point;
}

}  // namespace

std::vector<db::CaseOutcome> outcomes_where(std::vector<db::CaseOutcome> outcomes,
                                            const std::vector<std::string>& conditions) {
  for (const std::string& condition : conditions) {
    const auto equals = condition.find('=');
    if (equals == std::string::npos || equals == 0)
      throw std::invalid_argument("--where " + condition + ": expected dotted.path=value, e.g. model.preset=corrected");
    const std::string path = condition.substr(0, equals), text = condition.substr(equals + 1);
    const Json wanted = Json::accept(text) ? Json::parse(text) : Json(text);
    const bool known = std::any_of(outcomes.begin(), outcomes.end(),
                                   [&](const db::CaseOutcome& o) { return find_at_path(o.resolved, path) != nullptr; });
    if (!known && !outcomes.empty())
      throw std::invalid_argument("--where " + condition + ": no case has the key " + path +
                                  " (a dotted path of the resolved case, e.g. model.preset)");
    std::erase_if(outcomes, [&](const db::CaseOutcome& o) {
      const Json* value = find_at_path(o.resolved, path);
      return value == nullptr || *value != wanted;
    });
  }
  return outcomes;
}

std::vector<std::pair<std::string, Json>> flatten(const Json& value) {
  std::vector<std::pair<std::string, Json>> out;
  flatten_into(value, "", out);
  return out;
}

std::vector<db::Curve> build_curves(const std::vector<db::CaseOutcome>& outcomes, const std::string& x_path,
                                    const FitSpec& fit, const std::map<std::string, SteadyTrend>& trends) {
  std::vector<const db::CaseOutcome*> placed;
  std::vector<double> xs;
  std::vector<Leaves> resolved, user;
  std::vector<std::string> user_keys;
  for (const db::CaseOutcome& outcome : outcomes) {
    const auto x = abscissa(outcome, x_path);
    if (!x) continue;  // not on any curve
    placed.push_back(&outcome);
    xs.push_back(*x);
    resolved.push_back(curve_leaves(outcome.resolved, x_path));
    user.push_back(curve_leaves(outcome.user_case, x_path));
    user_keys.push_back(Json(user.back()).dump());
  }
  const std::set<std::string> paths = grouping_paths(resolved, user_keys);

  std::vector<std::string> group_of_curve;
  std::vector<std::vector<std::size_t>> members_of_curve;
  std::vector<Leaves> group_leaves, user_leaves;
  for (std::size_t i = 0; i < placed.size(); ++i) {
    Leaves group;
    for (const std::string& path : paths) group.emplace(path, value_or_absent(resolved[i], path));
    const std::string key = Json(group).dump();
    auto found = std::find(group_of_curve.begin(), group_of_curve.end(), key);
    if (found == group_of_curve.end()) {
      group_of_curve.push_back(key);
      members_of_curve.emplace_back();
      group_leaves.push_back(group);
      user_leaves.push_back(user[i]);
      found = group_of_curve.end() - 1;
    }
    members_of_curve[static_cast<std::size_t>(found - group_of_curve.begin())].push_back(i);
  }
  const std::vector<std::string> labels = curve_labels(user_leaves, group_leaves);

  std::vector<db::Curve> curves;
  for (std::size_t c = 0; c < members_of_curve.size(); ++c) {
    db::Curve curve;
    curve.index = static_cast<int>(c);
    curve.label = labels[c];
    curve.group_keys = Json(group_leaves[c]);
    std::map<double, std::vector<const db::CaseOutcome*>> by_x;
    for (const std::size_t i : members_of_curve[c]) by_x[xs[i]].push_back(placed[i]);
    std::vector<FitPoint> fit_points;
    for (const auto& [x, members] : by_x) {
      curve.points.push_back(average_replicas(x, members, trends));
      const db::CurvePoint& point = curve.points.back();
      if (point.eta_r && point.replicas_failed == 0) fit_points.push_back({x, *point.eta_r, point.eta_r_stderr});
    }
    if (fit.form == FitForm::quadratic) curve.fit = fit_quadratic_through_one(fit_points, fit.weighting);
    curves.push_back(std::move(curve));
  }
  return curves;
}

}  // namespace froth::sweep
