#pragma once
// How much memory a case will need, estimated before it starts, so a case too large for the machine
// is refused with both numbers instead of being killed by the kernel's OOM killer hours later.
//
// The estimate is a fixed part plus N times bytes per particle, the bytes a function of what the case
// runs with (kind, phi, integrator, solver options, frames written, and whether its loops run on
// several threads), fitted to the peak RSS of `froth run` measured with /usr/bin/time -v
// (bench/memory_estimate.py prints the measurements against this estimate; the tables are in
// memory_estimate.cpp), with a margin.
#include <cstdint>
#include <optional>
#include <string>

#include "engine/case/case.hpp"

namespace froth {

// The case run on `threads` OpenMP threads (`froth run --threads`, a sweep worker's threads). Two or
// more threads cost more per particle once the loops go parallel (engine/core/parallel.hpp): the
// parallel assembly keeps per-pair blocks that one thread does not need.
std::int64_t estimated_memory_bytes(const Case& c, int threads);

// The phi the estimates use: the case's, or the one its inline positions and box give.
double estimated_volume_fraction(const Case& c);

// What this process may still allocate: the smaller of MemAvailable (/proc/meminfo) and the cgroup's
// memory.max minus memory.current, or nothing when neither can be read.
std::optional<std::int64_t> available_memory_bytes();

// "2.81 GB"
std::string format_bytes(std::int64_t bytes);

// Empty when the case fits on `threads` threads, else the refusal naming the estimate and the limit.
// `limit` (--max-memory, FROTH_MAX_MEMORY) replaces the available memory when given.
std::string memory_refusal(const Case& c, int threads, std::optional<std::int64_t> limit);

}  // namespace froth
