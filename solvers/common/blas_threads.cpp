#include "solvers/common/blas_threads.h"

#include <cstdlib>
#include <initializer_list>

// Weak: resolved only when OpenBLAS is loaded (libblas.so.3 of the openblas alternative pulls in
// libopenblas.so.0); null with the reference BLAS.
extern "C" void openblas_set_num_threads(int) __attribute__((weak));

namespace concord {

bool UseOneBlasThreadUnlessSet() {
  for (const char* v : {"OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS"})
    if (std::getenv(v)) return false;
  if (!openblas_set_num_threads) return false;
  openblas_set_num_threads(1);
  return true;
}

}  // namespace concord
