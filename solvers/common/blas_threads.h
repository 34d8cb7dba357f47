// OpenBLAS (the system BLAS/LAPACK once libsdpa-dev is installed) starts one thread per core by
// default. concord's BLAS calls are small (4x4 to 40x40 blocks in LAPACK, MUMPS inside Ipopt,
// SDPA), and concord runs its own --jobs threads and sweep workers: OpenBLAS's threads would only
// oversubscribe the cores. docs/performance.md, "BLAS threads".
#pragma once

namespace concord {

// One OpenBLAS thread, unless the user chose a number (OPENBLAS_NUM_THREADS, GOTO_NUM_THREADS or
// OMP_NUM_THREADS set). OpenBLAS reads those at load time, before main, so an explicit call is
// needed; with another BLAS (the reference one) this does nothing. True when it set one thread.
bool UseOneBlasThreadUnlessSet();

}  // namespace concord
