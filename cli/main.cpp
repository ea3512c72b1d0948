#include <hdf5.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "engine/version.hpp"

namespace {

// OpenMP threads that busy-wait at barriers collapse when anything else shares the cores: a 2-thread
// run on 2 cores next to one busy process took 10x longer than 1 thread (bench/README.md). Sleeping
// waits cost little when the cores are free. libgomp reads the policy when it is loaded, before
// main, so froth re-executes itself once with the variable set; a user's own setting is kept.
void prefer_passive_openmp_waits(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  setenv("OMP_WAIT_POLICY", "passive", 1);
  execv("/proc/self/exe", argv);  // returns only on failure: then run with the default policy
}

// `froth --help` lists each command with one line; the command's full text moves to the end of
// `froth <command> --help`, after its options.
void shorten_command_list(const std::vector<froth::cli::Command>& commands) {
  static const std::map<std::string, std::string> one_line = {
      {"run", "Run one case (JSON) into a folder: result.json, trajectory, checkpoint"},
      {"sweep", "Run a campaign of cases into a results database (resumable)"},
      {"status", "Progress of the campaigns in a database"},
      {"table", "A campaign's eta_r table and fits (Figure 10), or its fidelity trade-off"},
      {"query", "One read-only SQL statement on the results database"},
      {"config", "Build a random overlap-free configuration file"},
      {"analyze", "Structure of trajectory frames: g(eta), q6, crystalline fraction, g(r) peak"},
      {"export", "Write a trajectory for OVITO, VMD, LAMMPS (dump) or ParaView (XDMF)"},
  };
  for (const froth::cli::Command& command : commands) {
    const auto found = one_line.find(command.app->get_name());
    if (found == one_line.end() || command.app->get_description() == found->second) continue;
    command.app->footer(command.app->get_description() + "\n" + command.app->get_footer());
    command.app->description(found->second);
  }
}

}  // namespace

int main(int argc, char** argv) {
  prefer_passive_openmp_waits(argv);
  // Every HDF5 file froth writes is closed by its RAII handle before exit. HDF5's own shutdown would
  // close again a file whose flush failed (disk full) and crash in its metadata cache (SIGSEGV after
  // the error was reported): it is not run. Must precede any other HDF5 call.
  H5dont_atexit();
  using namespace froth::cli;
  CLI::App app{
      "froth: FLD simulations of sheared bubble and rigid-sphere suspensions, and campaigns of them.\n"
      "Run one case with `froth run`, a campaign with `froth sweep`, then read the results with\n"
      "`froth status`, `froth table` and `froth query`. `froth <command> --help` explains each.",
      "froth"};
  app.set_version_flag("--version", froth::engine_version());
  app.require_subcommand(1);
  const std::vector<Command> commands = {
      add_run_command(app),   add_sweep_command(app),  add_status_command(app),
      add_table_command(app), add_query_command(app),  add_config_command(app),
      add_analyze_command(app), add_export_command(app), add_plot_command(app)};
  shorten_command_list(commands);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_ok : exit_invalid_input;
  }
  for (const auto& command : commands)
    if (command.app->parsed()) return command.run();
  return exit_invalid_input;
}
