#pragma once
// Realistic inputs for the micro-benchmarks: a resolved shear case (the engine's defaults for the
// kind), a configuration from the engine's builder (random placement + FIRE), and the neighbour
// list, lubricated pairs, filled resistance matrix and right-hand side the dynamics would assemble
// from them at strain 0. Built once per (kind, N, phi) and shared by every kernel.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "engine/case/case.hpp"
#include "engine/dynamics/block_matrix.hpp"
#include "engine/dynamics/pair_resistance.hpp"
#include "engine/geometry/box.hpp"
#include "engine/geometry/neighbours.hpp"
#include "engine/interactions/far_field.hpp"
#include "engine/interactions/lubrication.hpp"

namespace froth::micro {

struct ScenarioKey {
  ParticleKind kind;
  int count;
  double phi;

  int dof() const { return kind == ParticleKind::sphere ? 6 : 3; }
  // "sphere/N1000/phi0.3": the benchmark name's tail, parsed back by run.sh.
  std::string label() const;
};

// A pair inside the lubrication cutoff: its indices and minimum-image vector x_j - x_i.
struct LubricatedPair {
  int i, j;
  Vec3 r;
};

template <int Dof>
struct Scenario {
  Case case_;
  LeesEdwardsBox box{Vec3(1, 1, 1), 0};
  Positions positions;
  double neighbour_range = 0;  // as the dynamics: max(2a + h_cut, direct cutoffs, 2a)
  double neighbour_skin = 0;   // 0.3 a, as the dynamics
  std::vector<PairIndex> neighbour_pairs;
  std::vector<LubricatedPair> lubricated;
  Mat3 strain_rate = Mat3::Zero();
  std::unique_ptr<LubricationModel> lubrication;
  FarFieldCoefficients far_field;
  std::vector<PairResistance<Dof>> resistances;  // one per lubricated pair
  BlockSparseMatrix<Dof> matrix;                 // R_iso + R_lub, as the dynamics fills it
  Eigen::VectorXd rhs;                           // pair drives (no direct forces: they do not change the matrix)
};

// Built on first use (configurations are cached as HDF5 files in $FROTH_MICRO_CACHE, default
// ./micro-configurations, so repeated runs skip the FIRE minimisation).
const Scenario<3>& bubble_scenario(int count, double phi);
const Scenario<6>& sphere_scenario(int count, double phi);

template <int Dof>
const Scenario<Dof>& scenario(int count, double phi) {
  if constexpr (Dof == 3)
    return bubble_scenario(count, phi);
  else
    return sphere_scenario(count, phi);
}

// The physics-level step of the kernels, for reuse: coefficients of every lubricated pair and
// pair_resistance, written into `out` (resized).
template <int Dof>
void evaluate_pairs(const Scenario<Dof>& s, std::vector<PairResistance<Dof>>& out);

// The same through pair_resistance_blocks (R_11, R_22, R_12 only), the dynamics' path since 74c6b79.
template <int Dof>
void evaluate_pair_blocks(const Scenario<Dof>& s, std::vector<PairResistanceBlocks<Dof>>& out);

// set_pattern + block writes, exactly as the dynamics fills R_lub + R_iso from pair resistances.
template <int Dof>
void fill_matrix(const Scenario<Dof>& s, const std::vector<PairResistance<Dof>>& resistances,
                 BlockSparseMatrix<Dof>& matrix);

}  // namespace froth::micro
