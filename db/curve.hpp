#pragma once
// Value types of the campaign's curves and fits, as computed by sweep/curves.hpp and stored by
// db/store.hpp. No SQL and no physics here.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace froth::db {

// eta_r = 1 + c1 x + c2 x^2, least squares through (0, 1).
struct QuadraticFit {
  double c1 = 0;
  double c2 = 0;
  double rms_residual = 0;  // sqrt(mean (eta_r - fit)^2), unweighted, over the fitted points
  bool weighted = false;    // true: weights 1/stderr^2 (every point had one)
  int points = 0;
};

// One x value of a curve: its replicas averaged.
struct CurvePoint {
  double x = 0;
  std::optional<double> eta_r;         // mean of the finished replicas; none: nothing finished
  std::optional<double> eta_r_stderr;  // over replicas (2+), else the single run's own
  int replicas_done = 0;
  int replicas_failed = 0;
  int replicas = 0;                    // all replicas, including queued and running ones
  // Finished replicas whose steady window still trends (sweep/steady_trend.hpp), and the mean over the
  // tested replicas of the trend's change across the window, relative to eta_r; none: not tested.
  int replicas_drifting = 0;
  std::optional<double> drift_relative_change;
};

struct Curve {
  int index = 0;
  std::string label;                               // short: `bubble epsilon=0.008 sigma=0.9`
  nlohmann::json group_keys = nlohmann::json::object();  // resolved dotted path -> value
  std::vector<CurvePoint> points;                  // ascending x
  std::optional<QuadraticFit> fit;                 // none: fewer than 2 finished points
};

}  // namespace froth::db
