#include "engine/scenes/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace froth {

namespace {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char buffer[32];
  const int s = static_cast<int>(seconds + 0.5);
  if (s >= 3600)
    std::snprintf(buffer, sizeof buffer, "%dh%02dm", s / 3600, (s / 60) % 60);
  else if (s >= 60)
    std::snprintf(buffer, sizeof buffer, "%dm%02ds", s / 60, s % 60);
  else
    std::snprintf(buffer, sizeof buffer, "%ds", s);
  return buffer;
}

}  // namespace

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, bool terminal)
    : label_(std::move(label)), terminal_(terminal), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

void Progress::update(double fraction, const std::string& detail) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double left = fraction > 0 ? elapsed * (1 - fraction) / fraction : NAN;
  const int percent = static_cast<int>(100 * fraction);
  if (terminal_) {
    if (now - last_draw_ < std::chrono::milliseconds(200) && percent < 100) return;
    last_draw_ = now;
    constexpr int width = 30;
    const int filled = static_cast<int>(width * fraction);
    std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%  %s  left %s   ", label_.c_str(), filled,
                 "##############################", width - filled, "", percent, detail.c_str(),
                 format_duration(left).c_str());
    std::fflush(stderr);
    return;
  }
  if (percent / 5 == last_percent_ / 5) return;
  last_percent_ = percent;
  std::fprintf(stderr, "%s %3d%%  %s  elapsed %s  left %s\n", label_.c_str(), percent, detail.c_str(),
               format_duration(elapsed).c_str(), format_duration(left).c_str());
}

void Progress::finish(const std::string& detail) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s%s done  %s  in %s\n", terminal_ ? "\r" : "", label_.c_str(), detail.c_str(),
               format_duration(elapsed).c_str());
}

}  // namespace froth
