#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "cli/commands.hpp"
#include "engine/case/case.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/scenes/progress.hpp"
#include "engine/scenes/run_files.hpp"
#include "engine/scenes/scene.hpp"

namespace froth::cli {

namespace {

volatile std::sig_atomic_t stop_signal = 0;
void on_stop_signal(int signal) { stop_signal = signal; }

struct RunOptions {
  std::string case_path;
  std::string out_dir;
  std::string config_cache;
  int threads = 0;
  bool quiet = false;
};

Json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CaseError(path, "cannot open the case file");
  try {
    return Json::parse(in);
  } catch (const Json::parse_error& e) {
    throw CaseError(path, std::string("not valid JSON: ") + e.what());
  }
}

int set_threads(int requested) {
#ifdef _OPENMP
  if (requested > 0) omp_set_num_threads(requested);
  return omp_get_max_threads();
#else
  (void)requested;
  return 1;
#endif
}

int run_case(const RunOptions& options) {
  Case c;
  const SceneEntry* scene = nullptr;
  try {
    c = load_case(read_json_file(options.case_path));
    scene = find_scene(c.scene);
    if (!scene) throw CaseError("scene", "no such scene (got \"" + c.scene + "\")");
  } catch (const CaseError& e) {
    std::cerr << "froth run: invalid case " << options.case_path << ": " << e.what() << "\n";
    return exit_invalid_input;
  }
  std::filesystem::create_directories(options.out_dir);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  RunContext context;
  context.out_dir = options.out_dir;
  context.config_cache_dir = options.config_cache;
  context.threads = set_threads(options.threads);
  context.stop_requested = [] { return stop_signal != 0; };
  Progress progress(c.scene + " " + c.case_id, stderr_is_terminal());
  if (!options.quiet) context.progress = &progress;
  Json result;
  try {
    result = scene->run(c, context);
  } catch (const CaseError& e) {
    // Found only once the run starts, e.g. --out holding another case's checkpoint.
    std::cerr << "froth run: " << e.what() << "\n";
    return exit_invalid_input;
  } catch (const std::exception& e) {
    // Errors the case validation could not foresee (e.g. a configuration that cannot be built).
    std::cerr << "froth run: " << e.what() << "\n";
    result = {{"status", "failed"}, {"reason", e.what()}, {"case_id", c.case_id}, {"case", c.resolved}};
  }
  if (result.value("status", "") == "interrupted") {
    // The checkpoint holds the state; no result yet. A rerun of the same command resumes.
    std::cerr << "\nfroth run: interrupted at step " << result.value("step", 0) << ", checkpoint written to "
              << checkpoint_path(options.out_dir) << "; run the same command again to resume\n";
    return 128 + static_cast<int>(stop_signal);
  }
  const std::string result_path = (std::filesystem::path(options.out_dir) / "result.json").string();
  write_text_atomically(result_path, result.dump(2) + "\n");
  // The result supersedes the checkpoint.
  std::filesystem::remove(checkpoint_path(options.out_dir));
  const bool ok = result.value("status", "") == "ok";
  if (!options.quiet) {
    std::ostringstream summary;
    if (ok && result.contains("eta_r") && !result["eta_r"].is_null()) summary << "eta_r " << result["eta_r"];
    if (!ok) summary << "failed: " << result.value("reason", "");
    progress.finish(summary.str());
  }
  return ok ? exit_ok : exit_failed;
}

}  // namespace

Command add_run_command(CLI::App& parent) {
  auto options = std::make_shared<RunOptions>();
  Command command;
  command.app = parent.add_subcommand(
      "run",
      "Run one case and write DIR/result.json (and, when output.trajectory_every > 0, the trajectory\n"
      "DIR/trajectory.h5md with its ParaView sidecar DIR/trajectory.xdmf; docs/outputs.md).\n"
      "The case JSON is resolved against its preset's defaults (see docs/case-reference.md); unknown keys\n"
      "and out-of-range values are refused, naming the JSON path.\n"
      "Scenes: shear (viscosity), squeeze (two bodies pushed together), push (a bubble through a gate).\n"
      "Shear runs checkpoint every output.checkpoint_every steps and on Ctrl-C/SIGTERM: the same command\n"
      "run again resumes bit for bit; a DIR holding another case is refused.\n"
      "Exit status: 0 ok; 1 the simulation failed (result.json says why); 2 invalid input (nothing written);\n"
      "128+signal interrupted (checkpoint written).\n"
      "Example: froth run campaigns/examples/bubbles-phi0.3.json --out runs/phi0.3");
  command.app->add_option("case", options->case_path, "case JSON file")->required()->check(CLI::ExistingFile);
  command.app->add_option("--out,-o", options->out_dir, "output directory (created if missing)")->required();
  command.app->add_option("--threads,-t", options->threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::NonNegativeNumber);
  command.app->add_option("--config-cache", options->config_cache,
                          "directory of cached initial configurations, reused across cases with the same "
                          "phi, size and seed");
  command.app->add_flag("--quiet,-q", options->quiet, "no progress on stderr");
  command.run = [options] { return run_case(*options); };
  return command;
}

}  // namespace froth::cli
