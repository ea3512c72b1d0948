#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "engine/observables/trajectory_analysis.hpp"
#include "engine/scenes/run_files.hpp"

namespace froth::cli {
namespace {

struct AnalyzeOptions {
  std::string dir;
  std::optional<long> frame;
  bool all = false;
  bool write = false;
};

// Frame indices to analyse; a negative --frame counts from the end (-1 is the last).
std::vector<std::size_t> chosen_frames(const AnalyzeOptions& options, std::size_t frames) {
  std::vector<std::size_t> indices;
  if (options.all) {
    for (std::size_t i = 0; i < frames; ++i) indices.push_back(i);
    return indices;
  }
  const long wanted = options.frame.value_or(-1);
  const long index = wanted < 0 ? static_cast<long>(frames) + wanted : wanted;
  if (index < 0 || index >= static_cast<long>(frames))
    throw std::invalid_argument("--frame " + std::to_string(wanted) + " is outside the trajectory's " +
                                std::to_string(frames) + " frames (0.." + std::to_string(frames - 1) + ")");
  indices.push_back(static_cast<std::size_t>(index));
  return indices;
}

void print_header() {
  std::printf("%6s %10s %9s %10s %9s %8s %12s %9s %9s\n", "frame", "step", "strain", "g_eta_mean", "g_eta_std",
              "q6_mean", "crystalline", "gr_peak_r", "gr_peak_g");
}

void print_row(const FrameStructure& s, double diameter) {
  std::printf("%6zu %10lld %9.4g %10.4f %9.4f %8.4f %12.4f %9.4f %9.4f\n", s.index, static_cast<long long>(s.step),
              s.strain, s.g_eta_mean, s.g_eta_std, s.q6_mean, s.crystalline_fraction, s.gr_peak_r / diameter,
              s.gr_peak_g);
}

int run_analyze(const AnalyzeOptions& options) {
  const std::string path = existing_trajectory_path(options.dir);
  std::vector<FrameStructure> analysed;
  try {
    const std::size_t frames = trajectory_frame_count(path);
    if (frames == 0) throw std::invalid_argument("'" + path + "' holds no frames");
    const std::vector<std::size_t> indices = chosen_frames(options, frames);
    std::printf("%s: %zu frames, analysing %zu (g_eta and q6 within 1.5 (a_i + a_j), 1.5 d at equal radii; "
                "gr_peak_r in d = 2 x the mean radius)\n",
                path.c_str(), frames, indices.size());
    print_header();
    for (std::size_t index : indices) {
      const TrajectorySnapshot snapshot = read_trajectory_frame(path, index);
      analysed.push_back(analyze_snapshot(snapshot));
      print_row(analysed.back(), snapshot.diameter);
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    // Everything up to here is about the input: a missing or foreign file, no frames, a box too
    // small for the neighbour ranges, radii missing.
    std::cerr << "froth analyze: " << e.what() << "\n";
    return exit_invalid_input;
  }
  if (!options.write) return exit_ok;
  const std::filesystem::path dir(options.dir);
  if (std::filesystem::is_directory(dir) && !std::filesystem::exists(dir / "result.json"))
    std::cerr << "froth analyze: warning: " << options.dir
              << " has no result.json (run unfinished?): resuming it into this trajectory will fail on the new "
                 "observables\n";
  try {
    write_structure_observables(path, analysed);
  } catch (const std::exception& e) {
    std::cerr << "froth analyze: cannot write the observables: " << e.what() << "\n";
    return exit_failed;
  }
  if (const auto warning = write_sidecar_or_warning(path)) std::cerr << "froth analyze: warning: " << *warning << "\n";
  std::printf("wrote /observables/{g_eta_mean,g_eta_std,q6_mean,crystalline_fraction,q6,g_eta} for %zu frames to %s\n",
              analysed.size(), path.c_str());
  return exit_ok;
}

}  // namespace

Command add_analyze_command(CLI::App& parent) {
  auto options = std::make_shared<AnalyzeOptions>();
  Command command;
  CLI::App* app = parent.add_subcommand(
      "analyze",
      "Structure of the frames of a trajectory (physics.md 8): per frame the strain, the mean and\n"
      "spread over particles of the local correlation g(eta) of the paper's Eq. 6.1 (neighbours within\n"
      "1.5 d over the ideal-gas count), the mean Steinhardt q6 (FCC 0.5745), the ten Wolde-Frenkel\n"
      "crystalline fraction, and the position (in d) and height of the first peak of g(r). With mixed\n"
      "radii every neighbour range is 1.5 (a_i + a_j) and d is twice the mean radius\n"
      "(docs/polydispersity.md).\n"
      "The box per frame is box/edges with the Lees-Edwards offset of /observables/lees_edwards_offset.\n"
      "Examples:\n"
      "  froth analyze runs/bubbles                 # the last frame of runs/bubbles/trajectory.h5md\n"
      "  froth analyze runs/bubbles --frame 0       # the first frame (negative counts from the end)\n"
      "  froth analyze runs/bubbles --all --write   # every frame, stored in the trajectory\n"
      "--write stores them in the H5MD elements /observables/g_eta_mean, g_eta_std, q6_mean,\n"
      "crystalline_fraction (value [frames]), q6 and g_eta (per particle, value [frames, N]), one\n"
      "entry per trajectory frame: frames analysed earlier keep their values, frames never analysed\n"
      "hold NaN. The file is rewritten atomically and its XDMF sidecar refreshed. Write into finished runs only: a run resumed into the trajectory\n"
      "afterwards refuses its frames (a warning says so when DIR has no result.json).\n"
      "analysis/structure.py plots them.\n"
      "Exit codes: 0 ok, 2 bad input (no file, no frames, frame out of range, box too small), 1 write failed.");
  app->add_option("DIR", options->dir, "run folder holding trajectory.h5md (or the file itself)")->required();
  auto* frame = app->add_option("--frame", options->frame, "frame index to analyse (default -1: the last)");
  auto* all = app->add_flag("--all", options->all, "analyse every frame");
  frame->excludes(all);
  app->add_flag("--write", options->write, "store the results in the trajectory's /observables");
  command.app = app;
  command.run = [options] { return run_analyze(*options); };
  return command;
}

}  // namespace froth::cli
