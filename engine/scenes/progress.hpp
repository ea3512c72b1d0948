#pragma once
// Progress on stderr: a live bar on a terminal, a plain line every few percent otherwise.
#include <chrono>
#include <string>

namespace froth {

class Progress {
 public:
  explicit Progress(std::string label, bool terminal);
  // fraction in [0, 1]; `detail` e.g. "strain 3.2  eta_r 1.84".
  void update(double fraction, const std::string& detail);
  void finish(const std::string& detail);

 private:
  std::string label_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  int last_percent_ = -1;
};

// Whether stderr is a terminal.
bool stderr_is_terminal();

}  // namespace froth
