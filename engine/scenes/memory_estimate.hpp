#pragma once
// How much memory a case will need, estimated before it starts, so a case too large for the machine
// is refused with both numbers instead of being killed by the kernel's OOM killer hours later.
//
// The estimate is linear in the particle count, fitted to the peak RSS of `froth run` measured with
// /usr/bin/time -v (see the constants in memory_estimate.cpp and bench/README.md), with a margin.
#include <cstdint>
#include <optional>
#include <string>

#include "engine/case/case.hpp"

namespace froth {

std::int64_t estimated_memory_bytes(const Case& c);
// The same for a case of `particle_count` particles (the formula depends on nothing else): what
// `froth sweep --dry-run` prints for a case before it runs (sweep/cost_model.cpp).
std::int64_t estimated_memory_bytes(std::int64_t particle_count);

// What this process may still allocate: the smaller of MemAvailable (/proc/meminfo) and the cgroup's
// memory.max minus memory.current, or nothing when neither can be read.
std::optional<std::int64_t> available_memory_bytes();

// "2.81 GB"
std::string format_bytes(std::int64_t bytes);

// Empty when the case fits, else the refusal naming the estimate and the limit. `limit` (--max-memory,
// FROTH_MAX_MEMORY) replaces the available memory when given.
std::string memory_refusal(const Case& c, std::optional<std::int64_t> limit);

}  // namespace froth
