// The kernels' bodies, included by block_kernels_baseline.cpp and block_kernels_avx2.cpp inside a
// namespace of their own. No library headers here: everything compiled with -mavx2 stays in that
// namespace, so no inline function of another header is emitted twice with different instructions.
// Operation order is written out and must not depend on the instruction set (see block_kernels.hpp).

// Blocks come as double or, with single-precision storage, as float: a float entry is widened to
// double exactly (the usual arithmetic conversions), so every product below is computed in double, in
// the same order, whichever the storage.
template <int Dof, class Real>
inline void add_block_product(const Real* __restrict block, const double* __restrict x, double* __restrict sum) {
  double t[Dof];
  for (int r = 0; r < Dof; ++r) t[r] = block[r] * x[0];
  for (int c = 1; c < Dof; ++c)
    for (int r = 0; r < Dof; ++r) t[r] = t[r] + block[c * Dof + r] * x[c];
  for (int r = 0; r < Dof; ++r) sum[r] = sum[r] + t[r];
}

// sum += block^T x: entry c is column c dotted with x, summed pairwise:
// ((b0 x0 + b1 x1) + (b2 x2 + b3 x3)) + (b4 x4 + b5 x5) for Dof 6, (b0 x0 + b1 x1) + b2 x2 for Dof 3.
#if defined(__AVX2__)
// Four or two consecutive entries of a block as doubles (float entries widened exactly).
inline __m256d load4(const double* p) { return _mm256_loadu_pd(p); }
inline __m256d load4(const float* p) { return _mm256_cvtps_pd(_mm_loadu_ps(p)); }
inline __m128d load2(const double* p) { return _mm_loadu_pd(p); }
inline __m128d load2(const float* p) {
  return _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}
#endif

template <int Dof, class Real>
inline void add_transposed_product(const Real* __restrict block, const double* __restrict x,
                                   double* __restrict sum) {
#if defined(__AVX2__)
  if constexpr (Dof == 6) {
    // Four columns' dot products at once: horizontal adds pair the products exactly as written above.
    const __m256d x_head = _mm256_loadu_pd(x);
    const __m128d x_tail = _mm_loadu_pd(x + 4);
    __m256d head[4];
    __m128d tail[4];
    for (int c = 0; c < 4; ++c) {
      head[c] = _mm256_mul_pd(load4(block + 6 * c), x_head);
      tail[c] = _mm_mul_pd(load2(block + 6 * c + 4), x_tail);
    }
    const __m256d h01 = _mm256_hadd_pd(head[0], head[1]);  // (p0+p1, q0+q1, p2+p3, q2+q3)
    const __m256d h23 = _mm256_hadd_pd(head[2], head[3]);
    const __m256d first_pairs = _mm256_permute2f128_pd(h01, h23, 0x20);
    const __m256d second_pairs = _mm256_permute2f128_pd(h01, h23, 0x31);
    const __m256d heads = _mm256_add_pd(first_pairs, second_pairs);
    const __m256d tails = _mm256_set_m128d(_mm_hadd_pd(tail[2], tail[3]), _mm_hadd_pd(tail[0], tail[1]));
    _mm256_storeu_pd(sum, _mm256_add_pd(_mm256_loadu_pd(sum), _mm256_add_pd(heads, tails)));
    for (int c = 4; c < 6; ++c) {
      const Real* column = block + 6 * c;
      const double t = ((column[0] * x[0] + column[1] * x[1]) + (column[2] * x[2] + column[3] * x[3])) +
                       (column[4] * x[4] + column[5] * x[5]);
      sum[c] = sum[c] + t;
    }
    return;
  }
#endif
  for (int c = 0; c < Dof; ++c) {
    const Real* column = block + c * Dof;
    double t;
    if constexpr (Dof == 6)
      t = ((column[0] * x[0] + column[1] * x[1]) + (column[2] * x[2] + column[3] * x[3])) +
          (column[4] * x[4] + column[5] * x[5]);
    else
      t = (column[0] * x[0] + column[1] * x[1]) + column[2] * x[2];
    sum[c] = sum[c] + t;
  }
}

