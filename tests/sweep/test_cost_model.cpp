// The cost model (sweep/cost_model.cpp) and its reports (sweep/cost_report.cpp): how the estimate
// scales with what a case asks for, and how the dry run and status add it up.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "engine/scenes/memory_estimate.hpp"
#include "sweep/cost_report.hpp"

using froth::Case;
using froth::Json;
using froth::sweep::CaseCost;
using froth::sweep::CaseCostLine;
using froth::sweep::estimate_case_cost;

namespace {

// A Figure 10 study case: N 1000, strain 10 at gdot dt 0.002 (5000 steps), tolerance 1e-4.
Json shear_case(const std::string& kind = "bubble", double phi = 0.3, int count = 1000) {
  return {{"scene", "shear"},
          {"particles", {{"kind", kind}, {"count", count}, {"phi", phi}}},
          {"run", {{"dt", 0.002}, {"strain", 10}, {"steady_from", 2}}},
          {"solver", {{"tolerance", 1e-4}}}};
}

Json with(Json user_case, const std::string& section, const std::string& key, const Json& value) {
  user_case[section][key] = value;
  return user_case;
}

CaseCost cost_of(const Json& user_case, bool cached = true, int threads = 1) {
  return estimate_case_cost(froth::load_case(user_case), cached, threads);
}

}  // namespace

TEST(CostModel, DoublingTheParticlesAboutDoublesTheCost) {
  for (const char* kind : {"bubble", "sphere"}) {
    const double one = cost_of(shear_case(kind, 0.3, 1000)).cpu_seconds;
    const double two = cost_of(shear_case(kind, 0.3, 2000)).cpu_seconds;
    const double eight = cost_of(shear_case(kind, 0.3, 8000)).cpu_seconds;
    // Linear with a slow cache term for spheres (bench/README.md: exponent 1.02-1.16 from 1000 to
    // 64000). A bubble's cost per particle-step is flat from N 1000 to 27 000 (the calibration's size
    // twins at phi 0.1 / 0.3 / 0.5, tolerance 1e-4: 0.243 / 0.523 / 0.867 us at N 1000, 0.244 / 0.514 /
    // 0.871 at 8000), so the fixed per-step overhead leaves its exponent a hair under 1.
    const double lowest_exponent = std::string(kind) == "bubble" ? 0.97 : 1.0;
    EXPECT_GT(two / one, 1.95) << kind;
    EXPECT_LT(two / one, 2.3) << kind;
    EXPECT_GT(std::log(eight / one) / std::log(8.0), lowest_exponent) << kind;
    EXPECT_LT(std::log(eight / one) / std::log(8.0), 1.2) << kind;
  }
}

TEST(CostModel, DenserSuspensionsCostMorePerStep) {
  for (const char* kind : {"bubble", "sphere"}) {
    double previous = 0;
    for (const double phi : {0.1, 0.2, 0.3, 0.4, 0.5}) {
      const CaseCost cost = cost_of(shear_case(kind, phi));
      EXPECT_GT(cost.cpu_seconds, previous) << kind << " phi " << phi;
      previous = cost.cpu_seconds;
    }
    // More pairs per particle: the per-particle cost at phi 0.5 is several times that at 0.1.
    EXPECT_GT(cost_of(shear_case(kind, 0.5)).cpu_seconds / cost_of(shear_case(kind, 0.1)).cpu_seconds, 2.5) << kind;
  }
}

