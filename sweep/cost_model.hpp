#pragma once
// What a case will cost before it runs: CPU seconds of one thread and peak memory, from its resolved
// case. `froth sweep --dry-run` prints it per case and for the campaign; `froth status` sets it
// against what the finished cases measured (docs/campaigns.md "Cost before it runs").
//
// The model (coefficients and their sources in cost_model.cpp, fitted by bench/cost_model/calibrate.py):
// CG iterations per solve from kind, lubrication model, phi, tolerance, N and preconditioner; a step's
// CPU per particle from kind, phi and those iterations (pairs per particle grow with phi; an SSOR
// iteration costs more than a block-Jacobi one); midpoint about twice euler, inertial its own pair-force
// line (no solve); times steps and N; plus trajectory and checkpoint frames and building the starting
// configuration when it is not cached. Not modelled: threads (the estimate is one thread's CPU) and
// solver.block_precision float (within a few % at N <= 8000, bench/README.md).
#include <cstdint>

#include "engine/case/case.hpp"

namespace froth::sweep {

struct CaseCost {
  // The stepping loop's CPU on one thread: what result.json's `cpu_seconds` measures.
  double cpu_seconds = 0;
  // Building the starting configuration (or reading it from the cache): result.json's `setup_seconds`.
  double setup_seconds = 0;
  // Peak memory on the worker's threads: engine/scenes/memory_estimate.hpp, the number `froth run`
  // compares with --max-memory.
  std::int64_t memory_bytes = 0;
  std::int64_t steps = 0;
  double iterations_per_solve = 0;  // 0 for `inertial` (no solve)
  // False for a scene that decides its own length (squeeze; push without a duration): then `steps`
  // is a typical count and the cost a guess.
  bool length_known = true;

  double total_seconds() const { return cpu_seconds + setup_seconds; }
};

// `configuration_cached`: the case's starting configuration is already in the configuration cache
// (or another case of the campaign builds it first), so it is read, not built. `threads`: the
// worker's OpenMP threads (`froth run --threads`), which the memory depends on (not the CPU seconds:
// they are one thread's).
CaseCost estimate_case_cost(const Case& c, bool configuration_cached, int threads);

// The estimated CG iterations per solve (at least 1, at most solver.max_iterations).
double estimated_iterations(const Case& c);

}  // namespace froth::sweep