// `upper` and `lower`: the layout's blocks in their stored precision (SymmetricRows).
template <int Dof, class Real>
void product_rows_of(const SymmetricRows& a, const Real* upper, const Real* lower, const double* x, double* y,
                     int begin, int end) {
  constexpr int size = Dof * Dof;
  for (int i = begin; i < end; ++i) {
    double sum[Dof] = {};
    for (int k = a.lower_start[i]; k < a.lower_start[i + 1]; ++k) {
      const double* x_c = x + Dof * a.lower_column[k];
      const Real* block = lower != nullptr ? lower + size * k : upper + size * a.lower_block[k];
      add_transposed_product<Dof>(block, x_c, sum);
    }
    add_block_product<Dof>(a.diagonal + size * i, x + Dof * i, sum);
    for (int k = a.upper_start[i]; k < a.upper_start[i + 1]; ++k)
      add_block_product<Dof>(upper + size * k, x + Dof * a.upper_column[k], sum);
    for (int r = 0; r < Dof; ++r) y[Dof * i + r] = sum[r];
  }
}

template <int Dof>
void product_rows(const SymmetricRows& a, const double* x, double* y, int begin, int end) {
  if (a.upper_single != nullptr)
    product_rows_of<Dof>(a, a.upper_single, a.lower_single, x, y, begin, end);
  else
    product_rows_of<Dof>(a, a.upper, a.lower, x, y, begin, end);
}

template <int Dof, class Real>
void product_scatter_of(const SymmetricRows& a, const Real* upper, const double* x, double* y) {
  constexpr int size = Dof * Dof;
  for (int e = 0; e < Dof * a.rows; ++e) y[e] = 0.0;
  for (int i = 0; i < a.rows; ++i) {
    // Row i's sum, which holds the transposed blocks of the rows before i, stays in registers while
    // the row's blocks scatter into rows j != i: through memory, each block's additions waited for
    // the previous block's stores (a quarter of the bubble product).
    double sum[Dof];
    for (int e = 0; e < Dof; ++e) sum[e] = y[Dof * i + e];
    const double* x_i = x + Dof * i;
    add_block_product<Dof>(a.diagonal + size * i, x_i, sum);
    for (int k = a.upper_start[i]; k < a.upper_start[i + 1]; ++k) {
      const Real* block = upper + size * k;
      const int j = a.upper_column[k];
      add_block_product<Dof>(block, x + Dof * j, sum);
      add_transposed_product<Dof>(block, x_i, y + Dof * j);
    }
    for (int e = 0; e < Dof; ++e) y[Dof * i + e] = sum[e];
  }
}

template <int Dof>
void product_scatter(const SymmetricRows& a, const double* x, double* y) {
  if (a.upper_single != nullptr)
    product_scatter_of<Dof>(a, a.upper_single, x, y);
  else
    product_scatter_of<Dof>(a, a.upper, x, y);
}

template <int Dof, class Real>
void diagonal_product(const Real* blocks, const double* x, double* y, int begin, int end) {
  constexpr int size = Dof * Dof;
  for (int i = begin; i < end; ++i) {
    double sum[Dof] = {};
    add_block_product<Dof>(blocks + size * i, x + Dof * i, sum);
    for (int r = 0; r < Dof; ++r) y[Dof * i + r] = sum[r];
  }
}

// The SSOR preconditioner's sweeps over the stored blocks with P = D / omega + L (L: the blocks
// below the diagonal, the transposes of the stored (c, i)), each row in order, on one thread: the
// order is the particle order, so the bits do not depend on the thread count.
//
// Forward: y = P^-1 v, y_i = omega B_i (v_i - sum_c<i A_ci^T y_c) with B_i the diagonal block's
// (pseudo-)inverse. Row i's lower sum is scattered from the rows before it (each stored block read
// once, in storage order) into `pending`, which ends as L y.
template <int Dof, class Real>
void lower_solve_of(const SymmetricRows& a, const Real* upper, const double* inverse_blocks, double omega,
                    const double* v, double* y, double* pending) {
  constexpr int size = Dof * Dof;
  for (int e = 0; e < Dof * a.rows; ++e) pending[e] = 0.0;
  for (int i = 0; i < a.rows; ++i) {
    double rest[Dof], solved[Dof] = {};
    for (int e = 0; e < Dof; ++e) rest[e] = v[Dof * i + e] - pending[Dof * i + e];
    add_block_product<Dof>(inverse_blocks + size * i, rest, solved);
    double* y_i = y + Dof * i;
    for (int e = 0; e < Dof; ++e) y_i[e] = omega * solved[e];
    for (int k = a.upper_start[i]; k < a.upper_start[i + 1]; ++k)
      add_transposed_product<Dof>(upper + size * k, y_i, pending + Dof * a.upper_column[k]);
  }
}