// bench/cost_model/polydisperse.py measured, at N 1000 (the ratio to one size, engine a8855ae): bubbles
// phi 0.3 1.31 / 1.37 / 1.46 / 1.77 at sd/mean 0.05 / 0.1 / 0.2 / 0.3, bubbles phi 0.5 1.28 / 1.34 / 1.42
// up to 0.2; spheres phi 0.5 1.04 / 1.04 / 1.11 at 0.05 / 0.1 / 0.3. The model follows the spread and
// stays within 20 % of those (its largest radius is the median largest of N draws, the runs' was seed 1's).
TEST(CostModel, ASizeSpreadCostsWhatTheBenchMeasured) {
  const auto spread = [](const std::string& kind, double phi, double sd_over_mean) {
    Json user_case = shear_case(kind, phi);
    user_case["particles"]["radius"] = {{"distribution", "lognormal"}, {"mean", 0.5}, {"sd", 0.5 * sd_over_mean}};
    return cost_of(user_case).cpu_seconds / cost_of(shear_case(kind, phi)).cpu_seconds;
  };
  const struct {
    const char* kind;
    double phi, sd_over_mean, measured;
  } points[] = {{"bubble", 0.3, 0.05, 1.31}, {"bubble", 0.3, 0.1, 1.37}, {"bubble", 0.3, 0.2, 1.46},
                {"bubble", 0.3, 0.3, 1.77},  {"bubble", 0.5, 0.05, 1.28}, {"bubble", 0.5, 0.2, 1.42},
                {"sphere", 0.5, 0.05, 1.04}, {"sphere", 0.5, 0.1, 1.04},  {"sphere", 0.5, 0.3, 1.11}};
  for (const auto& point : points) {
    const double ratio = spread(point.kind, point.phi, point.sd_over_mean);
    EXPECT_NEAR(ratio / point.measured, 1.0, 0.2) << point.kind << " phi " << point.phi << " sd/mean " << point.sd_over_mean;
  }
  // Wider spreads and bubbles (their LJ reach scales with the pair) cost more; sd 0 is one size exactly.
  EXPECT_GT(spread("bubble", 0.5, 0.2), spread("bubble", 0.5, 0.1));
  EXPECT_GT(spread("bubble", 0.3, 0.2), spread("sphere", 0.3, 0.2));
  EXPECT_DOUBLE_EQ(spread("sphere", 0.3, 0.0), 1.0);
  Json mix = shear_case("bubble", 0.3);
  mix["particles"]["radius"] = {{"distribution", "bidisperse"}, {"radii", {0.4, 0.8}}, {"number_fractions", {0.5, 0.5}}};
  EXPECT_GT(cost_of(mix).cpu_seconds, cost_of(shear_case("bubble", 0.3)).cpu_seconds);
}

TEST(CostModel, MidpointCostsAboutTwoEulerStepsAndInertialOnlyThePairForces) {
  std::map<std::string, double> inertial_over_euler;
  for (const char* kind : {"bubble", "sphere"}) {
    const double euler = cost_of(shear_case(kind)).cpu_seconds;
    const double midpoint = cost_of(with(shear_case(kind), "run", "integrator", "midpoint")).cpu_seconds;
    const double inertial = cost_of(with(shear_case(kind), "run", "integrator", "inertial")).cpu_seconds;
    // Two evaluations and solves per step, the second warm-started by the first: the calibration's
    // twins measured 1.88 (bubbles) and 1.91 (spheres), the second session's bench 1.65-2.26.
    EXPECT_GT(midpoint / euler, 1.7) << kind;
    EXPECT_LT(midpoint / euler, 2.1) << kind;
    EXPECT_EQ(cost_of(with(shear_case(kind), "run", "integrator", "inertial")).iterations_per_solve, 0) << kind;
    const Json tight_inertial =
        with(with(shear_case(kind), "run", "integrator", "inertial"), "solver", "tolerance", 1e-8);
    // No solve: the tolerance costs nothing.
    EXPECT_NEAR(cost_of(tight_inertial).cpu_seconds, inertial, 1e-12) << kind;
    inertial_over_euler[kind] = inertial / euler;
  }
  // Spheres: no solve, so a fraction of the euler step (speed.py, same run: 0.194 / 0.751 ms = 0.26).
  EXPECT_GT(inertial_over_euler["sphere"], 0.15);
  EXPECT_LT(inertial_over_euler["sphere"], 0.35);
  // Bubbles: the euler step is mostly the direct-force pair pass, which the inertial step keeps.
  EXPECT_GT(inertial_over_euler["bubble"], inertial_over_euler["sphere"]);
  EXPECT_LT(inertial_over_euler["bubble"], 1.0);
}

