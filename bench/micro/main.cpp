// froth_micro: the kernel micro-suite (issue 7). Usual Google Benchmark flags apply
// (--benchmark_filter, --benchmark_format=json, ...); bench/micro/run.sh turns the JSON into a table.
#include <benchmark/benchmark.h>

#include "bench/micro/kernels.hpp"

int main(int argc, char** argv) {
  using namespace froth::micro;
  register_kernels({1000, 8000}, {0.3, 0.5});
  // Far beyond any cache: the DRAM roof (3 arrays of 64 MiB).
  register_stream("/dram", [] { return 3.0 * 64 * 1024 * 1024; });
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
