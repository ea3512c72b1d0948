#include "engine/dynamics/conjugate_gradient.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

// M = fl(B) is positive definite when |fl(B) - B|_2 < lambda_min(B) = 1 / lambda_max(D). With
// |fl(B) - B|_2 <= |fl(B) - B|_F <= 2^-24 |B|_F and lambda_max(D) <= |D|_F, a sufficient condition is
// 2^-24 |B|_F |D|_F < 1 (a Frobenius condition number below 1.7e7; FLD blocks have 1e1-1e4). It is
// asked with a factor 4 to spare, and refused outright for a block Cholesky refused (pseudo-inverted:
// singular, its rounding could turn a zero eigenvalue negative and break the CG).
template <int Dof>
bool ConjugateGradient<Dof>::prepare_single_inverses(const BlockSparseMatrix<Dof>& matrix) {
  const int n = matrix.block_rows();
  resize_for_overwrite(inverse_single_, n);
  invertible_.resize(n);
  const double* blocks = matrix.diagonal(0).data();
  float* inverses = inverse_single_.front().data();
  for_each_chunk(n, update_chunk, [&](int, int begin, int end) {
    block_kernels::invert_blocks<Dof>(blocks, inverses, invertible_.data(), begin, end);
    for (int i = begin; i < end; ++i) {
      const double bound = 0x1p-24 * inverse_single_[i].template cast<double>().norm() * matrix.diagonal(i).norm();
      if (!(bound < 0.25)) invertible_[i] = 0;
    }
  });
  return std::all_of(invertible_.begin(), invertible_.end(), [](unsigned char ok) { return ok != 0; });
}

template <int Dof>
void ConjugateGradient<Dof>::prepare(const BlockSparseMatrix<Dof>& matrix) {
  const int n = matrix.block_rows();
  rows_ = n;
  single_inverses_ = false;
  if (n > 0 && matrix.single_precision() && kind_ == Preconditioner::block_jacobi) {
    single_inverses_ = prepare_single_inverses(matrix);
    if (single_inverses_) {
      std::vector<Eigen::Matrix<double, Dof, Dof>>().swap(inverse_diagonal_);
      all_invertible_ = true;
      return;
    }
  }
  std::vector<Eigen::Matrix<float, Dof, Dof>>().swap(inverse_single_);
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
  all_invertible_ = std::all_of(invertible_.begin(), invertible_.end(), [](unsigned char ok) { return ok != 0; });
}

template <int Dof>
std::optional<double> ConjugateGradient<Dof>::restart_from_true_residual(const BlockSparseMatrix<Dof>& matrix,
                                                                        const Eigen::VectorXd& b,
                                                                        const Eigen::VectorXd& x, double b_norm,
                                                                        double tolerance, int max_iterations,
                                                                        int restart, SolveReport& report) {
  matrix.multiply(x, q_);
  r_ = b - q_;
  const double r_norm = std::sqrt(deterministic_dot(r_, r_));
  report.relative_residual = r_norm / b_norm;
  if (!std::isfinite(r_norm) || report.relative_residual <= tolerance || report.iterations >= max_iterations ||
      restart == max_restarts)
    return std::nullopt;
  return r_norm;
}

