#pragma once
// Each `froth` subcommand lives in its own cli/cmd_<name>.cpp and registers itself here.
#include <functional>

#include <CLI/CLI.hpp>

#include "engine/exit_codes.hpp"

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

// A validator for options that must be finite and > 0 (a timeout, a memory limit).
CLI::Validator positive_finite();

// Exit codes shared by every command (engine/exit_codes.hpp).
using froth::exit_cannot_run;
using froth::exit_failed;
using froth::exit_interrupted;
using froth::exit_invalid_input;
using froth::exit_ok;

}  // namespace froth::cli
