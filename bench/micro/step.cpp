// A whole time step of the engine (Dynamics::step, the case's integrator, euler by default) on the
// same inputs as the kernels, per particle: the yardstick the kernels' sum is compared with. No bytes
// or flops are counted for it (it is the sum of the kernels plus everything else a step does).
#include <benchmark/benchmark.h>

#include "bench/micro/kernels.hpp"
#include "bench/micro/scenario.hpp"
#include "engine/dynamics/dynamics.hpp"

namespace froth::micro {
namespace {

// `preconditioner`: the case's solver.preconditioner (dynamics_step: the default, block_jacobi;
// dynamics_step_ssor: ssor), at the scenario's tolerance.
template <int Dof>
void dynamics_step(benchmark::State& state, int count, double phi, std::string preconditioner) {
  const auto& s = scenario<Dof>(count, phi);
  Case c = s.case_;
  c.solver.preconditioner = std::move(preconditioner);
  Dynamics dynamics(c, s.box, s.positions);
  dynamics.step();  // warm-up: first neighbour build and allocations, and a warm start for the solver
  double iterations = 0;
  for (auto _ : state) iterations += dynamics.step().iterations;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * count));
  state.counters["items"] = count;
  state.counters["bytes_per_item"] = 0;
  state.counters["flops_per_item"] = 0;
  state.counters["cg_iterations_per_step"] = iterations / static_cast<double>(state.iterations());
  state.counters["neighbour_rebuilds"] = static_cast<double>(dynamics.neighbour_rebuilds());
}

}  // namespace

void register_step(int dof, int count, double phi, const std::string& tail) {
  auto* fn = dof == 6 ? dynamics_step<6> : dynamics_step<3>;
  for (const std::string preconditioner : {"block_jacobi", "ssor"}) {
    const std::string name = preconditioner == "ssor" ? "dynamics_step_ssor" : "dynamics_step";
    benchmark::RegisterBenchmark((name + tail).c_str(), fn, count, phi, preconditioner)
        ->MinTime(1.0)  // the first steps after the warm-up are slower (buffers grow): average many
        ->UseRealTime()
        ->MeasureProcessCPUTime()
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace froth::micro
