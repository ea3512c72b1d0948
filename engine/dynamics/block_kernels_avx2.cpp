// The AVX2 build (compiled with -mavx2, no FMA) of the solver kernels (block_kernels.hpp).
#include <immintrin.h>

#include "engine/dynamics/block_kernels.hpp"

namespace froth::block_kernels::avx2 {
#include "engine/dynamics/block_kernels_body.inc"

template void product_rows<3>(const SymmetricRows&, const double*, double*, int, int);
template void product_rows<6>(const SymmetricRows&, const double*, double*, int, int);
template void product_scatter<3>(const SymmetricRows&, const double*, double*);
template void product_scatter<6>(const SymmetricRows&, const double*, double*);
template void diagonal_product<3>(const double*, const double*, double*, int, int);
template void diagonal_product<6>(const double*, const double*, double*, int, int);
template void update_rows<3>(const double*, double, const double*, const double*, double*, double*, double*, int, int,
                             double*);
template void update_rows<6>(const double*, double, const double*, const double*, double*, double*, double*, int, int,
                             double*);
template void invert_blocks<3>(const double*, double*, unsigned char*, int, int);
template void invert_blocks<6>(const double*, double*, unsigned char*, int, int);
}  // namespace froth::block_kernels::avx2