template <int Dof>
void lower_solve(const SymmetricRows& a, const double* inverse_blocks, double omega, const double* v, double* y,
                 double* pending) {
  if (a.upper_single != nullptr)
    lower_solve_of<Dof>(a, a.upper_single, inverse_blocks, omega, v, y, pending);
  else
    lower_solve_of<Dof>(a, a.upper, inverse_blocks, omega, v, y, pending);
}

// Backward: z = P^-T v, z_i = omega B_i (v_i - sum_j>i A_ij z_j), rows from the last, each row
// gathering its stored blocks in storage order. With `lower_product`, also L z (each block, once
// loaded, scattered transposed once z_i is known: Eisenstat's CG needs it for the true residual).
template <int Dof, class Real>
void upper_solve_of(const SymmetricRows& a, const Real* upper, const double* inverse_blocks, double omega,
                    const double* v, double* z, double* lower_product) {
  constexpr int size = Dof * Dof;
  if (lower_product != nullptr)
    for (int e = 0; e < Dof * a.rows; ++e) lower_product[e] = 0.0;
  for (int i = a.rows - 1; i >= 0; --i) {
    double sum[Dof] = {};
    for (int k = a.upper_start[i]; k < a.upper_start[i + 1]; ++k)
      add_block_product<Dof>(upper + size * k, z + Dof * a.upper_column[k], sum);
    double rest[Dof], solved[Dof] = {};
    for (int e = 0; e < Dof; ++e) rest[e] = v[Dof * i + e] - sum[e];
    add_block_product<Dof>(inverse_blocks + size * i, rest, solved);
    double* z_i = z + Dof * i;
    for (int e = 0; e < Dof; ++e) z_i[e] = omega * solved[e];
    if (lower_product == nullptr) continue;
    for (int k = a.upper_start[i]; k < a.upper_start[i + 1]; ++k)
      add_transposed_product<Dof>(upper + size * k, z_i, lower_product + Dof * a.upper_column[k]);
  }
}

template <int Dof>
void upper_solve(const SymmetricRows& a, const double* inverse_blocks, double omega, const double* v, double* z,
                 double* lower_product) {
  if (a.upper_single != nullptr)
    upper_solve_of<Dof>(a, a.upper_single, inverse_blocks, omega, v, z, lower_product);
  else
    upper_solve_of<Dof>(a, a.upper, inverse_blocks, omega, v, z, lower_product);
}

// a . b over one particle's unknowns, summed pairwise.
template <int Dof>
inline double block_dot(const double* __restrict a, const double* __restrict b) {
  if constexpr (Dof == 6)
    return ((a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3])) + (a[4] * b[4] + a[5] * b[5]);
  else
    return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2];
}

template <int Dof, class Real>
void update_rows(const Real* inverse_blocks, double alpha, const double* p, const double* q, double* x, double* r,
                 double* z, int begin, int end, double* sums) {
  constexpr int size = Dof * Dof;
  double rr = 0.0, rz = 0.0;
  for (int i = begin; i < end; ++i) {
    double* x_i = x + Dof * i;
    double* r_i = r + Dof * i;
    double* z_i = z + Dof * i;
    for (int e = 0; e < Dof; ++e) {
      x_i[e] = x_i[e] + alpha * p[Dof * i + e];
      r_i[e] = r_i[e] - alpha * q[Dof * i + e];
    }
    double preconditioned[Dof] = {};
    add_block_product<Dof>(inverse_blocks + size * i, r_i, preconditioned);
    for (int e = 0; e < Dof; ++e) z_i[e] = preconditioned[e];
    rr = rr + block_dot<Dof>(r_i, r_i);
    rz = rz + block_dot<Dof>(r_i, preconditioned);
  }
  sums[0] = rr;
  sums[1] = rz;
}

// x += alpha p, r -= alpha q on rows [begin, end); returns r . r over these rows in row order (the
// preconditioner is applied afterwards, when it is not block-diagonal).
template <int Dof>
double step_rows(double alpha, const double* p, const double* q, double* x, double* r, int begin, int end) {
  double rr = 0.0;
  for (int i = begin; i < end; ++i) {
    double* x_i = x + Dof * i;
    double* r_i = r + Dof * i;
    for (int e = 0; e < Dof; ++e) {
      x_i[e] = x_i[e] + alpha * p[Dof * i + e];
      r_i[e] = r_i[e] - alpha * q[Dof * i + e];
    }
    rr = rr + block_dot<Dof>(r_i, r_i);
  }
  return rr;
}

