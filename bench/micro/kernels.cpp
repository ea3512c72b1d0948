// The hot kernels of one FLD step on realistic inputs (scenario.hpp), each with its bytes and flops
// per item counted by hand, so that the gap to the measured memory bandwidth (stream.cpp) shows.
//
// Counting rules: bytes are the compulsory traffic (every array the kernel must read or write, once,
// 8 B per double, 4 B per int); re-reads that a cache may or may not catch are named in the comment.
// Flops are floating-point adds, multiplies, divisions and square roots of the arithmetic the code
// writes; sign flips and copies are not flops; a log is counted as one (it costs ~20).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "bench/micro/kernels.hpp"
#include "bench/micro/scenario.hpp"
#include "engine/dynamics/conjugate_gradient.hpp"

namespace froth::micro {
namespace {

struct Cost {
  double items = 0;  // per call of the kernel
  double bytes = 0;  // per call
  double flops = 0;  // per call
};

void report(benchmark::State& state, const Cost& cost) {
  using benchmark::Counter;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * cost.items));
  state.counters["bytes_per_second"] = Counter(cost.bytes, Counter::kIsIterationInvariantRate, Counter::kIs1000);
  state.counters["flops_per_second"] = Counter(cost.flops, Counter::kIsIterationInvariantRate, Counter::kIs1000);
  // Plain (per call) values, read back by run.sh.
  state.counters["items"] = cost.items;
  state.counters["bytes_per_item"] = cost.bytes / cost.items;
  state.counters["flops_per_item"] = cost.flops / cost.items;
}

// ---- neighbour build, per particle ----------------------------------------------------------------
// Per particle: read its position (24 B) for binning, write cell index and member slot (8 B) and
// read them back in the candidate loop (8 B): 40 B. Per found pair (within range + skin): 8 B into
// the per-row list, 8 B copied to the list, 16 B read+written by the sort (one pass, a lower bound).
// Per candidate distance (every j > i in the 27 cells around i's): 3 (x_j - x_i) + 11 (Lees-Edwards
// minimum image: 3 divisions, 4 multiply-subtracts; the 3 nearbyint not counted) + 5 (|r|^2) = 19
// flops; the x_j it reads is mostly in cache (27 cells of positions), so no bytes are counted for it.
Cost neighbour_cost(int n, std::size_t pairs, const LeesEdwardsBox& box, double reach) {
  double cells = 1;
  for (int d = 0; d < 3; ++d) cells *= std::max(1.0, std::floor(box.lengths()[d] / reach));
  const double candidates = 0.5 * n * (27.0 * n / cells - 1.0);
  return {static_cast<double>(n), 40.0 * n + 32.0 * static_cast<double>(pairs), 19.0 * candidates};
}

template <int Dof>
void neighbour_build(benchmark::State& state, int count, double phi) {
  const auto& s = scenario<Dof>(count, phi);
  NeighbourList list(s.neighbour_range, s.neighbour_skin);
  list.rebuild(s.positions, s.box);  // warm-up: first-touch allocation is not the kernel
  for (auto _ : state) {
    list.rebuild(s.positions, s.box);
    benchmark::DoNotOptimize(list.pairs().data());
  }
  report(state, neighbour_cost(count, s.neighbour_pairs.size(), s.box, s.neighbour_range + s.neighbour_skin));
  state.counters["pairs_per_particle"] = 2.0 * s.neighbour_pairs.size() / count;
}

// ---- pair evaluation, per lubricated pair ----------------------------------------------------------
// Coefficients: |r| (5 + sqrt), floored gap (2), n = r / |r| (3), then sphere `full`: xi, L = -log xi,
// squeeze 7, slide 1, pump 5, lever 1 = 27 flops + 1 log; bubble `exact`: 16 flops + 1 log.
// pair_resistance<6>: N = n n^T 9, E n 15, n.E n 5, squeeze drive 6, P 9, UU 27, UW 10, WW_common 11,
// WW_relative 27, W11/W12 18, slide drive 16, torque drive 12, drive sums 6 = 171 flops (the 7
// negated blocks are sign flips). pair_resistance<3>: N 9, E n 15, n.E n 5, drive 6, K 9 = 44.
// Bytes: read the pair (i, j, r: 32 B), write its PairResistance: (2 Dof)^2 + 2 Dof doubles =
// 1248 B (Dof 6) / 336 B (Dof 3).
template <int Dof>
constexpr double pair_flops = Dof == 6 ? 27 + 171 : 16 + 44;
template <int Dof>
constexpr double pair_bytes = 32 + 8.0 * (4 * Dof * Dof + 2 * Dof);

