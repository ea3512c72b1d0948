#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "cli/commands.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/io/lammps_dump.hpp"
#include "engine/io/trajectory_reader.hpp"
#include "engine/io/xdmf.hpp"
#include "engine/scenes/run_files.hpp"

namespace froth::cli {
namespace {

struct ExportOptions {
  std::string dir;
  std::string format;
  std::string out;  // empty: next to the trajectory
};

std::string default_output(const std::string& trajectory, const std::string& format) {
  const std::string extension = format == "lammps-dump" ? ".lammpstrj" : ".xdmf";
  return std::filesystem::path(trajectory).replace_extension(extension).string();
}

int run_export(const ExportOptions& options) {
  const std::string path = existing_trajectory_path(options.dir);
  std::unique_ptr<TrajectoryReader> trajectory;
  try {
    trajectory = std::make_unique<TrajectoryReader>(path);
    if (trajectory->layout().frames == 0) throw std::invalid_argument("'" + path + "' holds no frames");
    if (options.format == "lammps-dump" && !trajectory->layout().periodic)
      throw std::invalid_argument("'" + path + "' has an open box (a squeeze run?): a LAMMPS dump needs a periodic cell");
    if (options.format == "xdmf" && !options.out.empty() && options.out != xdmf_sidecar_path(path))
      throw std::invalid_argument("--out: an XDMF sidecar must sit next to its trajectory (" +
                                  xdmf_sidecar_path(path) + "), since it names the file relatively");
  } catch (const std::exception& e) {
    std::cerr << "froth export: " << e.what() << "\n";
    return exit_invalid_input;
  }
  const std::string out = options.out.empty() ? default_output(path, options.format) : options.out;
  try {
    if (options.format == "xdmf") {
      write_text_atomically(out, xdmf_document(*trajectory));
    } else {
      write_file_atomically(out, [&](const std::string& temporary) {
        std::ofstream stream(temporary);
        write_lammps_dump(*trajectory, stream);
        stream.close();
        if (!stream) throw std::runtime_error("cannot write " + temporary);
      });
    }
  } catch (const std::exception& e) {
    std::cerr << "froth export: " << e.what() << "\n";
    return exit_failed;
  }
  std::cout << "wrote " << out << " (" << trajectory->layout().frames << " frames of "
            << trajectory->layout().particles << " particles)\n";
  return exit_ok;
}

}  // namespace

Command add_export_command(CLI::App& parent) {
  auto options = std::make_shared<ExportOptions>();
  Command command;
  CLI::App* app = parent.add_subcommand("export", "Write a trajectory for OVITO, VMD, LAMMPS or ParaView");
  app->description(
      "Write a run's trajectory in a format other tools open.\n"
      "  --format lammps-dump   LAMMPS text dump (`dump custom` layout): OVITO, VMD (lammpstrj plugin),\n"
      "                         LAMMPS read_dump/rerun. Per frame the triclinic box (xy tilt = the\n"
      "                         Lees-Edwards offset flipped into [-Lx/2, Lx/2)), then per particle:\n"
      "                         id type x y z radius, vx vy vz, stress_xx stress_xy ... stress_zz\n"
      "                         (Sigma_ij of the particle stress) and every per-particle observable\n"
      "                         (q6, g_eta after `froth analyze --all --write`). id = index + 1,\n"
      "                         type = species + 1 (1 bubble, 2 sphere), 9 significant digits.\n"
      "                         Default output: DIR/trajectory.lammpstrj.\n"
      "  --format xdmf          rewrites the XDMF sidecar DIR/trajectory.xdmf that ParaView opens\n"
      "                         (every run writes it; refresh it after adding observables by hand).\n"
      "The trajectory's units are the case's own (LAMMPS `units lj` reads them as they are).\n"
      "Examples:\n"
      "  froth export runs/bubbles --format lammps-dump\n"
      "  ovito runs/bubbles/trajectory.lammpstrj      # or: vmd -lammpstrj runs/bubbles/trajectory.lammpstrj\n"
      "  paraview runs/bubbles/trajectory.xdmf          # reader: XDMF Reader (not Xdmf3ReaderS/T)\n"
      "Exit codes: 0 ok, 2 bad input (no trajectory, no frames, open box), 1 write failed.");
  app->add_option("DIR", options->dir, "run folder holding trajectory.h5md (or the file itself)")->required();
  app->add_option("--format", options->format, "lammps-dump or xdmf")
      ->required()
      ->check(CLI::IsMember({"lammps-dump", "xdmf"}));
  app->add_option("--out", options->out, "output file (default: next to the trajectory)");
  command.app = app;
  command.run = [options] { return run_export(*options); };
  return command;
}

}  // namespace froth::cli
