#pragma once
// When the engine's loops go parallel. A parallel region costs tens of microseconds of thread
// wake-up with sleeping waits (froth's default, cli/main.cpp), which small systems never earn back:
// at N = 1000 two threads took 2x longer than one, at N = 8000 they were 1.24x faster
// (bench/speed.py, part 3). Below this many particles the loops run on the calling thread; the
// results do not depend on it (every parallel sum has a fixed order).
namespace froth {

inline constexpr int parallel_minimum_particles = 2048;

}  // namespace froth
