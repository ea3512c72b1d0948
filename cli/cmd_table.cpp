#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "db/store.hpp"
#include "sweep/curves.hpp"
#include "sweep/report.hpp"

namespace froth::cli {

Command add_table_command(CLI::App& parent) {
  auto db_path = std::make_shared<std::string>("froth.db");
  auto campaign = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("md");
  Command command;
  command.app = parent.add_subcommand(
      "table", "The Figure 10-style table of a campaign: eta_r per x and curve, then the fits c1, c2, residual");
  command.app->add_option("campaign", *campaign, "campaign name")->required();
  command.app->add_option("--db", *db_path, "results database")->capture_default_str();
  command.app->add_option("--format", *format, "md | csv | json")
      ->check(CLI::IsMember({"md", "csv", "json"}))
      ->capture_default_str();
  command.run = [db_path, campaign, format] {
    try {
      const db::Database database(*db_path, db::OpenMode::read_only);
      const auto campaign_id = db::find_campaign(database, *campaign);
      if (!campaign_id) {
        std::cerr << "froth table: no campaign named '" << *campaign << "' in " << *db_path << "\n";
        return exit_invalid_input;
      }
      const auto record = db::load_campaign(database, *campaign_id);
      if (!record->fit_x) {
        std::cerr << "froth table: campaign '" << *campaign << "' has no \"fit\": {\"x\": ...} to tabulate against\n";
        return exit_invalid_input;
      }
      // From the current results, so a campaign still running shows what it has so far.
      const auto curves = sweep::build_curves(db::campaign_outcomes(database, *campaign_id), *record->fit_x);
      if (*format == "json")
        std::cout << sweep::figure_json(*campaign, *record->fit_x, curves).dump(2) << "\n";
      else if (*format == "csv")
        std::cout << sweep::format_csv(sweep::figure_table(curves, *record->fit_x));
      else
        std::cout << sweep::format_markdown(sweep::figure_table(curves, *record->fit_x));
      return exit_ok;
    } catch (const std::exception& error) {
      std::cerr << "froth table: " << error.what() << "\n";
      return exit_invalid_input;
    }
  };
  return command;
}

}  // namespace froth::cli
