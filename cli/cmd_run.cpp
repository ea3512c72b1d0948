#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "cli/commands.hpp"
#include "engine/case/case.hpp"
#include "engine/case/json_file.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/io/file_lock.hpp"
#include "engine/scenes/memory_estimate.hpp"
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
  std::uint64_t max_memory = 0;  // bytes; 0: the memory available
  bool quiet = false;
};

// --out must be (or become) a writable directory; anything else is refused as invalid input before
// any work, naming the option.
void prepare_out_dir(const std::string& out_dir) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(out_dir, error);
  if (!error && !fs::is_directory(out_dir, error))
    throw CaseError("--out", "must name a directory; " + out_dir + " is a file");
  if (error) throw CaseError("--out", "cannot create the directory " + out_dir + ": " + error.message());
  if (::access(out_dir.c_str(), W_OK | X_OK) != 0)
    throw CaseError("--out", "directory " + out_dir + " is not writable: " + std::strerror(errno));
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
    prepare_out_dir(options.out_dir);
  } catch (const CaseError& e) {
    std::cerr << "froth run: invalid case " << options.case_path << ": " << e.what() << "\n";
    return exit_invalid_input;
  }
  const std::optional<std::int64_t> limit =
      options.max_memory > 0 ? std::optional<std::int64_t>(static_cast<std::int64_t>(options.max_memory)) : std::nullopt;
  // The estimate depends on the thread count (threaded assembly keeps more per pair): the run's own.
  const int threads = set_threads(options.threads);
  if (const std::string refusal = memory_refusal(c, threads, limit); !refusal.empty()) {
    std::cerr << "froth run: cannot run " << options.case_path << ": " << refusal << "\n";
    return exit_cannot_run;
  }
  // One process computes a case folder at a time (a sweep's worker runs under its driver's lock).
  std::optional<FileLock> folder_lock;
  try {
    const std::filesystem::path lock_path = std::filesystem::path(options.out_dir) / "froth.lock";
    if (!FileLock::held_by_token(lock_path)) {
      auto lock = FileLock::try_acquire(lock_path, "froth run " + options.case_path);
      if (const auto* holder = std::get_if<LockHolder>(&lock)) {
        std::cerr << "froth run: " << options.out_dir << " is in use by " << holder->describe()
                  << "; wait for it or choose another --out\n";
        return exit_cannot_run;
      }
      folder_lock.emplace(std::get<FileLock>(std::move(lock)));
    }
  } catch (const std::exception& e) {
    std::cerr << "froth run: cannot run: " << e.what() << "\n";
    return exit_cannot_run;
  }
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  RunContext context;
  context.out_dir = options.out_dir;
  context.config_cache_dir = options.config_cache;
  context.threads = threads;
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
  } catch (const IoError& e) {
    // A trajectory or checkpoint write failed: the disk's fault, not the physics'. No result.json: the
    // case is to be run again once there is room (it resumes from the last good checkpoint).
    std::cerr << "froth run: I/O failure, the case could not run to its end: " << e.what() << "\n";
    return exit_cannot_run;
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
  try {
    write_text_atomically(result_path, result.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::cerr << "froth run: I/O failure, the result could not be written: " << e.what() << "\n";
    return exit_cannot_run;
  }
  // The result supersedes the checkpoint.
  std::error_code ignored;
  std::filesystem::remove(checkpoint_path(options.out_dir), ignored);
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
      "DIR is locked (DIR/froth.lock) while the case runs: a second run on the same DIR is refused.\n"
      "Exit status: 0 ok; 1 the simulation failed (result.json says why); 2 invalid input, including an\n"
      "--out that is not a writable directory (nothing written); 3 could not run: DIR in use, not enough\n"
      "memory, or a write failed (disk full, I/O error; no result.json, run again to resume);\n"
      "128+signal interrupted (checkpoint written).\n"
      "Example: froth run campaigns/examples/bubbles-phi0.3.json --out runs/phi0.3");
  command.app->add_option("case", options->case_path, "case JSON file")->required()->check(CLI::ExistingFile);
  command.app->add_option("--out,-o", options->out_dir, "output directory (created if missing)")->required();
  command.app->add_option("--threads,-t", options->threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::NonNegativeNumber);
  command.app->add_option("--config-cache", options->config_cache,
                          "directory of cached initial configurations, reused across cases with the same "
                          "phi, size and seed");
  command.app->add_option("--max-memory", options->max_memory,
                          "refuse the case (exit 3) if its memory estimate exceeds this, e.g. 8G (default: the "
                          "memory available)")
      ->envname("FROTH_MAX_MEMORY")
      ->transform(CLI::AsSizeValue(false));
  command.app->add_flag("--quiet,-q", options->quiet, "no progress on stderr");
  command.run = [options] { return run_case(*options); };
  return command;
}

}  // namespace froth::cli
