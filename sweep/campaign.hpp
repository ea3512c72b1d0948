#pragma once
// A campaign: a base case, sweeps (Cartesian products over dotted paths, united), replicas, a fit.
// docs/campaigns.md is the user's reference.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sweep/resolver.hpp"

namespace froth::sweep {

// Invalid campaign; path names where in the campaign JSON (`sweeps[0]["model.lj"][3].epsilon`).
class CampaignError : public std::runtime_error {
 public:
  CampaignError(std::string path, const std::string& message)
      : std::runtime_error(path.empty() ? message : path + ": " + message), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

struct SweepAxis {
  std::string path;         // dotted path into the case
  std::vector<Json> values;
};

// The fidelity study's reference (docs/campaigns.md, "Reference and knobs"): the resolved values at
// `system` paths identify a system; the entries `sweeps` (the first ones of the campaign) hold each
// system's reference case; every other entry varies one knob, its axes outside `system`.
struct ReferenceSpec {
  std::vector<std::string> system;  // dotted paths into the resolved case
  int sweeps = 0;                   // the first this-many sweep entries are the reference entries
};

// A campaign expands to at most this many cases (replicas included); checked before expanding.
inline constexpr std::int64_t max_campaign_cases = 100000;

struct Campaign {
  std::string name;
  std::string description;
  Json base = Json::object();
  std::vector<std::vector<SweepAxis>> sweeps;  // each: a Cartesian product of its axes
  int replicas = 1;  // in [1, max_campaign_cases]
  std::optional<std::string> fit_x;  // dotted path of the fit's abscissa
  std::optional<ReferenceSpec> reference;
  Json definition;                   // as given
};

// Parses and checks the campaign's own structure (not the cases: see expand_and_resolve).
Campaign parse_campaign(const Json& definition);

// Where one axis value of an expanded case came from.
struct AxisChoice {
  std::string path;
  int value_index = 0;
};

struct ExpandedCase {
  Json user_case;   // base with the sweep's values applied and the replica's seed
  int sweep_index = 0;
  int replica = 0;
  std::vector<AxisChoice> choices;
};

// All cases of the campaign before resolution, in order: sweep entry, then its axes in key order
// with the last varying fastest, then replica. Replicas are still identical here: their seeds are
// set by expand_and_resolve (seed = resolved seed of replica 0 + replica index).
std::vector<ExpandedCase> expand_campaign(const Campaign& campaign);

struct ResolvedCase {
  ExpandedCase expanded;
  Json resolved;
  std::string case_id;
};

// Every expanded case through the resolver; a case repeated (same case_id) is kept once. Collects all errors (each mapped to its campaign JSON
// path, duplicates once) and throws CampaignError with all of them if any, before anything runs.
std::vector<ResolvedCase> expand_and_resolve(const Campaign& campaign, const CaseResolver& resolver);

// Maps an engine error path (`model.lj.epsilon`) of an expanded case to the campaign JSON path.
std::string campaign_path_of(const ExpandedCase& expanded, const Campaign& campaign,
                             const std::string& case_path);

// Applies one sweep value at a dotted path: objects merge into an object already there, anything
// else replaces (creating intermediate objects).
void apply_at_path(Json& target, const std::string& dotted, const Json& value);

// The JSON value at a dotted path, or nullptr.
const Json* find_at_path(const Json& root, const std::string& dotted);

}  // namespace froth::sweep
