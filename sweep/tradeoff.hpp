#pragma once
// The fidelity study's report (issue 7, docs/fidelity.md): per system and knob, each setting's eta_r
// against the system's reference case and what the setting costs. Pure functions over case rows:
// no SQL, testable without a database.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "db/store.hpp"
#include "sweep/campaign.hpp"

namespace froth::sweep {

// The campaign's reference block does not fit its cases (a system without a reference, two
// references for one system, a system path missing from the resolved case).
class ReferenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class SettingStatus { done, pending, failed };
std::string to_string(SettingStatus status);

// A setting's replicas combined. Numbers only when every replica is done.
struct ReplicaMean {
  SettingStatus status = SettingStatus::pending;
  int replicas = 0, replicas_done = 0, replicas_failed = 0;
  std::optional<double> eta_r;         // mean over replicas
  std::optional<double> eta_r_stderr;  // max(scatter / sqrt(n), sqrt(sum stderr_i^2) / n)
  std::optional<double> cpu_seconds, wall_seconds, steps, solver_iterations_mean, solver_iterations_total;  // means
  std::optional<std::string> error;    // the first failed replica's reason
};
ReplicaMean combine_replicas(const std::vector<const db::CaseOutcome*>& replicas);

// |eta_r - eta_ref| <= max(relative_tolerance |eta_ref|, sigmas x combined stderr).
struct AgreementRule {
  double relative_tolerance = 0.02;
  double sigmas = 1.0;
};
struct Agreement {
  double difference = 0;                   // eta_r - eta_ref
  double difference_percent = 0;           // 100 difference / eta_ref
  std::optional<double> combined_stderr;   // sqrt(se^2 + se_ref^2); none if either is unknown
  std::optional<double> difference_sigmas; // difference / combined_stderr
  double allowed = 0;                      // the larger of the two bounds
  bool agrees = false;
};
// Both eta_r given; an unknown stderr leaves only the relative bound.
Agreement compare_to_reference(double eta_r, std::optional<double> stderr_value, double reference_eta_r,
                               std::optional<double> reference_stderr, const AgreementRule& rule = {});

struct TradeoffSetting {
  std::string label;           // the knob's resolved value(s): `1000`, `density=4 integrator=inertial`
  bool is_reference = false;
  ReplicaMean mean;
  std::optional<Agreement> agreement;      // both this and the reference done
  std::optional<double> cost_vs_reference; // cpu_seconds / the reference's
  bool cheapest_agreeing = false;
};

struct TradeoffKnob {
  std::string name;  // the entry's axes outside the system, joined by " x "
  std::vector<TradeoffSetting> settings;  // the reference included
};

struct TradeoffSystem {
  std::string label;  // `bubble phi=0.3`
  Json values = Json::object();  // system path -> resolved value
  ReplicaMean reference;
  std::vector<TradeoffKnob> knobs;
};

// Index of the cheapest setting (by mean cpu_seconds) that is done and agrees with the reference
// (the reference agrees with itself); none if no setting qualifies.
std::optional<std::size_t> cheapest_agreeing(const std::vector<TradeoffSetting>& settings);

// Groups the campaign's cases by system, finds each system's reference in the reference entries and
// compares every knob setting with it. Throws CampaignError without a reference block and
// ReferenceError when the block does not fit the cases.
std::vector<TradeoffSystem> build_tradeoff(const Campaign& campaign, const std::vector<db::CaseOutcome>& outcomes,
                                           const AgreementRule& rule = {});

}  // namespace froth::sweep
