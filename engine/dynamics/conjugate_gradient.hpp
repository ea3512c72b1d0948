#pragma once
// Block-Jacobi preconditioned conjugate gradients for the symmetric positive definite FLD system.
// Dot products are summed over fixed chunks in a fixed order, so results do not depend on the
// thread count.
#include <Eigen/Core>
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

template <int Dof>
class ConjugateGradient {
 public:
  // Factorises the diagonal blocks for the preconditioner; call after each assembly.
  void prepare(const BlockSparseMatrix<Dof>& matrix);
  // Solves A x = b starting from x (the warm start). |A x - b| / |b| <= tolerance on return if converged.
  SolveReport solve(const BlockSparseMatrix<Dof>& matrix, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                    double tolerance, int max_iterations);

 private:
  void precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z) const;
  // x += alpha p, r -= alpha q, z = M^-1 r; returns {r . r, r . z}.
  std::pair<double, double> update(double alpha, Eigen::VectorXd& x);
  void update_direction(double beta);  // p = z + beta p
  static constexpr int update_chunk = 512;  // particles per parallel range and partial sum
  std::vector<Eigen::Matrix<double, Dof, Dof>> inverse_diagonal_;
  std::vector<unsigned char> invertible_;  // per block: Cholesky succeeded
  Eigen::VectorXd r_, z_, p_, q_;
  std::vector<double> chunk_sums_;
};

// Deterministic parallel dot product (fixed chunking, fixed summation order).
double deterministic_dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

extern template class ConjugateGradient<3>;
extern template class ConjugateGradient<6>;

}  // namespace froth
