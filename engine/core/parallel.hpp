#pragma once
// When the engine's loops go parallel. A parallel region costs tens of microseconds of thread
// wake-up with sleeping waits (froth's default, cli/main.cpp), which small systems never earn back:
// at N = 1000 two threads took 2x longer than one, at N = 8000 they were 1.24x faster
// (bench/speed.py, part 3). Below this many particles the loops run on the calling thread; the
// results do not depend on it (every parallel sum has a fixed order).
#include <algorithm>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace froth {

inline constexpr int parallel_minimum_particles = 2048;

// The most threads a parallel region may have, and the calling thread's index in its region (1 and 0
// without OpenMP).
inline int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}
inline int thread_index() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

// Whether a loop over `particles` items runs on several threads. Loops with a cheaper serial form
// (the scatter product) take it whenever this is false; both forms give the same bits.
inline bool runs_parallel(int particles) { return particles >= parallel_minimum_particles && max_threads() > 1; }

// Calls work(chunk_index, begin, end) on the consecutive ranges of `chunk` items covering [0, count),
// on several threads when runs_parallel(count). Fixed ranges: a result summed per chunk and then in
// chunk order does not depend on the thread count.
template <class Work>
void for_each_chunk(int count, int chunk, Work&& work) {
  const int chunks = (count + chunk - 1) / chunk;
#pragma omp parallel for schedule(static) if (runs_parallel(count))
  for (int c = 0; c < chunks; ++c) work(c, c * chunk, std::min(count, (c + 1) * chunk));
}

}  // namespace froth
