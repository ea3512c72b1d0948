// The pre-run memory estimate (engine/scenes/memory_estimate.cpp) against what runs measure: it grows
// with what the case runs with, orders cases as their measured peaks do, and covers the peak RSS of
// real `froth run` children without being far above it.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <string>
#include <vector>

#include "../common/run_froth.hpp"
#include "../common/scratch_dir.hpp"
#include "engine/core/parallel.hpp"
#include "engine/scenes/memory_estimate.hpp"

using froth::Json;

namespace {

// bench/memory_estimate.py's cases: three steps of dt 0.01 (inertial 0.0005).
Json shear_case(const std::string& kind, double phi, int count, const std::string& integrator = "euler") {
  const double dt = integrator == "inertial" ? 0.0005 : 0.01;
  return {{"scene", "shear"},
          {"seed", 1},
          {"particles", {{"kind", kind}, {"count", count}, {"phi", phi}}},
          {"run", {{"dt", dt}, {"strain", 3 * dt}, {"steady_from", 0.0}, {"block_strain", dt}, {"sample_every", 1},
                   {"integrator", integrator}}}};
}

Json with(Json user_case, const std::string& section, const std::string& key, const Json& value) {
  user_case[section][key] = value;
  return user_case;
}

Json with_frames(Json user_case) {
  return with(with(std::move(user_case), "output", "trajectory_every", 1), "output", "checkpoint_every", 1);
}

std::int64_t estimate(const Json& user_case, int threads) {
  return froth::estimated_memory_bytes(froth::load_case(user_case), threads);
}

constexpr double mib = 1 << 20;

}  // namespace

TEST(MemoryEstimate, TwoOrMoreThreadsCostMorePerSphereOnceTheLoopsGoParallel) {
  for (const double phi : {0.1, 0.3, 0.5, 0.6}) {
    const Json big = shear_case("sphere", phi, 16000);
    // Measured 2.0-7.9 kB per sphere on two threads against 1.4-3.0 on one.
    EXPECT_GT(estimate(big, 2) - estimate(big, 1), 16000 * 600) << phi;
    // Beyond two threads only a thread's stack and arena (four threads measured 1.3 MB above two).
    EXPECT_EQ(estimate(big, 4) - estimate(big, 2), 2 * (1 << 20)) << phi;
    // Below parallel_minimum_particles the loops stay on one thread: the same per particle.
    const Json small = shear_case("sphere", phi, froth::parallel_minimum_particles - 1);
    EXPECT_EQ(estimate(small, 2) - estimate(small, 1), 1 << 20) << phi;
  }
  // And more for bubbles too, though less (their pair blocks are smaller).
  const Json bubbles = shear_case("bubble", 0.5, 16000);
  const Json spheres = shear_case("sphere", 0.5, 16000);
  EXPECT_GT(estimate(bubbles, 2), estimate(bubbles, 1));
  EXPECT_GT(estimate(spheres, 2) - estimate(spheres, 1), 2 * (estimate(bubbles, 2) - estimate(bubbles, 1)));
  // Thread counts below one are one thread.
  EXPECT_EQ(estimate(spheres, 0), estimate(spheres, 1));
}

TEST(MemoryEstimate, EachLeverMovesTheEstimateAsItMovesTheMeasuredPeak) {
  for (const char* kind : {"bubble", "sphere"})
    for (const int threads : {1, 2}) {
      const Json base = shear_case(kind, 0.3, 16000);
      const std::int64_t euler = estimate(base, threads);
      const std::string where = std::string(kind) + ", " + std::to_string(threads) + " threads";
      EXPECT_GT(estimate(shear_case(kind, 0.5, 16000), threads), euler) << where;  // denser: more pairs
      EXPECT_LT(estimate(shear_case(kind, 0.1, 16000), threads), euler) << where;
      EXPECT_GT(estimate(shear_case(kind, 0.3, 16000, "midpoint"), threads), euler) << where;
      EXPECT_LT(estimate(shear_case(kind, 0.3, 16000, "inertial"), threads), euler) << where;  // no matrix
      EXPECT_GT(estimate(with(base, "solver", "preconditioner", "ssor"), threads), euler) << where;
      EXPECT_GT(estimate(with(base, "solver", "predictor", "linear"), threads), euler) << where;
      EXPECT_LT(estimate(with(base, "solver", "block_precision", "float"), threads), euler) << where;
      EXPECT_GT(estimate(with_frames(base), threads), euler) << where;
      EXPECT_GT(estimate(with(base, "output", "trajectory_every", 100), threads), euler) << where;
    }
}

