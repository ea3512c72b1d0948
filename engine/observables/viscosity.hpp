#pragma once
// Steady-state relative viscosity from a series of stress samples (physics.md 7): discard the start-up,
// average every steady sample, and estimate the standard error from consecutive strain blocks.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace froth {

struct ViscositySample {
  double strain = 0;
  double eta_r = 0;
  std::map<std::string, double> parts;  // eta_r_parts at this sample; they add up to eta_r
};

struct ViscosityEstimate {
  double eta_r = 0;
  std::optional<double> eta_r_stderr;  // null with fewer than 2 blocks
  std::map<std::string, double> parts;
  int blocks = 0;
  int samples = 0;
  std::vector<std::string> warnings;
};

// The mean eta_r of each complete block of the steady window, in order (empty blocks skipped; a last
// partial block dropped): the blocks the standard error comes from, also what the sweep's drift test
// (sweep/steady_trend.hpp) fits. `strain_and_eta_r`: one (strain, eta_r) per sample.
std::vector<double> steady_block_means(const std::vector<std::pair<double, double>>& strain_and_eta_r,
                                       double steady_from, double block_strain, double end_strain);

// steady_from: strain where averaging starts; block_strain: strain per block; end_strain: the run's
// final strain (a last partial block is dropped from the error estimate).
ViscosityEstimate steady_state_viscosity(const std::vector<ViscositySample>& samples, double steady_from,
                                         double block_strain, double end_strain);

}  // namespace froth