TEST(CostModel, CostIsLinearInTheStepsTheStrainAndTimeStepGive) {
  const CaseCost base = cost_of(shear_case());
  EXPECT_EQ(base.steps, 5000);  // strain / (shear_rate dt), as the shear scene counts them
  const CaseCost longer = cost_of(with(shear_case(), "run", "strain", 20));
  EXPECT_EQ(longer.steps, 10000);
  EXPECT_NEAR(longer.cpu_seconds / base.cpu_seconds, 2.0, 1e-9);
  const CaseCost slower_flow = cost_of(with(with(shear_case(), "flow", "shear_rate", 0.05), "run", "dt", 0.04));
  EXPECT_EQ(slower_flow.steps, 5000);  // gdot dt the same: the same steps, the same cost
  EXPECT_NEAR(slower_flow.cpu_seconds, base.cpu_seconds, 1e-9 * base.cpu_seconds);
}

TEST(CostModel, TighterToleranceMeansMoreIterationsAndMoreCost) {
  // Iterations per solve at 1e-6 over those at 1e-4, N 1000, euler, block Jacobi, measured apart from
  // the calibration (bench/README.md "Solver levers"): bubbles phi 0.5 7.20 -> 13.42, spheres phi 0.3
  // 8.18 -> 19.02.
  const std::map<std::string, std::pair<double, double>> measured = {{"bubble", {0.5, 13.42 / 7.20}},
                                                                     {"sphere", {0.3, 19.02 / 8.18}}};
  for (const auto& [kind, point] : measured) {
    const CaseCost loose = cost_of(shear_case(kind, point.first));
    const CaseCost tight = cost_of(with(shear_case(kind, point.first), "solver", "tolerance", 1e-6));
    EXPECT_NEAR(tight.iterations_per_solve / loose.iterations_per_solve, point.second, 0.12 * point.second) << kind;
    EXPECT_GT(tight.cpu_seconds, loose.cpu_seconds * 1.1) << kind;
    const CaseCost capped = cost_of(with(with(shear_case(kind), "solver", "tolerance", 1e-12), "solver", "max_iterations", 5));
    EXPECT_EQ(capped.iterations_per_solve, 5) << kind;  // never more than the solver may take
  }
}

TEST(CostModel, SsorHalvesTheIterationsButNotTheStep) {
  // bench/README.md "Solver levers" (N 1000 and 8000, measured apart from the calibration): SSOR takes
  // 2.0-2.3x fewer iterations; one of its iterations costs more (serial sweeps), so a step at 1e-6 is
  // 0.88-0.95 of block Jacobi's, and about even at 1e-4.
  for (const char* kind : {"bubble", "sphere"}) {
    for (const double phi : {0.3, 0.5}) {
      const Json plain = with(shear_case(kind, phi), "solver", "tolerance", 1e-6);
      const CaseCost jacobi = cost_of(plain);
      const CaseCost ssor = cost_of(with(plain, "solver", "preconditioner", "ssor"));
      EXPECT_GT(ssor.iterations_per_solve / jacobi.iterations_per_solve, 1 / 2.3 - 0.03) << kind << phi;
      EXPECT_LT(ssor.iterations_per_solve / jacobi.iterations_per_solve, 1 / 2.0 + 0.03) << kind << phi;
      EXPECT_GT(ssor.cpu_seconds / jacobi.cpu_seconds, 0.8) << kind << phi;
      EXPECT_LT(ssor.cpu_seconds / jacobi.cpu_seconds, 1.05) << kind << phi;
    }
  }
}

TEST(CostModel, LargerSystemsTakeMoreIterations) {
  // The calibration's size twins (N 1000 -> 8000, tolerance 1e-4, block Jacobi, strain 1): bubbles
  // +0.47 to +1.32 iterations per solve, spheres +1.26 to +2.03; the worst cluster of a larger system is
  // worse.
  const auto iterations = [](const std::string& kind, int count) {
    return froth::sweep::estimated_iterations(froth::load_case(shear_case(kind, 0.3, count)));
  };
  EXPECT_GT(iterations("bubble", 8000) - iterations("bubble", 1000), 0.4);
  EXPECT_LT(iterations("bubble", 8000) - iterations("bubble", 1000), 1.4);
  EXPECT_GT(iterations("sphere", 8000) - iterations("sphere", 1000), 1.2);
  EXPECT_LT(iterations("sphere", 8000) - iterations("sphere", 1000), 2.1);
  EXPECT_GE(iterations("sphere", 2), 1.0);  // a two-body scene: never below one iteration
}

