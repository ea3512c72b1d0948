#pragma once
// Each `froth` subcommand lives in its own cli/cmd_<name>.cpp and registers itself here.
#include <functional>

#include <CLI/CLI.hpp>

namespace froth::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  // the process exit code
};

Command add_run_command(CLI::App& parent);
Command add_sweep_command(CLI::App& parent);
Command add_status_command(CLI::App& parent);
Command add_table_command(CLI::App& parent);
Command add_query_command(CLI::App& parent);
Command add_config_command(CLI::App& parent);
Command add_analyze_command(CLI::App& parent);
Command add_export_command(CLI::App& parent);
Command add_plot_command(CLI::App& parent);

// Exit codes shared by every command.
inline constexpr int exit_ok = 0;
inline constexpr int exit_failed = 1;        // the computation ran and failed
inline constexpr int exit_invalid_input = 2; // bad input: nothing written

}  // namespace froth::cli
