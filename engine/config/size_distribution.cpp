#include "engine/config/size_distribution.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "engine/core/vec.hpp"

namespace froth {
namespace {

std::string shortest(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument("size distribution: " + message); }

bool positive_finite(double x) { return x > 0 && std::isfinite(x); }

}  // namespace

double SizeDistribution::number_mean_radius() const {
  if (kind == SizeDistributionKind::bidisperse) return number_fractions[0] * radii[0] + number_fractions[1] * radii[1];
  return mean;
}

double SizeDistribution::mean_volume_ratio() const {
  switch (kind) {
    case SizeDistributionKind::monodisperse: return 1.0;
    case SizeDistributionKind::lognormal: {
      const double spread = sd / mean;
      return std::pow(1 + spread * spread, 3);
    }
    case SizeDistributionKind::bidisperse: {
      const double a = number_mean_radius();
      double sum = 0;
      for (int k = 0; k < 2; ++k) sum += number_fractions[k] * std::pow(radii[k] / a, 3);
      return sum;
    }
  }
  return 1.0;
}

void SizeDistribution::validate() const {
  switch (kind) {
    case SizeDistributionKind::monodisperse:
      if (!positive_finite(mean)) fail("the radius must be positive, got " + shortest(mean));
      return;
    case SizeDistributionKind::lognormal:
      if (!positive_finite(mean)) fail("the mean must be positive, got " + shortest(mean));
      if (!(sd >= 0 && sd <= max_lognormal_spread * mean))
        fail("sd must be in [0, " + shortest(max_lognormal_spread) + " mean], got " + shortest(sd));
      return;
    case SizeDistributionKind::bidisperse:
      for (int k = 0; k < 2; ++k) {
        if (!positive_finite(radii[k])) fail("the radii must be positive, got " + shortest(radii[k]));
        if (!(number_fractions[k] >= 0 && number_fractions[k] <= 1))
          fail("number fractions must be in [0, 1], got " + shortest(number_fractions[k]));
      }
      if (!(radii[0] <= radii[1])) fail("the radii must be ascending");
      if (radii[1] > max_bidisperse_ratio * radii[0])
        fail("the radius ratio must be at most " + shortest(max_bidisperse_ratio));
      if (std::abs(number_fractions[0] + number_fractions[1] - 1) > 1e-9) fail("number fractions must sum to 1");
      return;
  }
}

std::string SizeDistribution::key() const {
  switch (kind) {
    case SizeDistributionKind::monodisperse: return "";
    case SizeDistributionKind::lognormal: return "lognormal-sd" + shortest(sd);
    case SizeDistributionKind::bidisperse:
      return "bidisperse-r" + shortest(radii[0]) + "-" + shortest(radii[1]) + "-x" + shortest(number_fractions[0]) +
             "-" + shortest(number_fractions[1]);
  }
  return "";
}

std::vector<double> sample_reduced_radii(const SizeDistribution& distribution, double reference_radius, int count,
                                         detail::UniformRandom& random) {
  const double diameter = 2 * reference_radius;
  std::vector<double> radii(static_cast<std::size_t>(std::max(count, 0)), 0.5);
  switch (distribution.kind) {
    case SizeDistributionKind::monodisperse: break;
    case SizeDistributionKind::lognormal: {
      const double spread = distribution.sd / distribution.mean;
      const double s = std::sqrt(std::log1p(spread * spread)), mu = -0.5 * s * s;
      const double mean = distribution.mean / diameter;
      for (auto& r : radii) r = mean * std::exp(mu + s * random.normal());
      break;
    }
    case SizeDistributionKind::bidisperse: {
      const auto first = static_cast<std::size_t>(std::lround(distribution.number_fractions[0] * count));
      for (std::size_t i = 0; i < radii.size(); ++i) radii[i] = distribution.radii[i < first ? 0 : 1] / diameter;
      for (std::size_t i = radii.size(); i > 1; --i) std::swap(radii[i - 1], radii[random.below(i)]);
      break;
    }
  }
  return radii;
}

RadiusStatistics radius_statistics(const std::vector<double>& radii) {
  RadiusStatistics s;
  if (radii.empty()) return s;
  const auto n = static_cast<double>(radii.size());
  double sum = 0;
  for (double r : radii) sum += r;
  s.mean = sum / n;
  double squares = 0;
  for (double r : radii) squares += (r - s.mean) * (r - s.mean);
  s.sd = std::sqrt(squares / n);
  const auto [low, high] = std::minmax_element(radii.begin(), radii.end());
  s.min = *low;
  s.max = *high;
  return s;
}

bool equal_radii(const std::vector<double>& radii) {
  return std::all_of(radii.begin(), radii.end(), [&](double r) { return r == radii.front(); });
}

double total_sphere_volume(const std::vector<double>& radii) {
  double sum = 0;
  for (double r : radii) sum += r * r * r;
  return 4.0 / 3.0 * pi * sum;
}

}  // namespace froth
