#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "db/store.hpp"
#include "sweep/cost_report.hpp"
#include "sweep/progress.hpp"
#include "sweep/slurm.hpp"

namespace froth::cli {

Command add_status_command(CLI::App& parent) {
  auto db_path = std::make_shared<std::string>("froth.db");
  auto campaign = std::make_shared<std::string>();
  Command command;
  command.app = parent.add_subcommand(
      "status", "Progress of the campaigns in a database (also while another process runs one); for cases\n"
      "submitted to Slurm, how many are pending, running or ended, with the job ids (from squeue).\n"
      "Cost: the done cases' CPU time (their stepping loops' cpu_seconds) against what the cost model\n"
      "estimated for them before they ran (the sum, the median and worst per-case ratio estimate/measured),\n"
      "and the estimate for the cases still queued or running (docs/campaigns.md \"Cost before it runs\").\n"
      "Reads the database only (an older schema as it is, without migrating it).");
  command.app->add_option("campaign", *campaign, "campaign name (default: all)");
  command.app->add_option("--db", *db_path, "results database")->capture_default_str();
  command.run = [db_path, campaign] {
    try {
      const db::Database database(*db_path, db::OpenMode::read_only);
      const auto name = campaign->empty() ? std::nullopt : std::optional<std::string>(*campaign);
      const auto summaries = db::campaign_summaries(database, name);
      if (summaries.empty()) {
        std::cerr << "froth status: " << (name ? "no campaign named '" + *name + "'" : "no campaigns") << " in "
                  << *db_path << "\n";
        return name ? exit_invalid_input : exit_ok;
      }
      for (const auto& summary : summaries) {
        const std::int64_t campaign_id = *db::find_campaign(database, summary.name);
        std::cout << sweep::status_report(summary, db::unix_now())
                  << sweep::status_cost_report(db::campaign_outcomes(database, campaign_id));
        std::vector<sweep::slurm::TaskRef> tasks;
        for (const auto& task : db::campaign_slurm_tasks(database, campaign_id))
          tasks.push_back({task.slurm_job_id, task.slurm_array_index});
        std::cout << sweep::slurm::status_report(tasks, summary.name);
      }
      return exit_ok;
    } catch (const std::exception& error) {
      std::cerr << "froth status: " << error.what() << "\n";
      return exit_invalid_input;
    }
  };
  return command;
}

}  // namespace froth::cli
