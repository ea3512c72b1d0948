#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"

namespace froth::cli {
namespace {

// What each name draws (the scripts in analysis/, each with its own --help).
const std::map<std::string, std::string>& plots() {
  static const std::map<std::string, std::string> names = {
      {"figure10", "eta_r vs phi per curve with the fitted quadratic, from a campaign (--db, --campaign)"},
      {"snapshot", "a trajectory frame seen along z, discs coloured by stress, g_eta or q6 (DIR...)"},
      {"series", "eta_r vs strain with the steady window and block means (DIR...)"},
      {"squeeze", "gap vs time of squeeze runs against the analytic curve (DIR...)"},
      {"structure", "mean q6, crystalline fraction and g(eta) vs strain after froth analyze --write (DIR...)"},
      {"tradeoff", "the fidelity study: eta_r error vs cost per knob (--db, --campaign)"},
  };
  return names;
}

// The analysis/ folder: $FROTH_ANALYSIS_DIR, else the one of the source tree froth was built from.
std::filesystem::path analysis_dir() {
  if (const char* given = std::getenv("FROTH_ANALYSIS_DIR")) return given;
  return FROTH_ANALYSIS_DIR;
}

// The plots need numpy, matplotlib and h5py: the Debian packages live in /usr/bin/python3, which a
// pyenv or venv python3 earlier on PATH may not see. The first interpreter that has them wins.
std::optional<std::string> python_with_packages() {
  for (const char* candidate : {"/usr/bin/python3", "python3"}) {
    const std::string probe = std::string(candidate) + " -c 'import numpy, matplotlib, h5py' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return std::string(candidate);
  }
  return std::nullopt;
}

int run_plot(const std::vector<std::string>& arguments) {
  if (arguments.empty() || plots().count(arguments.front()) == 0) {
    std::cerr << "froth plot: name one of:";
    for (const auto& [name, what] : plots()) std::cerr << " " << name;
    std::cerr << (arguments.empty() ? "" : " (not '" + arguments.front() + "')") << "\n";
    return exit_invalid_input;
  }
  const std::filesystem::path script = analysis_dir() / (arguments.front() + ".py");
  if (!std::filesystem::exists(script)) {
    std::cerr << "froth plot: " << script.string() << " is missing (set FROTH_ANALYSIS_DIR to froth's analysis/)\n";
    return exit_invalid_input;
  }
  const auto python = python_with_packages();
  if (!python) {
    std::cerr << "froth plot: no python3 with numpy, matplotlib and h5py: run scripts/setup.sh\n";
    return exit_invalid_input;
  }
  std::vector<std::string> words{*python, script.string()};
  words.insert(words.end(), arguments.begin() + 1, arguments.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  execvp(argv[0], argv.data());  // returns only on failure; the script's exit code is froth's
  std::cerr << "froth plot: cannot start " << *python << "\n";
  return exit_failed;
}

std::string plot_help() {
  std::string text =
      "Draw one of the paper's pictures with the scripts in analysis/ (Python 3 with numpy, matplotlib\n"
      "and h5py; froth finds the interpreter that has them). Everything after NAME goes to the script:\n"
      "`froth plot NAME --help` shows its options. The image format follows the extension of --out.\n";
  for (const auto& [name, what] : plots()) text += "  " + name + std::string(11 - name.size(), ' ') + what + "\n";
  text +=
      "Examples:\n"
      "  froth plot figure10 --db froth.db --campaign figure10-quick --out fig10.png\n"
      "  froth plot snapshot runs/bubbles --pair --color q6 --out first-last.png\n"
      "  froth plot series runs/bubbles --out series.pdf\n"
      "Exit codes: the script's; 2 for an unknown NAME or no suitable Python.";
  return text;
}

}  // namespace

Command add_plot_command(CLI::App& parent) {
  Command command;
  CLI::App* app = parent.add_subcommand("plot", "Draw a picture (figure10, snapshot, series, ...) from runs or a database");
  app->footer(plot_help());
  app->prefix_command();
  command.app = app;
  command.run = [app] { return run_plot(app->remaining()); };
  return command;
}

}  // namespace froth::cli
