#include <iostream>

#include "cli/commands.hpp"

namespace froth::cli {

Command add_run_command(CLI::App& parent) {
  Command command;
  command.app = parent.add_subcommand("run", "(not implemented yet)");
  command.run = [] {
    std::cerr << "froth run: not implemented yet\n";
    return 3;
  };
  return command;
}

}  // namespace froth::cli
