#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "db/store.hpp"
#include "sweep/campaign.hpp"
#include "sweep/curves.hpp"
#include "sweep/report.hpp"
#include "sweep/tradeoff.hpp"

namespace froth::cli {
namespace {

using Json = nlohmann::json;

std::string number(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string optional_number(const char* format, const std::optional<double>& value) {
  return value ? number(format, *value) : "—";
}

Json optional_json(const std::optional<double>& value) { return value ? Json(*value) : Json(); }

// First line of a failure reason, short enough for a table cell.
std::string short_reason(const std::string& reason) {
  std::string line = reason.substr(0, reason.find('\n'));
  if (line.size() > 60) line = line.substr(0, 57) + "...";
  return line;
}

// eta_r ± stderr, or what is missing: a failed or pending setting never shows a number.
std::string eta_cell(const sweep::ReplicaMean& mean) {
  const std::string of = std::to_string(mean.replicas);
  switch (mean.status) {
    case sweep::SettingStatus::failed:
      return "failed (" + std::to_string(mean.replicas_failed) + " of " + of + ": " +
             short_reason(mean.error.value_or("")) + ")";
    case sweep::SettingStatus::pending:
      return "pending (" + std::to_string(mean.replicas_done) + " of " + of + " done)";
    case sweep::SettingStatus::done: break;
  }
  std::string text = number("%.4f", *mean.eta_r);
  if (mean.eta_r_stderr) text += " ± " + number("%.2g", *mean.eta_r_stderr);
  return text;
}

std::string agrees_cell(const sweep::TradeoffSetting& setting) {
  if (!setting.agreement) return "—";
  if (setting.is_reference) return "reference";
  return setting.agreement->agrees ? "yes" : "no";
}

sweep::TextTable tradeoff_table(const std::vector<sweep::TradeoffSystem>& systems) {
  sweep::TextTable table;
  table.header = {"system", "knob", "setting", "eta_r", "diff %", "diff / se", "agrees",
                  "CPU s", "cost x ref", "steps", "solver iterations", "cheapest agreeing"};
  for (const sweep::TradeoffSystem& system : systems)
    for (const sweep::TradeoffKnob& knob : system.knobs)
      for (const sweep::TradeoffSetting& s : knob.settings) {
        const auto& a = s.agreement;
        table.rows.push_back({system.label, knob.name, s.label + (s.is_reference ? " (reference)" : ""), eta_cell(s.mean),
                              a ? number("%+.2f", a->difference_percent) : "—",
                              a ? optional_number("%+.2f", a->difference_sigmas) : "—", agrees_cell(s),
                              optional_number("%.1f", s.mean.cpu_seconds), optional_number("%.2f", s.cost_vs_reference),
                              optional_number("%.0f", s.mean.steps), optional_number("%.0f", s.mean.solver_iterations_total),
                              s.cheapest_agreeing ? "◀ cheapest" : ""});
      }
  return table;
}

Json mean_json(const sweep::ReplicaMean& mean) {
  return {{"status", sweep::to_string(mean.status)},
          {"replicas", mean.replicas},
          {"replicas_done", mean.replicas_done},
          {"replicas_failed", mean.replicas_failed},
          {"error", mean.error ? Json(*mean.error) : Json()},
          {"eta_r", optional_json(mean.eta_r)},
          {"eta_r_stderr", optional_json(mean.eta_r_stderr)},
          {"cpu_seconds", optional_json(mean.cpu_seconds)},
          {"wall_seconds", optional_json(mean.wall_seconds)},
          {"steps", optional_json(mean.steps)},
          {"solver_iterations_mean", optional_json(mean.solver_iterations_mean)},
          {"solver_iterations_total", optional_json(mean.solver_iterations_total)}};
}

Json tradeoff_json(const std::string& campaign, const sweep::AgreementRule& rule,
                   const std::vector<sweep::TradeoffSystem>& systems) {
  Json json = {{"campaign", campaign},
               {"rule", {{"relative_tolerance", rule.relative_tolerance}, {"sigmas", rule.sigmas}}},
               {"systems", Json::array()}};
  for (const sweep::TradeoffSystem& system : systems) {
    Json knobs = Json::array();
    for (const sweep::TradeoffKnob& knob : system.knobs) {
      Json settings = Json::array();
      for (const sweep::TradeoffSetting& s : knob.settings) {
        Json setting = {{"setting", s.label}, {"reference", s.is_reference}, {"cheapest_agreeing", s.cheapest_agreeing},
                        {"cost_vs_reference", optional_json(s.cost_vs_reference)}};
        setting.update(mean_json(s.mean));
        Json agreement;
        if (s.agreement)
          agreement = {{"difference", s.agreement->difference},
                       {"difference_percent", s.agreement->difference_percent},
                       {"combined_stderr", optional_json(s.agreement->combined_stderr)},
                       {"difference_sigmas", optional_json(s.agreement->difference_sigmas)},
                       {"allowed", s.agreement->allowed},
                       {"agrees", s.agreement->agrees}};
        setting["agreement"] = agreement;
        settings.push_back(std::move(setting));
      }
      knobs.push_back({{"knob", knob.name}, {"settings", settings}});
    }
    json["systems"].push_back(
        {{"system", system.label}, {"values", system.values}, {"reference", mean_json(system.reference)}, {"knobs", knobs}});
  }
  return json;
}

const char* tradeoff_legend =
    "\nagrees: |diff| <= max(2 % of the reference eta_r, 1 combined standard error); se of a setting = the larger of\n"
    "the replica scatter / sqrt(n) and the propagated block errors; cost = mean CPU seconds per case (one replica).\n";

int print_tradeoff(const db::Database& database, std::int64_t campaign_id, const db::CampaignRecord& record,
                   const std::string& format) {
  const sweep::Campaign campaign = sweep::parse_campaign(record.definition);
  const sweep::AgreementRule rule;
  const auto systems = sweep::build_tradeoff(campaign, db::campaign_outcomes(database, campaign_id), rule);
  if (format == "json")
    std::cout << tradeoff_json(record.name, rule, systems).dump(2) << "\n";
  else if (format == "csv")
    std::cout << sweep::format_csv(tradeoff_table(systems));
  else
    std::cout << sweep::format_markdown(tradeoff_table(systems)) << tradeoff_legend;
  return exit_ok;
}

// Said once under the table when some point drifts, so the marker is never left unexplained.
std::string drift_legend(const std::vector<db::Curve>& curves) {
  for (const db::Curve& curve : curves)
    for (const db::CurvePoint& point : curve.points)
      if (point.replicas_drifting > 0)
        return "\ndrifting N %: a replica's steady block means still trend (a line through them has a slope significant\n"
               "at the 1 % level); N is the line's change across the steady window relative to eta_r, averaged over\n"
               "the replicas. The run is too short for that point: its value depends on where the window ends.\n";
  return "";
}

}  // namespace

Command add_table_command(CLI::App& parent) {
  auto db_path = std::make_shared<std::string>("froth.db");
  auto campaign = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("md");
  auto tradeoff = std::make_shared<bool>(false);
  auto weighting = std::make_shared<std::string>();
  auto where = std::make_shared<std::vector<std::string>>();
  Command command;
  command.app = parent.add_subcommand(
      "table",
      "The Figure 10-style table of a campaign: eta_r per x and curve, then the fits c1, c2, residual.\n"
      "With --tradeoff, the fidelity report of a campaign with a \"reference\" block (docs/fidelity.md): per\n"
      "system and knob, each setting's eta_r against the reference (in % and in combined standard errors),\n"
      "its CPU cost, and the cheapest setting within 2 % or one combined standard error, whichever is larger.\n"
      "The fit is the campaign's \"fit\": {\"weighting\"} (default none: ordinary least squares through (0, 1),\n"
      "as the paper); --weighting overrides it for this table. Points with a failed replica are shown but\n"
      "left out of the fit. A point marked \"drifting N %\" is still changing: a line through its steady block\n"
      "means has a slope significant at the 1 % level, changing eta_r by N % across the window (run longer).");
  command.app->add_option("campaign", *campaign, "campaign name")->required();
  command.app->add_option("--db", *db_path, "results database")->capture_default_str();
  command.app->add_option("--format", *format, "md | csv | json")
      ->check(CLI::IsMember({"md", "csv", "json"}))
      ->capture_default_str();
  command.app->add_option("--weighting", *weighting,
                          "none | stderr: how the fit weighs its points (default: the campaign's fit.weighting)")
      ->check(CLI::IsMember({"none", "stderr"}));
  command.app->add_option("--where", *where,
                          "only the cases whose resolved key matches, e.g. --where model.preset=corrected --where "
                          "flow.shear_rate=0.05 (repeatable; the curves are then told apart by what still varies)");
  command.app->add_flag("--tradeoff", *tradeoff, "the fidelity/cost report (needs the campaign's \"reference\" block)");
  command.run = [db_path, campaign, format, tradeoff, weighting, where] {
    try {
      const db::Database database(*db_path, db::OpenMode::read_only);
      const auto campaign_id = db::find_campaign(database, *campaign);
      if (!campaign_id) {
        std::cerr << "froth table: no campaign named '" << *campaign << "' in " << *db_path << "\n";
        return exit_invalid_input;
      }
      const auto record = db::load_campaign(database, *campaign_id);
      if (*tradeoff) return print_tradeoff(database, *campaign_id, *record, *format);
      if (!record->fit_x) {
        std::cerr << "froth table: campaign '" << *campaign << "' has no \"fit\": {\"x\": ...} to tabulate against\n";
        return exit_invalid_input;
      }
      // From the current results, so a campaign still running shows what it has so far.
      sweep::FitSpec fit = sweep::parse_campaign(record->definition).fit;
      if (!weighting->empty()) fit.weighting = *sweep::parse_fit_weighting(*weighting);
      const auto outcomes = sweep::outcomes_where(db::campaign_outcomes(database, *campaign_id), *where);
      const auto curves =
          sweep::build_curves(outcomes, *record->fit_x, fit, sweep::steady_trends(database, outcomes));
      if (*format == "json")
        std::cout << sweep::figure_json(*campaign, *record->fit_x, curves).dump(2) << "\n";
      else if (*format == "csv")
        std::cout << sweep::format_csv(sweep::figure_table(curves, *record->fit_x));
      else
        std::cout << sweep::format_markdown(sweep::figure_table(curves, *record->fit_x)) << drift_legend(curves);
      return exit_ok;
    } catch (const std::exception& error) {
      std::cerr << "froth table: " << error.what() << "\n";
      return exit_invalid_input;
    }
  };
  return command;
}

}  // namespace froth::cli