template <int Dof>
void pair_evaluation(benchmark::State& state, int count, double phi) {
  const auto& s = scenario<Dof>(count, phi);
  std::vector<PairResistance<Dof>> out;
  evaluate_pairs(s, out);  // warm-up: first-touch allocation (40 MB at N 8000) is not the kernel
  for (auto _ : state) {
    evaluate_pairs(s, out);
    benchmark::DoNotOptimize(out.data());
  }
  const double pairs = static_cast<double>(s.lubricated.size());
  report(state, {pairs, pairs * pair_bytes<Dof>, pairs * pair_flops<Dof>});
  state.counters["pairs_per_particle"] = 2.0 * pairs / count;
}

// pair_resistance_blocks: the same flops (the full matrix's negated copies were never counted), but it
// writes R_11, R_22, R_12 and the drive: 3 Dof^2 + 2 Dof doubles = 960 B (Dof 6) / 264 B (Dof 3), + 32 B read.
template <int Dof>
constexpr double pair_blocks_bytes = 32 + 8.0 * (3 * Dof * Dof + 2 * Dof);

template <int Dof>
void pair_blocks(benchmark::State& state, int count, double phi) {
  const auto& s = scenario<Dof>(count, phi);
  std::vector<PairResistanceBlocks<Dof>> out;
  evaluate_pair_blocks(s, out);  // warm-up
  for (auto _ : state) {
    evaluate_pair_blocks(s, out);
    benchmark::DoNotOptimize(out.data());
  }
  const double pairs = static_cast<double>(s.lubricated.size());
  report(state, {pairs, pairs * pair_blocks_bytes<Dof>, pairs * pair_flops<Dof>});
}

// ---- BSR fill (set_pattern + block writes), per lubricated pair ------------------------------------
// B = 8 Dof^2 bytes per block (288 / 72). Compulsory per pair: read the pair (32 B) and its
// (2 Dof)^2 resistance (4B), write its one stored off-diagonal block (B; the transpose is stored too
// only for threaded products), its column index (4 B) and its lower-row entry (block, column and
// slot: 12 B): 5B + 48 B. Per particle: write the diagonal block (B) and two row starts (8 B).
// What the code moves besides: set_pattern reads the pair list twice and zeroes the diagonal blocks
// before they are accumulated (B per particle), the diagonal quarters are read again in the serial
// loop (2B per pair) and accumulated read+write (4B), the far field reads+writes the diagonal (2B per
// particle). This kernel fills from the 12x12 PairResistance; the engine fills from the blocks
// (PairResistanceBlocks), reading 3B + drive instead of 4B per pair.
// Flops: 2 Dof^2 per pair (diagonal +=), 3 (bubble) / 6 (sphere) per particle (far field).
template <int Dof>
Cost fill_cost(int n, double pairs) {
  const double block = 8.0 * Dof * Dof;
  return {pairs, pairs * (5 * block + 48) + n * (block + 8), pairs * 2.0 * Dof * Dof + n * Dof};
}

template <int Dof>
void bsr_fill(benchmark::State& state, int count, double phi) {
  const auto& s = scenario<Dof>(count, phi);
  BlockSparseMatrix<Dof> matrix;
  fill_matrix(s, s.resistances, matrix);  // warm-up: later fills reuse the storage, as in a run
  for (auto _ : state) {
    fill_matrix(s, s.resistances, matrix);
    benchmark::DoNotOptimize(&matrix.diagonal(0));
  }
  report(state, fill_cost<Dof>(count, static_cast<double>(s.lubricated.size())));
}

// ---- BSR matrix-vector product, per stored block ---------------------------------------------------
// Symmetric storage: each pair's block is stored once and, on one thread, read once and applied twice
// (y_i += A_ij x_j, y_j += A_ij^T x_i). Per stored block: the block (8 Dof^2: 288 B / 72 B) and the x
// segments it multiplies (8 Dof per product: 48 / 24 B; counted per product as the task asks, though
// x (N Dof doubles, <= 384 kB here) is mostly cached, so this is an upper bound of the x traffic);
// off-diagonal blocks also their column index (4 B). Per block row: y segment written (8 Dof) and its
// row start (4 B). Flops: 2 Dof^2 per product: 72 / 18 for a diagonal block, twice that for an
// off-diagonal one. With threads the product gathers per row from stored transposes instead, reading
// each off-diagonal block's bytes twice: the counts below are the one-thread ones.
template <int Dof>
Cost multiply_cost(int n, double stored_blocks) {
  const double off_diagonal = stored_blocks - n;
  const double block = 8.0 * Dof * Dof, segment = 8.0 * Dof;
  return {stored_blocks, n * (block + segment) + off_diagonal * (block + 2 * segment + 4) + n * (segment + 4),
          n * 2.0 * Dof * Dof + off_diagonal * 4.0 * Dof * Dof};
}

