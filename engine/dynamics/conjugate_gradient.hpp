#pragma once
// Preconditioned conjugate gradients for the symmetric positive definite FLD system, with the
// block-Jacobi preconditioner (the default) or block SSOR (symmetric block Gauss-Seidel sweeps).
// Dot products are summed over fixed chunks in a fixed order and the SSOR sweeps run in particle
// order on one thread, so results do not depend on the thread count.
#include <Eigen/Core>
#include <optional>
#include <utility>
#include <vector>

#include "engine/dynamics/block_matrix.hpp"

namespace froth {

struct SolveReport {
  int iterations = 0;
  double relative_residual = 0;
  bool converged = false;
  bool finite = true;
};

// M^-1 of the preconditioned CG. block_jacobi: the diagonal blocks' inverses. ssor: M = P (D/omega)^-1
// P^T with P = D/omega + L, applied by a forward and a backward block sweep (symmetric for any omega
// in (0, 2), and positive definite with A).
enum class Preconditioner { block_jacobi, ssor };

template <int Dof>
class ConjugateGradient {
 public:
  // `eisenstat` false: SSOR by its explicit M^-1 even when Eisenstat's form applies (it is taken
  // otherwise at omega 1 whenever every diagonal block has an exact inverse); for tests and
  // measurements.
  void set_preconditioner(Preconditioner kind, double omega = 1.0, bool eisenstat = true) {
    kind_ = kind;
    omega_ = omega;
    eisenstat_ = eisenstat;
  }
  Preconditioner preconditioner() const { return kind_; }
  // Factorises the diagonal blocks for the preconditioner; call after each assembly (and after
  // set_preconditioner). Block Jacobi on a matrix with single-precision pair blocks stores the
  // inverses in single precision too, when every block's rounded inverse is provably still positive
  // definite (else, for that assembly, in double).
  void prepare(const BlockSparseMatrix<Dof>& matrix);
  // Whether the last prepare stored the preconditioner's inverses in single precision.
  bool single_precision_inverses() const { return single_inverses_; }
  // Solves A x = b starting from x (the warm start). |A x - b| / |b| <= tolerance on return if converged.
  // With single-precision pair blocks A is the stored matrix A + E: the solve then stops
  // single_precision_margin below the tolerance, so that the residual against the double A, at most
  // that plus |E x| / |b| (measured <= 3e-8), still meets it; std::invalid_argument for a tolerance
  // below single_precision_minimum (solver.block_precision refuses those, engine/case/case.hpp).
  static constexpr double single_precision_margin = 1e-7;
  static constexpr double single_precision_minimum = 1e-6;
  SolveReport solve(const BlockSparseMatrix<Dof>& matrix, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                    double tolerance, int max_iterations);

 private:
  // SSOR at omega 1 with exact diagonal inverses, by Eisenstat's trick: CG on P^-1 A P^-T, whose
  // product costs one backward and one forward sweep (each stored block read twice, where the plain
  // product and the two sweeps of M^-1 read it three times).
  void solve_eisenstat(const BlockSparseMatrix<Dof>& matrix, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                       double b_norm, double tolerance, int max_iterations, SolveReport& report);
  // A (re)start of either iteration: r = b - A x and its relative norm into `report`; the norm |r|, or
  // nothing when the solve stops here (converged, not finite, out of iterations or of restarts).
  std::optional<double> restart_from_true_residual(const BlockSparseMatrix<Dof>& matrix, const Eigen::VectorXd& b,
                                                   const Eigen::VectorXd& x, double b_norm, double tolerance,
                                                   int max_iterations, int restart, SolveReport& report);
  static constexpr int max_restarts = 4;
  void precondition(const BlockSparseMatrix<Dof>& matrix, const Eigen::VectorXd& r, Eigen::VectorXd& z);
  void ssor(const BlockSparseMatrix<Dof>& matrix, const Eigen::VectorXd& r, Eigen::VectorXd& z);
  // x += alpha p, r -= alpha q, z = M^-1 r; returns {r . r, r . z}.
  std::pair<double, double> update(const BlockSparseMatrix<Dof>& matrix, double alpha, Eigen::VectorXd& x);
  void update_direction(double beta);  // p = z + beta p
  static constexpr int update_chunk = 512;  // particles per parallel range and partial sum
  // Block Jacobi with single-precision inverses, when every block allows it (prepare).
  bool prepare_single_inverses(const BlockSparseMatrix<Dof>& matrix);
  std::vector<Eigen::Matrix<double, Dof, Dof>> inverse_diagonal_;
  std::vector<Eigen::Matrix<float, Dof, Dof>> inverse_single_;  // instead of inverse_diagonal_
  bool single_inverses_ = false;
  int rows_ = 0;  // block rows of the last prepare
  std::vector<unsigned char> invertible_;  // per block: Cholesky succeeded
  Preconditioner kind_ = Preconditioner::block_jacobi;
  double omega_ = 1.0;
  bool eisenstat_ = true;
  Eigen::VectorXd r_, z_, p_, q_;
  bool all_invertible_ = true;  // every diagonal block had its Cholesky inverse: Eisenstat's form applies
  Eigen::VectorXd sweep_, pending_;  // SSOR scratch
  Eigen::VectorXd transformed_r_, t_, u_, lower_t_, lower_w_;  // Eisenstat's CG
  std::vector<double> chunk_sums_;
};

// Deterministic parallel dot product (fixed chunking, fixed summation order).
double deterministic_dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

extern template class ConjugateGradient<3>;
extern template class ConjugateGradient<6>;

}  // namespace froth
