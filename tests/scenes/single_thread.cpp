// The scenes' tests move two to four bodies: starting threads for each tiny solve costs far more
// than the work (and spins on a loaded machine), so this executable runs single threaded.
#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

const bool single_threaded = [] {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  return true;
}();

}  // namespace