// PCG with M = P D^-1 P^T (SSOR at omega 1: P = D + L, A = P + P^T - D) is CG on A^ = P^-1 A P^-T
// with the inner preconditioner D, and A^ p = t + P^-1 (p - D t) with t = P^-T p: one backward and one
// forward sweep. x follows from x += alpha t (x = P^-T x^), and the true residual r = b - A x from
// A t = p + L t, with L t scattered by the backward sweep: the stopping rule reads the same residual
// as block Jacobi's. z = D r^ is carried by the same recursion (D q = p - L w).
template <int Dof>
void ConjugateGradient<Dof>::solve_eisenstat(const BlockSparseMatrix<Dof>& matrix, const Eigen::VectorXd& b,
                                             Eigen::VectorXd& x, double b_norm, double tolerance, int max_iterations,
                                             SolveReport& report) {
  const block_kernels::SymmetricRows rows = matrix.layout();
  const double* inverses = inverse_diagonal_.front().data();
  const int n = matrix.block_rows();
  const int chunks = (n + update_chunk - 1) / update_chunk;
  chunk_sums_.resize(2 * chunks);
  for (int restart = 0;; ++restart) {
    const std::optional<double> start =
        restart_from_true_residual(matrix, b, x, b_norm, tolerance, max_iterations, restart, report);
    if (!start) break;
    double r_norm = *start;
    // r^ = P^-1 r, and z = D r^ = r - L r^.
    block_kernels::lower_solve<Dof>(rows, inverses, 1.0, r_.data(), transformed_r_.data(), lower_w_.data());
    z_ = r_ - lower_w_;
    double rz = deterministic_dot(transformed_r_, z_);
    double beta = 0.0;
    while (r_norm / b_norm > tolerance && report.iterations < max_iterations) {
      block_kernels::eisenstat_backward<Dof>(rows, inverses, beta, z_.data(), p_.data(), t_.data(), u_.data(),
                                             lower_t_.data());
      const double pq =
          block_kernels::eisenstat_forward<Dof>(rows, inverses, u_.data(), t_.data(), p_.data(), q_.data(),
                                                lower_w_.data());
      if (!std::isfinite(pq) || pq <= 0) break;
      const double alpha = rz / pq;
      for_each_chunk(n, update_chunk, [&](int c, int begin, int end) {
        block_kernels::eisenstat_update<Dof>(alpha, t_.data(), p_.data(), lower_t_.data(), q_.data(), lower_w_.data(),
                                             x.data(), r_.data(), transformed_r_.data(), z_.data(), begin, end,
                                             &chunk_sums_[2 * c]);
      });
      double rr = 0, rz_next = 0;
      for (int c = 0; c < chunks; ++c) {
        rr += chunk_sums_[2 * c];
        rz_next += chunk_sums_[2 * c + 1];
      }
      r_norm = std::sqrt(rr);
      beta = rz_next / rz;
      rz = rz_next;
      ++report.iterations;
    }
  }
}

template <int Dof>
void ConjugateGradient<Dof>::precondition(const BlockSparseMatrix<Dof>& matrix, const Eigen::VectorXd& r,
                                          Eigen::VectorXd& z) {
  if (kind_ == Preconditioner::ssor) return ssor(matrix, r, z);
  z.resize(r.size());
  const int n = rows_;
  if (n == 0) return;
  for_each_chunk(n, update_chunk, [&](int, int begin, int end) {
    if (single_inverses_)
      block_kernels::block_diagonal_product<Dof>(inverse_single_.front().data(), r.data(), z.data(), begin, end);
    else
      block_kernels::block_diagonal_product<Dof>(inverse_diagonal_.front().data(), r.data(), z.data(), begin, end);
  });
}

// z = P^-T (D/omega) P^-1 r. With the exact block inverses (D/omega) P^-1 r is r - L P^-1 r, but a
// pseudo-inverted block breaks that identity and with it the symmetry: the middle factor is applied
// as written.
template <int Dof>
void ConjugateGradient<Dof>::ssor(const BlockSparseMatrix<Dof>& matrix, const Eigen::VectorXd& r,
                                  Eigen::VectorXd& z) {
  const int n = matrix.block_rows();
  z.resize(r.size());
  sweep_.resize(r.size());
  pending_.resize(r.size());
  if (n == 0) return;
  const block_kernels::SymmetricRows rows = matrix.layout();
  const double* inverses = inverse_diagonal_.front().data();
  block_kernels::lower_solve<Dof>(rows, inverses, omega_, r.data(), sweep_.data(), pending_.data());
  block_kernels::block_diagonal_product<Dof>(rows.diagonal, sweep_.data(), pending_.data(), 0, n);
  if (omega_ != 1.0) pending_ /= omega_;
  block_kernels::upper_solve<Dof>(rows, inverses, omega_, pending_.data(), z.data(), nullptr);
}