// Eisenstat's CG for SSOR at omega 1 (P = D + L, A = P + P^T - D; conjugate_gradient.cpp). Every
// product with D comes out of the sweeps: a row solved as t_i = B_i (p_i - s_i) has D_i t_i = p_i - s_i.
//
// Backward sweep, rows from the last: p = z + beta p (p = z when beta is 0), t = P^-T p; u = p - D t,
// which is the row's gathered sum (L^T t)_i; lower_t = L t, scattered once t_i is known.
template <int Dof, class Real>
void eisenstat_backward_of(const SymmetricRows& a, const Real* upper, const double* __restrict inverse_blocks,
                           double beta, const double* __restrict z, double* __restrict p, double* __restrict t,
                           double* __restrict u, double* __restrict lower_t) {
  constexpr int size = Dof * Dof;
  for (int e = 0; e < Dof * a.rows; ++e) lower_t[e] = 0.0;
  if (beta == 0.0)
    for (int e = 0; e < Dof * a.rows; ++e) p[e] = z[e];
  else
    for (int e = 0; e < Dof * a.rows; ++e) p[e] = z[e] + beta * p[e];
  for (int i = a.rows - 1; i >= 0; --i) {
    const double* p_i = p + Dof * i;
    double sum[Dof] = {};
    for (int k = a.upper_start[i]; k < a.upper_start[i + 1]; ++k)
      add_block_product<Dof>(upper + size * k, t + Dof * a.upper_column[k], sum);
    double rest[Dof], solved[Dof] = {};
    for (int e = 0; e < Dof; ++e) rest[e] = p_i[e] - sum[e];
    add_block_product<Dof>(inverse_blocks + size * i, rest, solved);
    double* t_i = t + Dof * i;
    for (int e = 0; e < Dof; ++e) {
      t_i[e] = solved[e];
      u[Dof * i + e] = sum[e];
    }
    for (int k = a.upper_start[i]; k < a.upper_start[i + 1]; ++k)
      add_transposed_product<Dof>(upper + size * k, t_i, lower_t + Dof * a.upper_column[k]);
  }
}

template <int Dof>
void eisenstat_backward(const SymmetricRows& a, const double* __restrict inverse_blocks, double beta,
                        const double* __restrict z, double* __restrict p, double* __restrict t, double* __restrict u,
                        double* __restrict lower_t) {
  if (a.upper_single != nullptr)
    eisenstat_backward_of<Dof>(a, a.upper_single, inverse_blocks, beta, z, p, t, u, lower_t);
  else
    eisenstat_backward_of<Dof>(a, a.upper, inverse_blocks, beta, z, p, t, u, lower_t);
}

// Forward sweep, rows in order: w = P^-1 u, q = t + w (the transformed operator applied to p),
// lower_w = L w; returns p . q summed in row order.
template <int Dof, class Real>
double eisenstat_forward_of(const SymmetricRows& a, const Real* upper, const double* __restrict inverse_blocks,
                            const double* __restrict u, const double* __restrict t, const double* __restrict p,
                            double* __restrict q, double* __restrict lower_w) {
  constexpr int size = Dof * Dof;
  for (int e = 0; e < Dof * a.rows; ++e) lower_w[e] = 0.0;
  double pq = 0.0;
  for (int i = 0; i < a.rows; ++i) {
    double rest[Dof], w[Dof] = {};
    for (int e = 0; e < Dof; ++e) rest[e] = u[Dof * i + e] - lower_w[Dof * i + e];
    add_block_product<Dof>(inverse_blocks + size * i, rest, w);
    double* q_i = q + Dof * i;
    for (int e = 0; e < Dof; ++e) q_i[e] = t[Dof * i + e] + w[e];
    pq = pq + block_dot<Dof>(p + Dof * i, q_i);
    for (int k = a.upper_start[i]; k < a.upper_start[i + 1]; ++k)
      add_transposed_product<Dof>(upper + size * k, w, lower_w + Dof * a.upper_column[k]);
  }
  return pq;
}

template <int Dof>
double eisenstat_forward(const SymmetricRows& a, const double* __restrict inverse_blocks, const double* __restrict u,
                         const double* __restrict t, const double* __restrict p, double* __restrict q,
                         double* __restrict lower_w) {
  return a.upper_single != nullptr ? eisenstat_forward_of<Dof>(a, a.upper_single, inverse_blocks, u, t, p, q, lower_w)
                                  : eisenstat_forward_of<Dof>(a, a.upper, inverse_blocks, u, t, p, q, lower_w);
}

