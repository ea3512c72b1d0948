#pragma once
// Registration of the micro-benchmarks (kernels.cpp: engine kernels, stream.cpp: bandwidth roof).
#include <functional>
#include <string>
#include <vector>

namespace froth::micro {

// Every engine kernel for spheres and bubbles at each (N, phi), named "<kernel>/<kind>/N<N>/phi<phi>".
void register_kernels(const std::vector<int>& counts, const std::vector<double>& phis);

// STREAM-like triad and copy named "triad<tail>", "copy<tail>", whose arrays together hold
// footprint_bytes() bytes (evaluated when the benchmark first runs).
void register_stream(const std::string& tail, std::function<double()> footprint_bytes);

}  // namespace froth::micro
