#pragma once
// Registration of the micro-benchmarks (kernels.cpp: engine kernels, stream.cpp: bandwidth roof).
#include <functional>
#include <string>
#include <vector>

namespace froth::micro {

// Every engine kernel for spheres and bubbles at each (N, phi), named "<kernel>/<kind>/N<N>/phi<phi>".
void register_kernels(const std::vector<int>& counts, const std::vector<double>& phis);

// A whole Dynamics::step, named "dynamics_step<tail>" (step.cpp).
void register_step(int dof, int count, double phi, const std::string& tail);

// STREAM-like triad and copy named "triad<tail>", "copy<tail>", whose arrays together hold
// footprint_bytes() bytes (evaluated when the benchmark first runs).
void register_stream(const std::string& tail, std::function<double()> footprint_bytes);

}  // namespace froth::micro
