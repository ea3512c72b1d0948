#include "engine/dynamics/block_kernels.hpp"

namespace froth::block_kernels {

// The two builds' entry points (block_kernels_baseline.cpp, block_kernels_avx2.cpp).
#define FROTH_DECLARE_KERNELS(isa)                                                               \
  namespace isa {                                                                                \
  template <int Dof>                                                                             \
  void product_rows(const SymmetricRows& a, const double* x, double* y, int begin, int end);     \
  template <int Dof>                                                                             \
  void product_scatter(const SymmetricRows& a, const double* x, double* y);                      \
  template <int Dof, class Real>                                                                 \
  void diagonal_product(const Real* blocks, const double* x, double* y, int begin, int end);     \
  template <int Dof, class Real>                                                                 \
  void update_rows(const Real* inverse_blocks, double alpha, const double* p, const double* q,   \
                   double* x, double* r, double* z, int begin, int end, double* sums);           \
  template <int Dof, class Real>                                                                 \
  void invert_blocks(const double* blocks, Real* inverses, unsigned char* ok, int begin, int end); \
  template <int Dof>                                                                             \
  void lower_solve(const SymmetricRows& a, const double* inverse_blocks, double omega, const double* v, \
                   double* y, double* pending);                                                  \
  template <int Dof>                                                                             \
  void upper_solve(const SymmetricRows& a, const double* inverse_blocks, double omega, const double* v, \
                   double* z, double* lower_product);                                            \
  template <int Dof>                                                                             \
  double step_rows(double alpha, const double* p, const double* q, double* x, double* r, int begin, int end); \
  template <int Dof>                                                                             \
  void eisenstat_backward(const SymmetricRows& a, const double* inverse_blocks, double beta, const double* z, \
                          double* p, double* t, double* u, double* lower_t);                     \
  template <int Dof>                                                                             \
  double eisenstat_forward(const SymmetricRows& a, const double* inverse_blocks, const double* u, \
                           const double* t, const double* p, double* q, double* lower_w);        \
  template <int Dof>                                                                             \
  void eisenstat_update(double alpha, const double* t, const double* p, const double* lower_t,  \
                        const double* q, const double* lower_w, double* x, double* r, double* rt, \
                        double* z, int begin, int end, double* sums);                            \
  }
FROTH_DECLARE_KERNELS(baseline)
FROTH_DECLARE_KERNELS(avx2)
#undef FROTH_DECLARE_KERNELS

namespace {

bool& avx2_selected() {
  static bool selected = avx2_available();
  return selected;
}

}  // namespace

bool avx2_available() {
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
#else
  return false;  // the second build is then compiled without -mavx2 (engine/CMakeLists.txt)
#endif
}

const char* instruction_set() { return avx2_selected() ? "avx2" : "baseline"; }

bool use_baseline(bool baseline) {
  const bool was = avx2_selected();
  avx2_selected() = !baseline && avx2_available();
  return was;
}

template <int Dof>
void symmetric_product_rows(const SymmetricRows& a, const double* x, double* y, int begin, int end) {
  if (avx2_selected())
    avx2::product_rows<Dof>(a, x, y, begin, end);
  else
    baseline::product_rows<Dof>(a, x, y, begin, end);
}

template <int Dof>
void symmetric_product_scatter(const SymmetricRows& a, const double* x, double* y) {
  if (avx2_selected())
    avx2::product_scatter<Dof>(a, x, y);
  else
    baseline::product_scatter<Dof>(a, x, y);
}

template <int Dof, class Real>
void block_diagonal_product(const Real* blocks, const double* x, double* y, int begin, int end) {
  if (avx2_selected())
    avx2::diagonal_product<Dof>(blocks, x, y, begin, end);
  else
    baseline::diagonal_product<Dof>(blocks, x, y, begin, end);
}

template <int Dof, class Real>
void cg_update_rows(const Real* inverse_blocks, double alpha, const double* p, const double* q, double* x,
                    double* r, double* z, int begin, int end, double sums[2]) {
  if (avx2_selected())
    avx2::update_rows<Dof>(inverse_blocks, alpha, p, q, x, r, z, begin, end, sums);
  else
    baseline::update_rows<Dof>(inverse_blocks, alpha, p, q, x, r, z, begin, end, sums);
}

template <int Dof, class Real>
void invert_blocks(const double* blocks, Real* inverses, unsigned char* ok, int begin, int end) {
  if (avx2_selected())
    avx2::invert_blocks<Dof>(blocks, inverses, ok, begin, end);
  else
    baseline::invert_blocks<Dof>(blocks, inverses, ok, begin, end);
}

template <int Dof>
void lower_solve(const SymmetricRows& a, const double* inverse_blocks, double omega, const double* v, double* y,
                 double* pending) {
  if (avx2_selected())
    avx2::lower_solve<Dof>(a, inverse_blocks, omega, v, y, pending);
  else
    baseline::lower_solve<Dof>(a, inverse_blocks, omega, v, y, pending);
}

template <int Dof>
void upper_solve(const SymmetricRows& a, const double* inverse_blocks, double omega, const double* v, double* z,
                 double* lower_product) {
  if (avx2_selected())
    avx2::upper_solve<Dof>(a, inverse_blocks, omega, v, z, lower_product);
  else
    baseline::upper_solve<Dof>(a, inverse_blocks, omega, v, z, lower_product);
}

template <int Dof>
double cg_step_rows(double alpha, const double* p, const double* q, double* x, double* r, int begin, int end) {
  return avx2_selected() ? avx2::step_rows<Dof>(alpha, p, q, x, r, begin, end)
                         : baseline::step_rows<Dof>(alpha, p, q, x, r, begin, end);
}

template <int Dof>
void eisenstat_backward(const SymmetricRows& a, const double* inverse_blocks, double beta, const double* z, double* p,
                        double* t, double* u, double* lower_t) {
  if (avx2_selected())
    avx2::eisenstat_backward<Dof>(a, inverse_blocks, beta, z, p, t, u, lower_t);
  else
    baseline::eisenstat_backward<Dof>(a, inverse_blocks, beta, z, p, t, u, lower_t);
}

template <int Dof>
double eisenstat_forward(const SymmetricRows& a, const double* inverse_blocks, const double* u, const double* t,
                         const double* p, double* q, double* lower_w) {
  return avx2_selected() ? avx2::eisenstat_forward<Dof>(a, inverse_blocks, u, t, p, q, lower_w)
                         : baseline::eisenstat_forward<Dof>(a, inverse_blocks, u, t, p, q, lower_w);
}

template <int Dof>
void eisenstat_update(double alpha, const double* t, const double* p, const double* lower_t, const double* q,
                      const double* lower_w, double* x, double* r, double* rt, double* z, int begin, int end,
                      double* sums) {
  if (avx2_selected())
    avx2::eisenstat_update<Dof>(alpha, t, p, lower_t, q, lower_w, x, r, rt, z, begin, end, sums);
  else
    baseline::eisenstat_update<Dof>(alpha, t, p, lower_t, q, lower_w, x, r, rt, z, begin, end, sums);
}

template void symmetric_product_rows<3>(const SymmetricRows&, const double*, double*, int, int);
template void symmetric_product_rows<6>(const SymmetricRows&, const double*, double*, int, int);
template void symmetric_product_scatter<3>(const SymmetricRows&, const double*, double*);
template void symmetric_product_scatter<6>(const SymmetricRows&, const double*, double*);
template void block_diagonal_product<3>(const double*, const double*, double*, int, int);
template void block_diagonal_product<6>(const double*, const double*, double*, int, int);
template void block_diagonal_product<3>(const float*, const double*, double*, int, int);
template void block_diagonal_product<6>(const float*, const double*, double*, int, int);
template void invert_blocks<3>(const double*, double*, unsigned char*, int, int);
template void invert_blocks<6>(const double*, double*, unsigned char*, int, int);
template void invert_blocks<3>(const double*, float*, unsigned char*, int, int);
template void invert_blocks<6>(const double*, float*, unsigned char*, int, int);
template void lower_solve<3>(const SymmetricRows&, const double*, double, const double*, double*, double*);
template void lower_solve<6>(const SymmetricRows&, const double*, double, const double*, double*, double*);
template void upper_solve<3>(const SymmetricRows&, const double*, double, const double*, double*, double*);
template void upper_solve<6>(const SymmetricRows&, const double*, double, const double*, double*, double*);
template double cg_step_rows<3>(double, const double*, const double*, double*, double*, int, int);
template double cg_step_rows<6>(double, const double*, const double*, double*, double*, int, int);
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
template void cg_update_rows<3>(const double*, double, const double*, const double*, double*, double*, double*, int,
                                int, double[2]);
template void cg_update_rows<6>(const double*, double, const double*, const double*, double*, double*, double*, int,
                                int, double[2]);
template void cg_update_rows<3>(const float*, double, const double*, const double*, double*, double*, double*, int,
                                int, double[2]);
template void cg_update_rows<6>(const float*, double, const double*, const double*, double*, double*, double*, int,
                                int, double[2]);

}  // namespace froth::block_kernels
