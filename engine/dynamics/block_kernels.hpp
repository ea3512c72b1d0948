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
};

// y = A x on rows [begin, end), each row gathering its own sum (row ranges may run in parallel).
template <int Dof>
void symmetric_product_rows(const SymmetricRows& a, const double* x, double* y, int begin, int end);
// y = A x on one thread, each stored block read once: y_i += A_ij x_j and y_j += A_ij^T x_i.
// The same bits as symmetric_product_rows.
template <int Dof>
void symmetric_product_scatter(const SymmetricRows& a, const double* x, double* y);
// y_i = B_i x_i for rows [begin, end) (the block-Jacobi preconditioner).
template <int Dof>
void block_diagonal_product(const double* blocks, const double* x, double* y, int begin, int end);

// One conjugate-gradient update on rows [begin, end): x += alpha p, r -= alpha q, z = B r with the
// preconditioner's blocks B, and sums = {r . r, r . z} over these rows in row order.
template <int Dof>
void cg_update_rows(const double* inverse_blocks, double alpha, const double* p, const double* q, double* x,
                    double* r, double* z, int begin, int end, double sums[2]);

// inverses_i = blocks_i^-1 for symmetric positive definite blocks [begin, end), through Cholesky
// factors; ok_i = 0 where a pivot is not positive or the pivots' spread flags a numerically singular
// block (inverses_i is then meaningless: the caller inverts it another way).
template <int Dof>
void invert_blocks(const double* blocks, double* inverses, unsigned char* ok, int begin, int end);

// Whether this CPU (and this build) can run the AVX2 kernels.
bool avx2_available();
// Which build runs here: "avx2" or "baseline".
const char* instruction_set();
// Force the baseline build (tests compare the two); returns whether AVX2 was in use.
bool use_baseline(bool baseline);

}  // namespace froth::block_kernels
