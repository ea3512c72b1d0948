#include "engine/dynamics/conjugate_gradient.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace froth {

double deterministic_dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  constexpr Eigen::Index chunk = 4096;
  const Eigen::Index n = a.size();
  const Eigen::Index chunks = (n + chunk - 1) / chunk;
  std::vector<double> partial(chunks, 0.0);
#pragma omp parallel for schedule(static) if (chunks > 4)
  for (Eigen::Index c = 0; c < chunks; ++c) {
    const Eigen::Index begin = c * chunk;
    const Eigen::Index length = std::min(chunk, n - begin);
    partial[c] = a.segment(begin, length).dot(b.segment(begin, length));
  }
  double sum = 0;
  for (double p : partial) sum += p;
  return sum;
}

namespace {

// The preconditioner's inverse of a diagonal block that Cholesky refused. A block can be singular
// (a bubble with no far field resists only along its pairs' normals): then the pseudo-inverse, so
// that directions without resistance are left to the solver, which handles a consistent singular
// system.
template <int Dof>
Eigen::Matrix<double, Dof, Dof> pseudo_inverse(const Eigen::Matrix<double, Dof, Dof>& block) {
  using Block = Eigen::Matrix<double, Dof, Dof>;
  const Eigen::SelfAdjointEigenSolver<Block> eigen(block);
  const auto& values = eigen.eigenvalues();
  const double largest = values.cwiseAbs().maxCoeff();
  if (!(largest > 0)) return Block::Identity();  // no resistance at all: leave it to the solver to report
  Eigen::Matrix<double, Dof, 1> inverse_values;
  for (int k = 0; k < Dof; ++k) inverse_values(k) = values(k) > 1e-12 * largest ? 1.0 / values(k) : 0.0;
  return eigen.eigenvectors() * inverse_values.asDiagonal() * eigen.eigenvectors().transpose();
}

}  // namespace

template <int Dof>
void ConjugateGradient<Dof>::prepare(const BlockSparseMatrix<Dof>& matrix) {
  const int n = matrix.block_rows();
  inverse_diagonal_.resize(n);
  invertible_.resize(n);
  if (n == 0) return;
  const double* blocks = matrix.diagonal(0).data();
  double* inverses = inverse_diagonal_.front().data();
  for_each_chunk(n, update_chunk, [&](int, int begin, int end) {
    block_kernels::invert_blocks<Dof>(blocks, inverses, invertible_.data(), begin, end);
    for (int i = begin; i < end; ++i)
      if (!invertible_[i]) inverse_diagonal_[i] = pseudo_inverse(matrix.diagonal(i));
  });
}

template <int Dof>
void ConjugateGradient<Dof>::precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z) const {
  z.resize(r.size());
  const int n = static_cast<int>(inverse_diagonal_.size());
  if (n == 0) return;
  const double* blocks = inverse_diagonal_.front().data();
  for_each_chunk(n, update_chunk, [&](int, int begin, int end) {
    block_kernels::block_diagonal_product<Dof>(blocks, r.data(), z.data(), begin, end);
  });
}

template <int Dof>
std::pair<double, double> ConjugateGradient<Dof>::update(double alpha, Eigen::VectorXd& x) {
  // One pass instead of five over the vectors; the chunks' sums are added in chunk order, so the
  // result does not depend on the thread count.
  const int n = static_cast<int>(inverse_diagonal_.size());
  z_.resize(r_.size());
  const int chunks = (n + update_chunk - 1) / update_chunk;
  chunk_sums_.resize(2 * chunks);
  const double* blocks = n > 0 ? inverse_diagonal_.front().data() : nullptr;
  for_each_chunk(n, update_chunk, [&](int c, int begin, int end) {
    block_kernels::cg_update_rows<Dof>(blocks, alpha, p_.data(), q_.data(), x.data(), r_.data(), z_.data(), begin,
                                       end, &chunk_sums_[2 * c]);
  });
  double rr = 0, rz = 0;
  for (int c = 0; c < chunks; ++c) {
    rr += chunk_sums_[2 * c];
    rz += chunk_sums_[2 * c + 1];
  }
  return {rr, rz};
}

template <int Dof>
void ConjugateGradient<Dof>::update_direction(double beta) {
  // In the update's row ranges: each thread writes the rows it will read next, not the whole vector.
  for_each_chunk(static_cast<int>(inverse_diagonal_.size()), update_chunk, [&](int, int begin, int end) {
    const Eigen::Index start = Dof * begin, length = Dof * (end - begin);
    p_.segment(start, length) = z_.segment(start, length) + beta * p_.segment(start, length);
  });
}

template <int Dof>
SolveReport ConjugateGradient<Dof>::solve(const BlockSparseMatrix<Dof>& matrix, const Eigen::VectorXd& b,
                                          Eigen::VectorXd& x, double tolerance, int max_iterations) {
  SolveReport report;
  if (x.size() != b.size()) x = Eigen::VectorXd::Zero(b.size());
  const double b_norm = std::sqrt(deterministic_dot(b, b));
  if (!std::isfinite(b_norm)) {
    report.finite = false;
    return report;
  }
  if (b_norm == 0) {
    x.setZero();
    report.converged = true;
    return report;
  }
  // The recursive residual drifts from the true one: restart from the current x until the true
  // residual meets the tolerance (rarely more than once). The last true residual is the reported one,
  // so a converged solve costs its iterations plus two products.
  constexpr int max_restarts = 4;
  for (int restart = 0;; ++restart) {
    matrix.multiply(x, q_);
    r_ = b - q_;
    double r_norm = std::sqrt(deterministic_dot(r_, r_));
    report.relative_residual = r_norm / b_norm;
    if (!std::isfinite(r_norm) || report.relative_residual <= tolerance || report.iterations >= max_iterations ||
        restart == max_restarts)
      break;
    precondition(r_, z_);
    p_ = z_;
    double rz = deterministic_dot(r_, z_);
    while (r_norm / b_norm > tolerance && report.iterations < max_iterations) {
      matrix.multiply(p_, q_);
      const double pq = deterministic_dot(p_, q_);
      if (!std::isfinite(pq) || pq <= 0) break;
      const double alpha = rz / pq;
      const auto [rr, rz_next] = update(alpha, x);
      r_norm = std::sqrt(rr);
      update_direction(rz_next / rz);
      rz = rz_next;
      ++report.iterations;
    }
  }
  report.finite = std::isfinite(report.relative_residual) && x.allFinite();
  report.converged = report.finite && report.relative_residual <= tolerance;
  return report;
}

template class ConjugateGradient<3>;
template class ConjugateGradient<6>;

}  // namespace froth