template <int Dof>
std::pair<double, double> ConjugateGradient<Dof>::update(const BlockSparseMatrix<Dof>& matrix, double alpha,
                                                         Eigen::VectorXd& x) {
  // One pass instead of five over the vectors; the chunks' sums are added in chunk order, so the
  // result does not depend on the thread count.
  const int n = rows_;
  z_.resize(r_.size());
  const int chunks = (n + update_chunk - 1) / update_chunk;
  chunk_sums_.resize(2 * chunks);
  if (kind_ == Preconditioner::ssor) {
    for_each_chunk(n, update_chunk, [&](int c, int begin, int end) {
      chunk_sums_[c] = block_kernels::cg_step_rows<Dof>(alpha, p_.data(), q_.data(), x.data(), r_.data(), begin, end);
    });
    double rr = 0;
    for (int c = 0; c < chunks; ++c) rr += chunk_sums_[c];
    ssor(matrix, r_, z_);
    return {rr, deterministic_dot(r_, z_)};
  }
  for_each_chunk(n, update_chunk, [&](int c, int begin, int end) {
    if (single_inverses_)
      block_kernels::cg_update_rows<Dof>(inverse_single_.front().data(), alpha, p_.data(), q_.data(), x.data(),
                                         r_.data(), z_.data(), begin, end, &chunk_sums_[2 * c]);
    else
      block_kernels::cg_update_rows<Dof>(inverse_diagonal_.front().data(), alpha, p_.data(), q_.data(), x.data(),
                                         r_.data(), z_.data(), begin, end, &chunk_sums_[2 * c]);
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
  for_each_chunk(rows_, update_chunk, [&](int, int begin, int end) {
    const Eigen::Index start = Dof * begin, length = Dof * (end - begin);
    p_.segment(start, length) = z_.segment(start, length) + beta * p_.segment(start, length);
  });
}

template <int Dof>
SolveReport ConjugateGradient<Dof>::solve(const BlockSparseMatrix<Dof>& matrix, const Eigen::VectorXd& b,
                                          Eigen::VectorXd& x, double requested_tolerance, int max_iterations) {
  if (matrix.single_precision() && !(requested_tolerance >= single_precision_minimum))
    throw std::invalid_argument("single-precision pair blocks need a solver tolerance of at least 1e-06");
  const double tolerance =
      matrix.single_precision() ? requested_tolerance - single_precision_margin : requested_tolerance;
  if (rows_ != matrix.block_rows() || (single_inverses_ && kind_ != Preconditioner::block_jacobi))
    throw std::logic_error("ConjugateGradient::solve: prepare the preconditioner for this matrix first");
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
  if (kind_ == Preconditioner::ssor && eisenstat_ && omega_ == 1.0 && all_invertible_ && matrix.block_rows() > 0) {
    const Eigen::Index size = b.size();
    for (Eigen::VectorXd* v : {&transformed_r_, &t_, &u_, &lower_t_, &lower_w_, &z_, &p_, &q_}) v->resize(size);
    solve_eisenstat(matrix, b, x, b_norm, tolerance, max_iterations, report);
    report.finite = std::isfinite(report.relative_residual) && x.allFinite();
    report.converged = report.finite && report.relative_residual <= tolerance;
    return report;
  }
  for (int restart = 0;; ++restart) {
    const std::optional<double> start =
        restart_from_true_residual(matrix, b, x, b_norm, tolerance, max_iterations, restart, report);
    if (!start) break;
    double r_norm = *start;
    precondition(matrix, r_, z_);
    p_ = z_;
    double rz = deterministic_dot(r_, z_);
    while (r_norm / b_norm > tolerance && report.iterations < max_iterations) {
      matrix.multiply(p_, q_);
      const double pq = deterministic_dot(p_, q_);
      if (!std::isfinite(pq) || pq <= 0) break;
      const double alpha = rz / pq;
      const auto [rr, rz_next] = update(matrix, alpha, x);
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