TEST(CostModel, IterationsFollowTheMeasuredLinesOfTheCampaigns) {
  // solver.iterations_mean of the Figure 10 study at tolerance 1e-4 (figure10.db): exact bubbles
  // 3.9-4.2 at phi 0.1 and 7.9 at 0.5; published (doubled squeeze) 5.2 and 11.0; full spheres 6.4, 12.5.
  const auto iterations = [](const Json& user_case) { return froth::sweep::estimated_iterations(froth::load_case(user_case)); };
  const Json published = with(shear_case(), "model", "preset", "published");
  EXPECT_NEAR(iterations(shear_case("bubble", 0.1)), 4.0, 0.6);
  EXPECT_NEAR(iterations(shear_case("bubble", 0.5)), 7.9, 0.8);
  EXPECT_NEAR(iterations(with(published, "particles", "phi", 0.1)), 5.2, 0.6);
  EXPECT_NEAR(iterations(with(published, "particles", "phi", 0.5)), 11.0, 1.1);
  EXPECT_NEAR(iterations(shear_case("sphere", 0.1)), 6.4, 0.7);
  EXPECT_NEAR(iterations(shear_case("sphere", 0.5)), 12.5, 1.3);
}

TEST(CostModel, AFigureTenCaseCostsWhatTheStudyMeasured) {
  // The errata ladder's corrected rungs (the Figure 10 study's fidelity: N 1000, 5000 euler steps,
  // tolerance 1e-4), run 2026-12-23 on f0f0248 (/work/runs/cost-check.db), CPU of the stepping loop
  // at gdot 1 and 0.05: exact bubbles 3.00 and 3.08 s at phi 0.3, 4.93 and 5.24 s at phi 0.5; full
  // spheres 4.19 and 4.14 s, 7.43 and 7.03 s. (On 2026-12-16's engine: 5.0-5.6, 8.5-9.8, 5.9, 10.4 s.)
  EXPECT_NEAR(cost_of(shear_case("bubble", 0.3)).cpu_seconds, 3.04, 0.45);
  EXPECT_NEAR(cost_of(shear_case("bubble", 0.5)).cpu_seconds, 5.09, 0.75);
  EXPECT_NEAR(cost_of(shear_case("sphere", 0.3)).cpu_seconds, 4.17, 0.6);
  EXPECT_NEAR(cost_of(shear_case("sphere", 0.5)).cpu_seconds, 7.23, 1.1);
}

TEST(CostModel, TrajectoryFramesAndConfigurationBuildsAreCounted) {
  const CaseCost plain = cost_of(shear_case());
  const CaseCost every_step = cost_of(with(shear_case(), "output", "trajectory_every", 1));
  const CaseCost every_hundred = cost_of(with(shear_case(), "output", "trajectory_every", 100));
  // A frame costs about as much as a step of this size (calibrate.py --measure-frames).
  EXPECT_GT(every_step.cpu_seconds, 1.5 * plain.cpu_seconds);
  EXPECT_GT(every_hundred.cpu_seconds, plain.cpu_seconds);
  EXPECT_LT(every_hundred.cpu_seconds, 1.05 * plain.cpu_seconds);
  const CaseCost built = cost_of(shear_case(), /*cached=*/false);
  EXPECT_GT(built.setup_seconds, 2 * plain.setup_seconds);
  EXPECT_EQ(built.cpu_seconds, plain.cpu_seconds);
  EXPECT_GT(plain.setup_seconds, 0);
  EXPECT_NEAR(built.total_seconds(), built.cpu_seconds + built.setup_seconds, 1e-12);
}

