#include "engine/observables/viscosity.hpp"

#include <algorithm>
#include <cmath>

namespace froth {

namespace {

// The block a steady sample belongs to, or -1 for the dropped partial block.
int block_of(double strain, double steady_from, double block_strain, int complete_blocks) {
  // Samples sit at block boundaries up to rounding; nudge so strain 3.0 with blocks of 1 lands in block 3.
  const int block = static_cast<int>(std::floor((strain - steady_from) / block_strain + 1e-9));
  return block < complete_blocks ? block : -1;
}

}  // namespace

std::vector<double> steady_block_means(const std::vector<std::pair<double, double>>& strain_and_eta_r,
                                       double steady_from, double block_strain, double end_strain) {
  const int complete_blocks =
      std::max(0, static_cast<int>(std::floor((end_strain - steady_from) / block_strain + 1e-9)));
  std::vector<double> block_sum(complete_blocks, 0.0);
  std::vector<int> block_count(complete_blocks, 0);
  for (const auto& [strain, eta_r] : strain_and_eta_r) {
    if (strain < steady_from - 1e-12) continue;
    const int block = block_of(strain, steady_from, block_strain, complete_blocks);
    if (block >= 0) {
      block_sum[block] += eta_r;
      ++block_count[block];
    }
  }
  std::vector<double> means;
  for (int b = 0; b < complete_blocks; ++b)
    if (block_count[b] > 0) means.push_back(block_sum[b] / block_count[b]);
  return means;
}

ViscosityEstimate steady_state_viscosity(const std::vector<ViscositySample>& samples, double steady_from,
                                         double block_strain, double end_strain) {
  ViscosityEstimate estimate;
  double sum = 0;
  std::vector<std::pair<double, double>> strain_and_eta_r;
  strain_and_eta_r.reserve(samples.size());
  for (const auto& sample : samples) {
    strain_and_eta_r.emplace_back(sample.strain, sample.eta_r);
    if (sample.strain < steady_from - 1e-12) continue;
    sum += sample.eta_r;
    for (const auto& [name, value] : sample.parts) estimate.parts[name] += value;
    ++estimate.samples;
  }
  if (estimate.samples == 0) {
    estimate.eta_r = NAN;
    estimate.warnings.push_back("no samples after run.steady_from: eta_r undefined");
    return estimate;
  }
  estimate.eta_r = sum / estimate.samples;
  for (auto& [name, value] : estimate.parts) value /= estimate.samples;
  const std::vector<double> means = steady_block_means(strain_and_eta_r, steady_from, block_strain, end_strain);
  estimate.blocks = static_cast<int>(means.size());
  if (estimate.blocks < 2) {
    estimate.warnings.push_back("fewer than 2 steady blocks of run.block_strain: no standard error");
    return estimate;
  }
  double block_mean = 0;
  for (double m : means) block_mean += m;
  block_mean /= estimate.blocks;
  double variance = 0;
  for (double m : means) variance += (m - block_mean) * (m - block_mean);
  variance /= (estimate.blocks - 1);
  estimate.eta_r_stderr = std::sqrt(variance / estimate.blocks);
  return estimate;
}

}  // namespace froth
