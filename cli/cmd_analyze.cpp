#include <iostream>

#include "cli/commands.hpp"

namespace froth::cli {

// Placeholder until its issue lands: says so honestly and fails.
Command add_analyze_command(CLI::App& parent) {
  Command command;
  command.app = parent.add_subcommand("analyze", "(not implemented yet)");
  command.run = [] {
    std::cerr << "froth analyze: not implemented yet\n";
    return 3;
  };
  return command;
}

}  // namespace froth::cli
