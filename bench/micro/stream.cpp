// The measured memory-bandwidth roof: STREAM-like triad (a = b + s c: 24 B and 2 flops per element)
// and copy (a = b: 16 B, 0 flops), OpenMP-parallel like the kernels. Bytes follow STREAM's rule (no
// write-allocate read counted), as do the kernels' counts, so the ratio is like for like.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "bench/micro/kernels.hpp"

namespace froth::micro {
namespace {

struct Arrays {
  std::vector<double> a, b, c;
  explicit Arrays(std::size_t n) : a(n), b(n), c(n) {
    const auto size = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static)  // first touch by the threads that use them
    for (std::int64_t i = 0; i < size; ++i) {
      a[i] = 0;
      b[i] = 1;
      c[i] = 2;
    }
  }
};

void set_counters(benchmark::State& state, double elements, double bytes_per_element, double flops_per_element) {
  using benchmark::Counter;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * elements));
  state.counters["bytes_per_second"] =
      Counter(elements * bytes_per_element, Counter::kIsIterationInvariantRate, Counter::kIs1000);
  state.counters["flops_per_second"] =
      Counter(elements * flops_per_element, Counter::kIsIterationInvariantRate, Counter::kIs1000);
  state.counters["items"] = elements;
  state.counters["bytes_per_item"] = bytes_per_element;
  state.counters["flops_per_item"] = flops_per_element;
}

void triad(benchmark::State& state, const std::function<double()>& footprint) {
  const auto n = static_cast<std::int64_t>(std::max(1.0, footprint() / 24));
  Arrays v(static_cast<std::size_t>(n));
  double* a = v.a.data();
  const double* b = v.b.data();
  const double* c = v.c.data();
  const double scale = 3.0;
  for (auto _ : state) {
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) a[i] = b[i] + scale * c[i];
    benchmark::ClobberMemory();
  }
  set_counters(state, static_cast<double>(n), 24, 2);
}

void copy(benchmark::State& state, const std::function<double()>& footprint) {
  const auto n = static_cast<std::int64_t>(std::max(1.0, footprint() / 16));
  Arrays v(static_cast<std::size_t>(n));
  double* a = v.a.data();
  const double* b = v.b.data();
  for (auto _ : state) {
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) a[i] = b[i];
    benchmark::ClobberMemory();
  }
  set_counters(state, static_cast<double>(n), 16, 0);
}

}  // namespace

void register_stream(const std::string& tail, std::function<double()> footprint_bytes) {
  benchmark::RegisterBenchmark(("triad" + tail).c_str(), triad, footprint_bytes)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("copy" + tail).c_str(), copy, footprint_bytes)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMicrosecond);
}

}  // namespace froth::micro