// The update on rows [begin, end): x += alpha t, r -= alpha (p + lower_t) (A t = p + L t), the
// transformed residual rt -= alpha q and z = D rt as z -= alpha (p - lower_w) (D q = p - L w);
// sums = {r . r, rt . z} over these rows in row order.
template <int Dof>
void eisenstat_update(double alpha, const double* __restrict t, const double* __restrict p,
                      const double* __restrict lower_t, const double* __restrict q, const double* __restrict lower_w,
                      double* __restrict x, double* __restrict r, double* __restrict rt, double* __restrict z, int begin,
                      int end, double* sums) {
  double rr = 0.0, rz = 0.0;
  for (int i = begin; i < end; ++i) {
    for (int e = Dof * i; e < Dof * (i + 1); ++e) {
      x[e] = x[e] + alpha * t[e];
      r[e] = r[e] - alpha * (p[e] + lower_t[e]);
      rt[e] = rt[e] - alpha * q[e];
      z[e] = z[e] - alpha * (p[e] - lower_w[e]);
    }
    rr = rr + block_dot<Dof>(r + Dof * i, r + Dof * i);
    rz = rz + block_dot<Dof>(rt + Dof * i, z + Dof * i);
  }
  sums[0] = rr;
  sums[1] = rz;
}

// Inverts `lanes` symmetric positive definite blocks at once through their Cholesky factors: every
// statement below runs over the lanes, so the square roots and divisions, whose latency bounds a
// one-block inverse, go four at a time. A lane whose pivot is not positive or whose pivots' spread
// flags a numerically singular block is marked not ok (its output is then meaningless).
template <int Dof>
inline void invert_lanes(const double (&block)[Dof * Dof][4], double (&inverse)[Dof * Dof][4], bool (&ok)[4]) {
  constexpr int lanes = 4;
  double lower[Dof][Dof][lanes] = {};
  double reciprocal_pivot[Dof][lanes];
  double smallest[lanes], largest[lanes];
  for (int l = 0; l < lanes; ++l) {
    smallest[l] = __builtin_inf();
    largest[l] = 0.0;
    ok[l] = true;
  }
  for (int j = 0; j < Dof; ++j) {
    double pivot_squared[lanes];
    for (int l = 0; l < lanes; ++l) pivot_squared[l] = block[j * Dof + j][l];
    for (int k = 0; k < j; ++k)
      for (int l = 0; l < lanes; ++l) pivot_squared[l] = pivot_squared[l] - lower[j][k][l] * lower[j][k][l];
    double pivot[lanes];
    for (int l = 0; l < lanes; ++l) {
      ok[l] = ok[l] && pivot_squared[l] > 0.0;
      pivot_squared[l] = pivot_squared[l] > 0.0 ? pivot_squared[l] : 1.0;
    }
    for (int l = 0; l < lanes; ++l) pivot[l] = __builtin_sqrt(pivot_squared[l]);
    for (int l = 0; l < lanes; ++l) {
      lower[j][j][l] = pivot[l];
      reciprocal_pivot[j][l] = 1.0 / pivot[l];
      smallest[l] = pivot[l] < smallest[l] ? pivot[l] : smallest[l];
      largest[l] = pivot[l] > largest[l] ? pivot[l] : largest[l];
    }
    for (int i = j + 1; i < Dof; ++i) {
      double sum[lanes];
      for (int l = 0; l < lanes; ++l) sum[l] = block[j * Dof + i][l];
      for (int k = 0; k < j; ++k)
        for (int l = 0; l < lanes; ++l) sum[l] = sum[l] - lower[i][k][l] * lower[j][k][l];
      for (int l = 0; l < lanes; ++l) lower[i][j][l] = sum[l] * reciprocal_pivot[j][l];
    }
  }
  for (int l = 0; l < lanes; ++l) ok[l] = ok[l] && smallest[l] > 1e-6 * largest[l];
  double lower_inverse[Dof][Dof][lanes] = {};  // L^-1, lower triangular
  for (int j = 0; j < Dof; ++j) {
    for (int l = 0; l < lanes; ++l) lower_inverse[j][j][l] = reciprocal_pivot[j][l];
    for (int i = j + 1; i < Dof; ++i) {
      double sum[lanes] = {};
      for (int k = j; k < i; ++k)
        for (int l = 0; l < lanes; ++l) sum[l] = sum[l] - lower[i][k][l] * lower_inverse[k][j][l];
      for (int l = 0; l < lanes; ++l) lower_inverse[i][j][l] = sum[l] * reciprocal_pivot[i][l];
    }
  }
  for (int i = 0; i < Dof; ++i)  // A^-1 = L^-T L^-1
    for (int j = i; j < Dof; ++j) {
      double sum[lanes] = {};
      for (int k = j; k < Dof; ++k)
        for (int l = 0; l < lanes; ++l) sum[l] = sum[l] + lower_inverse[k][i][l] * lower_inverse[k][j][l];
      for (int l = 0; l < lanes; ++l) inverse[j * Dof + i][l] = inverse[i * Dof + j][l] = sum[l];
    }
}