TEST(CostModel, MemoryIsTheEnginesOwnEstimateOnTheWorkersThreads) {
  for (const int count : {100, 1000, 64000})
    for (const int threads : {1, 2, 8}) {
      const Case c = froth::load_case(shear_case("sphere", 0.4, count));
      EXPECT_EQ(estimate_case_cost(c, true, threads).memory_bytes, froth::estimated_memory_bytes(c, threads))
          << count << " particles, " << threads << " threads";
    }
  EXPECT_GT(cost_of(shear_case("bubble", 0.3, 8000)).memory_bytes, cost_of(shear_case("bubble", 0.3, 1000)).memory_bytes);
  // The CPU seconds are one thread's whatever the workers' threads; the memory is not.
  const Json big = shear_case("sphere", 0.5, 64000);
  EXPECT_EQ(cost_of(big, true, 2).cpu_seconds, cost_of(big, true, 1).cpu_seconds);
  EXPECT_GT(cost_of(big, true, 2).memory_bytes, 2 * cost_of(big, true, 1).memory_bytes);
}

TEST(CostModel, ScenesThatDecideTheirLengthAreMarkedAsGuesses) {
  const CaseCost squeeze = cost_of({{"scene", "squeeze"}, {"particles", {{"kind", "bubble"}}}});
  EXPECT_FALSE(squeeze.length_known);
  EXPECT_GT(squeeze.cpu_seconds, 0);
  EXPECT_EQ(squeeze.setup_seconds, 0);  // the scene places its two bodies
  const CaseCost push = cost_of({{"scene", "push"}, {"particles", {{"kind", "bubble"}}}, {"scene_params", {{"duration", 5}}}});
  EXPECT_TRUE(push.length_known);
  EXPECT_EQ(push.steps, 5000);  // duration / dt
  EXPECT_TRUE(cost_of(shear_case()).length_known);
}

TEST(CostReport, WallTimeHandsCasesToTheWorkerThatFreesUpFirst) {
  using froth::sweep::campaign_wall_seconds;
  EXPECT_DOUBLE_EQ(campaign_wall_seconds({10, 10, 10, 10}, 1), 40);
  EXPECT_DOUBLE_EQ(campaign_wall_seconds({10, 10, 10, 10}, 2), 20);
  EXPECT_DOUBLE_EQ(campaign_wall_seconds({30, 10, 10, 10}, 2), 30);  // never below the longest case
  EXPECT_DOUBLE_EQ(campaign_wall_seconds({10, 10, 10}, 8), 10);
  EXPECT_DOUBLE_EQ(campaign_wall_seconds({}, 2), 0);
}

TEST(CostReport, SlurmTimesReadAndWriteSlurmsFormats) {
  using froth::sweep::format_slurm_time;
  using froth::sweep::parse_slurm_time;
  EXPECT_EQ(parse_slurm_time("30"), 1800);
  EXPECT_EQ(parse_slurm_time("30:15"), 1815);
  EXPECT_EQ(parse_slurm_time("2:00:00"), 7200);
  EXPECT_EQ(parse_slurm_time("1-12"), 1.5 * 86400);
  EXPECT_EQ(parse_slurm_time("1-00:30"), 86400 + 1800);
  EXPECT_EQ(parse_slurm_time("1-00:00:10"), 86410);
  EXPECT_FALSE(parse_slurm_time("soon"));
  EXPECT_FALSE(parse_slurm_time("1:2:3:4"));
  EXPECT_FALSE(parse_slurm_time(""));
  EXPECT_EQ(format_slurm_time(600), "0:10:00");
  EXPECT_EQ(format_slurm_time(601), "0:11:00");  // whole minutes, rounded up
  EXPECT_EQ(format_slurm_time(7200), "2:00:00");
  EXPECT_EQ(format_slurm_time(86400 + 3600 + 60), "1-01:01:00");
}