template <int Dof>
void bsr_multiply(benchmark::State& state, int count, double phi) {
  const auto& s = scenario<Dof>(count, phi);
  Eigen::VectorXd y(s.rhs.size());
  s.matrix.multiply(s.rhs, y);  // warm-up
  for (auto _ : state) {
    s.matrix.multiply(s.rhs, y);
    benchmark::DoNotOptimize(y.data());
  }
  report(state, multiply_cost<Dof>(count, static_cast<double>(s.matrix.stored_blocks())));
}

// ---- PCG: preconditioner set-up per particle, one iteration per unknown ----------------------------
// prepare: per particle read the diagonal block and write its inverse (2 x 8 Dof^2); Cholesky
// Dof^3 / 3 + two triangular solves with Dof right-hand sides 2 Dof^3 = 7/3 Dof^3 flops (504 / 63),
// the pseudo-inverse fallback (singular blocks) not counted.
// One iteration (n = N Dof unknowns): the product (multiply_cost) + p.q 16n + the fused update
// (x += a p, r -= a q, z = M r, r.r and r.z in one pass: reads x, p, r, q 32n and the preconditioner
// blocks 8 Dof^2 N, writes x, r, z 24n) + p = z + b p 24n = product + 96n + 8 Dof^2 N bytes; flops:
// product + 2 Dof^2 N (preconditioner) + 3 x 2n (dots) + 3 x 2n (updates). The solve's start and end (one product and one residual each, per restart)
// are not counted: about 2 iterations' worth, a few % of a solve.
template <int Dof>
Cost iteration_cost(int n, double stored_blocks) {
  const double unknowns = static_cast<double>(n) * Dof;
  const Cost product = multiply_cost<Dof>(n, stored_blocks);
  return {unknowns, product.bytes + 96 * unknowns + 8.0 * Dof * Dof * n,
          product.flops + 2.0 * Dof * Dof * n + 12 * unknowns};
}

template <int Dof>
void cg_prepare(benchmark::State& state, int count, double phi) {
  const auto& s = scenario<Dof>(count, phi);
  ConjugateGradient<Dof> cg;
  cg.prepare(s.matrix);  // warm-up
  for (auto _ : state) cg.prepare(s.matrix);
  report(state, {static_cast<double>(count), count * 16.0 * Dof * Dof, count * 7.0 / 3.0 * Dof * Dof * Dof});
}

// A full solve from zero to the case's tolerance (a time step warm-starts and needs fewer
// iterations); items are unknowns x iterations, so time per item is one iteration per unknown.
template <int Dof>
void cg_solve(benchmark::State& state, int count, double phi) {
  const auto& s = scenario<Dof>(count, phi);
  ConjugateGradient<Dof> cg;
  cg.prepare(s.matrix);
  Eigen::VectorXd x;
  SolveReport last = cg.solve(s.matrix, s.rhs, x, s.case_.solver.tolerance, s.case_.solver.max_iterations);
  for (auto _ : state) {
    x.setZero(s.rhs.size());
    last = cg.solve(s.matrix, s.rhs, x, s.case_.solver.tolerance, s.case_.solver.max_iterations);
    benchmark::DoNotOptimize(x.data());
  }
  if (!last.converged) state.SkipWithError("solve did not converge");
  Cost per_iteration = iteration_cost<Dof>(count, static_cast<double>(s.matrix.stored_blocks()));
  const double iterations = last.iterations;
  report(state, {per_iteration.items * iterations, per_iteration.bytes * iterations, per_iteration.flops * iterations});
  state.counters["cg_iterations"] = iterations;
}

template <int Dof>
void register_scenario(int count, double phi) {
  const ScenarioKey key{Dof == 6 ? ParticleKind::sphere : ParticleKind::bubble, count, phi};
  std::string tail = "/";  // not "/" + label(): GCC 12 -Wrestrict false positive
  tail += key.label();
  auto add = [&](const std::string& kernel, void (*fn)(benchmark::State&, int, double)) {
    benchmark::RegisterBenchmark((kernel + tail).c_str(), fn, count, phi)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMicrosecond);
  };
  add("neighbour_build", neighbour_build<Dof>);
  add("pair_evaluation", pair_evaluation<Dof>);
  add("pair_blocks", pair_blocks<Dof>);
  add("bsr_fill", bsr_fill<Dof>);
  add("bsr_multiply", bsr_multiply<Dof>);
  add("cg_prepare", cg_prepare<Dof>);
  add("cg_solve", cg_solve<Dof>);
  register_step(Dof, count, phi, tail);
  // The roof at the same footprint as the product (the same cache level holds both).
  register_stream(tail, [count, phi] {
    const auto& s = scenario<Dof>(count, phi);
    return multiply_cost<Dof>(count, static_cast<double>(s.matrix.stored_blocks())).bytes;
  });
}

}  // namespace

void register_kernels(const std::vector<int>& counts, const std::vector<double>& phis) {
  for (int count : counts)
    for (double phi : phis) {
      register_scenario<6>(count, phi);
      register_scenario<3>(count, phi);
    }
}

}  // namespace froth::micro
