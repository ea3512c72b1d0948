#pragma once
// The solver's hot loops on raw column-major Dof x Dof blocks (Eigen's layout), compiled twice: for
// the portable baseline and for AVX2, chosen at run time by what the CPU supports. Both builds do the
// same floating-point operations in the same order (no FMA, no reassociation), so a result does not
// depend on which one ran: a portable binary stays reproducible across the nodes of a cluster.
namespace froth::block_kernels {

// A symmetric block matrix with each off-diagonal block stored once, as (i, j) with i < j.
// Row i's products visit: the blocks (c, i), c < i, transposed, in increasing c; the diagonal block;
// the blocks (i, j), j > i, in increasing j. Every product, serial or parallel, sums in that order.
// Row-parallel products read better from copies of those blocks stored in row order (contiguous per
// row) than from the upper blocks of other rows; both give the same bits.
// The off-diagonal blocks are stored in double (upper, lower) or, with solver.block_precision float,
// in single precision (upper_single, lower_single; upper and lower are then null): the kernels widen
// each entry to double exactly and compute in double, so both builds still agree bit for bit.
struct SymmetricRows {
  int rows = 0;
  const double* diagonal = nullptr;    // rows blocks
  const double* upper = nullptr;       // the (i, j) blocks, i < j, row by row
  const int* upper_start = nullptr;    // rows + 1 offsets into upper / upper_column
  const int* upper_column = nullptr;   // j of each upper block
  const int* lower_start = nullptr;    // rows + 1 offsets into lower_block / lower_column
  const int* lower_block = nullptr;    // for row j: the upper block (c, j), c < j
  const int* lower_column = nullptr;   // its c
  const double* lower = nullptr;       // optional: copies of those blocks in row j's order
  const float* upper_single = nullptr;  // single precision: upper's blocks
  const float* lower_single = nullptr;  // single precision, optional: lower's copies
};

// y = A x on rows [begin, end), each row gathering its own sum (row ranges may run in parallel).
template <int Dof>
void symmetric_product_rows(const SymmetricRows& a, const double* x, double* y, int begin, int end);
// y = A x on one thread, each stored block read once: y_i += A_ij x_j and y_j += A_ij^T x_i.
// The same bits as symmetric_product_rows.
template <int Dof>
void symmetric_product_scatter(const SymmetricRows& a, const double* x, double* y);
// y_i = B_i x_i for rows [begin, end) (the block-Jacobi preconditioner). Real: double, or float for
// inverses stored in single precision (widened exactly, computed in double).
template <int Dof, class Real>
void block_diagonal_product(const Real* blocks, const double* x, double* y, int begin, int end);

// One conjugate-gradient update on rows [begin, end): x += alpha p, r -= alpha q, z = B r with the
// preconditioner's blocks B (double or float), and sums = {r . r, r . z} over these rows in row order.
template <int Dof, class Real>
void cg_update_rows(const Real* inverse_blocks, double alpha, const double* p, const double* q, double* x,
                    double* r, double* z, int begin, int end, double sums[2]);

// The SSOR preconditioner's triangular sweeps with P = D / omega + L, one thread, rows in order (so
// the bits do not depend on the thread count); inverse_blocks are the diagonal blocks' (pseudo-)
// inverses B_i. Forward: y = P^-1 v (y_i = omega B_i (v_i - (L y)_i)), and pending = L y on return
// (scratch of the vector's size). Backward: z = P^-T v (z_i = omega B_i (v_i - (L^T z)_i)), and,
// unless lower_product is null, lower_product = L z.
template <int Dof>
void lower_solve(const SymmetricRows& a, const double* inverse_blocks, double omega, const double* v, double* y,
                 double* pending);
template <int Dof>
void upper_solve(const SymmetricRows& a, const double* inverse_blocks, double omega, const double* v, double* z,
                 double* lower_product);

// Eisenstat's CG for SSOR at omega 1 (P = D + L; conjugate_gradient.cpp), one thread, rows in order.
// Backward: p = z + beta p (p = z at beta 0), t = P^-T p, u = p - D t (= L^T t), lower_t = L t.
// Forward: q = t + P^-1 u, lower_w = L P^-1 u; returns p . q in row order.
// Update on rows [begin, end): x += alpha t, r -= alpha (p + lower_t), rt -= alpha q,
// z -= alpha (p - lower_w); sums = {r . r, rt . z}.
template <int Dof>
void eisenstat_backward(const SymmetricRows& a, const double* inverse_blocks, double beta, const double* z, double* p,
                        double* t, double* u, double* lower_t);
template <int Dof>
double eisenstat_forward(const SymmetricRows& a, const double* inverse_blocks, const double* u, const double* t,
                         const double* p, double* q, double* lower_w);
template <int Dof>
void eisenstat_update(double alpha, const double* t, const double* p, const double* lower_t, const double* q,
                      const double* lower_w, double* x, double* r, double* rt, double* z, int begin, int end,
                      double* sums);

// x += alpha p, r -= alpha q on rows [begin, end); returns r . r over them in row order.
template <int Dof>
double cg_step_rows(double alpha, const double* p, const double* q, double* x, double* r, int begin, int end);

// inverses_i = blocks_i^-1 for symmetric positive definite blocks [begin, end), through Cholesky
// factors; ok_i = 0 where a pivot is not positive or the pivots' spread flags a numerically singular
// block (inverses_i is then meaningless: the caller inverts it another way). Real float: each entry of
// the double inverse rounded to the nearest float.
template <int Dof, class Real>
void invert_blocks(const double* blocks, Real* inverses, unsigned char* ok, int begin, int end);

// Whether this CPU (and this build) can run the AVX2 kernels.
bool avx2_available();
// Which build runs here: "avx2" or "baseline".
const char* instruction_set();
// Force the baseline build (tests compare the two); returns whether AVX2 was in use.
bool use_baseline(bool baseline);

}  // namespace froth::block_kernels