TEST(CostReport, SlurmAdviceDoublesTheLargestCaseAndWarnsOfAShortLimit) {
  CaseCost big;
  big.cpu_seconds = 3000;  // 50 min
  big.memory_bytes = 100ll << 20;
  CaseCost small;
  small.cpu_seconds = 60;
  small.memory_bytes = 30ll << 20;
  const std::vector<CaseCostLine> lines = {{"aaaa", big, std::nullopt, true}, {"bbbb", small, std::nullopt, true},
                                           {"cccc", big, 10.0, false}};
  const std::string advice = froth::sweep::slurm_cost_advice(lines, 2, std::string("0:30:00"));
  EXPECT_NE(advice.find("--time-limit 1:40:00"), std::string::npos) << advice;  // 2 x 50 min
  EXPECT_NE(advice.find("--mem 100M (the memory estimate on 2 threads, margin included)"), std::string::npos) << advice;
  EXPECT_NE(advice.find("~1.70 core-hours (2 tasks x 2 cores)"), std::string::npos) << advice;
  EXPECT_NE(advice.find("warning: --time-limit 0:30:00 is shorter"), std::string::npos) << advice;
  EXPECT_EQ(froth::sweep::slurm_cost_advice(lines, 1, std::string("2:00:00")).find("warning"), std::string::npos);
  // Small cases: at least 10 minutes.
  EXPECT_NE(froth::sweep::slurm_cost_advice({{"bbbb", small, std::nullopt, true}}, 1, std::nullopt)
                .find("--time-limit 0:10:00"),
            std::string::npos);
}

TEST(CostReport, DryRunSummaryAddsWhatIsToRunAndComparesWhatIsDone) {
  CaseCost estimate;
  estimate.cpu_seconds = 20;
  estimate.setup_seconds = 1;
  estimate.memory_bytes = 40'000'000;
  const std::vector<CaseCostLine> lines = {{"aaaa", estimate, std::nullopt, true},
                                           {"bbbb", estimate, std::nullopt, true},
                                           {"cccc", estimate, 25.0, false}};
  EXPECT_EQ(froth::sweep::cost_cell(lines[0]), "~21s");
  EXPECT_EQ(froth::sweep::cost_cell(lines[2]), "25s");  // done: the measurement
  const std::string text = froth::sweep::dry_run_cost_summary(lines, froth::sweep::WorkerShape{2, 1});
  EXPECT_NE(text.find("to run: 2 cases, ~42s CPU; largest ~21s (aaaa); memory up to ~40 MB per worker"),
            std::string::npos) << text;
  EXPECT_NE(text.find("wall time on 2 workers x 1 thread: ~21s, assuming ideal scaling over workers"),
            std::string::npos) << text;
  EXPECT_NE(text.find("done: 1 case took 25s CPU (estimated ~20s, x0.80)"), std::string::npos) << text;
  EXPECT_EQ(froth::sweep::dry_run_cost_summary(lines, std::nullopt).find("wall time"), std::string::npos);
}

TEST(CostReport, StatusSetsEachDoneCaseAgainstItsEstimate) {
  const Json resolved = froth::resolve_case(shear_case());
  const double estimate = estimate_case_cost(froth::case_from_resolved(resolved), true, 1).cpu_seconds;
  auto outcome = [&](const std::string& id, froth::db::CaseStatus status, std::optional<double> cpu) {
    froth::db::CaseOutcome o;
    o.case_id = id;
    o.resolved = resolved;
    o.status = status;
    o.cpu_seconds = cpu;
    return o;
  };
  using froth::db::CaseStatus;
  const std::string text = froth::sweep::status_cost_report(
      {outcome("aaaa", CaseStatus::done, estimate), outcome("bbbb", CaseStatus::done, estimate),
       outcome("cccc", CaseStatus::done, 2 * estimate), outcome("dddd", CaseStatus::queued, std::nullopt),
       outcome("eeee", CaseStatus::failed, std::nullopt)});
  // Sum: 3 estimates against 4 estimates' worth measured.
  EXPECT_NE(text.find("cost: 3 done cases took"), std::string::npos) << text;
  EXPECT_NE(text.find("(x0.75)"), std::string::npos) << text;
  EXPECT_NE(text.find("median 1.00, from 0.50 to 1.00; worst 0.50 (cccc:"), std::string::npos) << text;
  EXPECT_NE(text.find("queued or running: 1 case, ~"), std::string::npos) << text;  // the failed one is not
  EXPECT_EQ(froth::sweep::status_cost_report({}), "");
}
