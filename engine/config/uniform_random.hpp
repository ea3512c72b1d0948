#pragma once
// Random deviates whose values are fixed by the standards alone, so that a configuration is the same
// on every platform and library version: std::mt19937_64's output is specified, while
// std::uniform_real_distribution and std::normal_distribution are not (their algorithms differ
// between standard libraries). Normal deviates use Marsaglia's polar method, which needs only the
// correctly rounded sqrt and log (glibc's log is correctly rounded since 2.28).
#include <cmath>
#include <cstdint>
#include <random>

namespace froth::detail {

class UniformRandom {
 public:
  explicit UniformRandom(std::uint64_t seed) : engine_(seed) {}

  // The 53 top bits as a double in [0, 1), exactly.
  double u01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double symmetric() { return 2 * u01() - 1; }

  // A standard normal deviate (Marsaglia polar method: a point uniform in the unit disc, scaled).
  // Each call draws its own pair of uniforms and uses one coordinate, so a deviate depends on the
  // stream position alone.
  double normal() {
    for (;;) {
      const double x = symmetric(), y = symmetric();
      const double s = x * x + y * y;
      if (s > 0 && s < 1) return x * std::sqrt(-2 * std::log(s) / s);
    }
  }

  // An integer in [0, n), n >= 1 (floor of n u01: the bias is below 2^-53 n, irrelevant here).
  std::uint64_t below(std::uint64_t n) {
    const auto k = static_cast<std::uint64_t>(static_cast<double>(n) * u01());
    return k < n ? k : n - 1;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace froth::detail