// Measured peak RSS at N 16000 (bench/memory_estimate.py, 2026-12-23, MiB), in increasing order.
TEST(MemoryEstimate, OrdersCasesAsTheirMeasuredPeaksAndCoversEach) {
  struct Measured {
    const char* what;
    Json user_case;
    int threads;
    double mebibytes;
  };
  const std::vector<Measured> measured = {
      {"inertial bubbles phi 0.1", shear_case("bubble", 0.1, 16000, "inertial"), 1, 23.9},
      {"bubbles phi 0.1", shear_case("bubble", 0.1, 16000), 1, 28.3},
      {"bubbles phi 0.5", shear_case("bubble", 0.5, 16000), 1, 37.7},
      {"spheres phi 0.3", shear_case("sphere", 0.3, 16000), 1, 46.8},
      {"bubbles phi 0.5, 2 threads", shear_case("bubble", 0.5, 16000), 2, 54.5},
      {"spheres phi 0.5", shear_case("sphere", 0.5, 16000), 1, 57.1},
      {"spheres phi 0.5, frames every step", with_frames(shear_case("sphere", 0.5, 16000)), 1, 69.4},
      {"spheres phi 0.3, 2 threads", shear_case("sphere", 0.3, 16000), 2, 80.8},
      {"spheres phi 0.5, float blocks, 2 threads",
       with(shear_case("sphere", 0.5, 16000), "solver", "block_precision", "float"), 2, 98.4},
      {"spheres phi 0.5, 2 threads", shear_case("sphere", 0.5, 16000), 2, 119.0},
      {"spheres phi 0.5, frames every step, 2 threads", with_frames(shear_case("sphere", 0.5, 16000)), 2, 131.1},
      {"spheres phi 0.6, 2 threads", shear_case("sphere", 0.6, 16000), 2, 138.8},
  };
  std::int64_t previous = 0;
  for (const Measured& m : measured) {
    const double ratio = static_cast<double>(estimate(m.user_case, m.threads)) / (m.mebibytes * mib);
    EXPECT_GT(estimate(m.user_case, m.threads), previous) << m.what;
    EXPECT_GE(ratio, 1.0) << m.what;
    EXPECT_LE(ratio, 1.6) << m.what;
    previous = estimate(m.user_case, m.threads);
  }
}

namespace {

// Peak RSS (bytes) of `froth run` on the case, as the kernel counted it for the child.
std::int64_t peak_rss_of_run(const froth::testing::ScratchDir& scratch, const std::string& name, const Json& user_case,
                             int threads) {
  const auto case_file = scratch.write(name + ".json", user_case.dump());
  const pid_t pid = froth::testing::spawn_froth(
      {"run", case_file.string(), "--out", (scratch.dir / name).string(), "-q", "-t", std::to_string(threads),
       "--config-cache", (scratch.dir / "configurations").string()},
      scratch.dir / (name + ".log"));
  int status = 0;
  rusage usage{};
  EXPECT_EQ(::wait4(pid, &status, 0, &usage), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << name << " exit status " << status;
  return static_cast<std::int64_t>(usage.ru_maxrss) * 1024;  // Linux counts it in KiB
}

}  // namespace

// What bench/memory_estimate.py measures, on small cases: the estimate covers the peak, and with the
// old estimate's per-particle cost (one thread's) the two-thread spheres would not be covered.
TEST(MemoryEstimate, CoversThePeakOfRealRunsOnOneAndTwoThreads) {
  const froth::testing::ScratchDir scratch("froth_memest_", "runs");
  constexpr int small = 3000, large = 6000;  // both above parallel_minimum_particles
  struct Run {
    std::string name;
    Json user_case;
    int threads;
    std::int64_t peak = 0;
  };
  std::vector<Run> runs = {
      {"spheres_small_1", shear_case("sphere", 0.5, small), 1},
      {"spheres_1", shear_case("sphere", 0.5, large), 1},
      {"spheres_small_2", shear_case("sphere", 0.5, small), 2},
      {"spheres_2", shear_case("sphere", 0.5, large), 2},
      {"spheres_frames_2", with_frames(shear_case("sphere", 0.5, large)), 2},
      {"bubbles_1", shear_case("bubble", 0.3, large), 1},
      {"bubbles_2", shear_case("bubble", 0.5, large), 2},
  };
  for (Run& run : runs) {
    run.peak = peak_rss_of_run(scratch, run.name, run.user_case, run.threads);
    const std::int64_t estimated = estimate(run.user_case, run.threads);
    EXPECT_GE(estimated, run.peak) << run.name;
    EXPECT_LE(static_cast<double>(estimated), 1.6 * static_cast<double>(run.peak)) << run.name;
  }
  // The per-particle part alone, from two sizes, for the spheres (where threads cost the most): the
  // estimate's slope covers the measured one with its margin (1.25), and is not more than 1.6 x it.
  for (const int threads : {1, 2}) {
    const Run& at_small = runs[threads == 1 ? 0 : 2];
    const Run& at_large = runs[threads == 1 ? 1 : 3];
    const double measured = static_cast<double>(at_large.peak - at_small.peak) / (large - small);
    const double estimated =
        static_cast<double>(estimate(at_large.user_case, threads) - estimate(at_small.user_case, threads)) /
        (large - small);
    EXPECT_GE(estimated, measured) << threads << " threads";
    EXPECT_LE(estimated, 1.6 * measured) << threads << " threads";
  }
  // The old kind of error (one thread's bytes per sphere for two threads) would not cover the peak.
  EXPECT_LT(24 * mib + 1500.0 * large, static_cast<double>(runs[3].peak));
}
