// The portable build of the solver kernels (block_kernels.hpp).
#include "engine/dynamics/block_kernels.hpp"

namespace froth::block_kernels::baseline {
#include "engine/dynamics/block_kernels_body.inc"
}  // namespace froth::block_kernels::baseline
