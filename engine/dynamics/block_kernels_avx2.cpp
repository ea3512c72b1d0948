// The AVX2 build (compiled with -mavx2, no FMA) of the solver kernels (block_kernels.hpp).
#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "engine/dynamics/block_kernels.hpp"

namespace froth::block_kernels::avx2 {
#include "engine/dynamics/block_kernels_body.inc"
}  // namespace froth::block_kernels::avx2