// Inverses stored as double, or rounded to the nearest float (the block-Jacobi preconditioner with
// single-precision blocks).
template <int Dof, class Real>
void invert_blocks(const double* blocks, Real* inverses, unsigned char* ok, int begin, int end) {
  constexpr int size = Dof * Dof, lanes = 4;
  for (int first = begin; first < end; first += lanes) {
    double block[size][lanes], inverse[size][lanes];
    bool lane_ok[lanes];
    for (int l = 0; l < lanes; ++l) {
      const bool present = first + l < end;  // missing lanes invert the identity
      for (int e = 0; e < size; ++e)
        block[e][l] = present ? blocks[size * (first + l) + e] : (e % (Dof + 1) == 0 ? 1.0 : 0.0);
    }
    invert_lanes<Dof>(block, inverse, lane_ok);
    for (int l = 0; l < lanes && first + l < end; ++l) {
      for (int e = 0; e < size; ++e) inverses[size * (first + l) + e] = static_cast<Real>(inverse[e][l]);
      ok[first + l] = lane_ok[l] ? 1 : 0;
    }
  }
}

// Each build's entry points (declared for the dispatcher in block_kernels.cpp).
template void product_rows<3>(const SymmetricRows&, const double*, double*, int, int);
template void product_rows<6>(const SymmetricRows&, const double*, double*, int, int);
template void product_scatter<3>(const SymmetricRows&, const double*, double*);
template void product_scatter<6>(const SymmetricRows&, const double*, double*);
template void diagonal_product<3>(const double*, const double*, double*, int, int);
template void diagonal_product<6>(const double*, const double*, double*, int, int);
template void diagonal_product<3>(const float*, const double*, double*, int, int);
template void diagonal_product<6>(const float*, const double*, double*, int, int);
template void update_rows<3>(const double*, double, const double*, const double*, double*, double*, double*, int, int,
                             double*);
template void update_rows<6>(const double*, double, const double*, const double*, double*, double*, double*, int, int,
                             double*);
template void update_rows<3>(const float*, double, const double*, const double*, double*, double*, double*, int, int,
                             double*);
template void update_rows<6>(const float*, double, const double*, const double*, double*, double*, double*, int, int,
                             double*);
template void invert_blocks<3>(const double*, double*, unsigned char*, int, int);
template void invert_blocks<6>(const double*, double*, unsigned char*, int, int);
template void invert_blocks<3>(const double*, float*, unsigned char*, int, int);
template void invert_blocks<6>(const double*, float*, unsigned char*, int, int);
template void lower_solve<3>(const SymmetricRows&, const double*, double, const double*, double*, double*);
template void lower_solve<6>(const SymmetricRows&, const double*, double, const double*, double*, double*);
template void upper_solve<3>(const SymmetricRows&, const double*, double, const double*, double*, double*);
template void upper_solve<6>(const SymmetricRows&, const double*, double, const double*, double*, double*);
template void eisenstat_backward<3>(const SymmetricRows&, const double*, double, const double*, double*, double*,
                                   double*, double*);
template void eisenstat_backward<6>(const SymmetricRows&, const double*, double, const double*, double*, double*,
                                   double*, double*);
template double eisenstat_forward<3>(const SymmetricRows&, const double*, const double*, const double*, const double*,
                                     double*, double*);
template double eisenstat_forward<6>(const SymmetricRows&, const double*, const double*, const double*, const double*,
                                     double*, double*);
template void eisenstat_update<3>(double, const double*, const double*, const double*, const double*, const double*,
                                  double*, double*, double*, double*, int, int, double*);
template void eisenstat_update<6>(double, const double*, const double*, const double*, const double*, const double*,
                                  double*, double*, double*, double*, int, int, double*);
template double step_rows<3>(double, const double*, const double*, double*, double*, int, int);
template double step_rows<6>(double, const double*, const double*, double*, double*, int, int);
