#include "studies/sweep/cluster.h"

#include <algorithm>
#include <cstdlib>

#include <fmt/format.h>

#include "solvers/common/errors.h"

#ifdef CONCORD_HAVE_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace concord {

namespace {

// The number of ranks a launcher started, 0 when none did: Open MPI's mpirun sets
// OMPI_COMM_WORLD_SIZE; a direct launch by Slurm's srun (--mpi=pmix or pmi2) sets PMIX_RANK or
// PMI_SIZE before MPI_Init, and the step's task count.
int LauncherSize() {
  auto number = [](const char* name) {
    const char* v = std::getenv(name);
    return v ? std::max(1, std::atoi(v)) : 0;
  };
  if (const int n = number("OMPI_COMM_WORLD_SIZE")) return n;
  if (const int n = number("PMI_SIZE")) return n;
  if (std::getenv("PMIX_RANK")) return std::max(1, number("SLURM_STEP_NUM_TASKS"));
  return 0;
}

}  // namespace

bool Cluster::CompiledWithMpi() {
#ifdef CONCORD_HAVE_MPI
  return true;
#else
  return false;
#endif
}

Cluster::Cluster() {
  const int launched = LauncherSize();
  if (launched <= 0) return;  // not started by mpirun: one process, no MPI
#ifdef CONCORD_HAVE_MPI
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  initialised_ = true;
  threads_may_send_ = provided >= MPI_THREAD_SERIALIZED;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
  if (launched > 1)
    throw InputError("mpirun", "", fmt::format("started on {} ranks, but this concord was not compiled with MPI "
                                               "(install libopenmpi-dev and reconfigure: scripts/setup.sh does)",
                                               launched));
#endif
}

Cluster::~Cluster() {
#ifdef CONCORD_HAVE_MPI
  if (initialised_) MPI_Finalize();
#endif
}

void Cluster::Broadcast(std::vector<int>& values) const {
#ifdef CONCORD_HAVE_MPI
  if (!initialised_) return;
  int n = static_cast<int>(values.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  values.resize(n);
  if (n) MPI_Bcast(values.data(), n, MPI_INT, 0, MPI_COMM_WORLD);
#endif
}

void Cluster::Send(const std::string& text, int to) const {
#ifdef CONCORD_HAVE_MPI
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, 1, MPI_COMM_WORLD);
#endif
}

std::string Cluster::Receive(int* from) const {
#ifdef CONCORD_HAVE_MPI
  MPI_Status st;
  MPI_Probe(MPI_ANY_SOURCE, 1, MPI_COMM_WORLD, &st);
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  std::string text(static_cast<std::size_t>(n), '\0');
  MPI_Recv(text.data(), n, MPI_CHAR, st.MPI_SOURCE, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (from) *from = st.MPI_SOURCE;
  return text;
#else
  return "";
#endif
}

void Cluster::Barrier() const {
#ifdef CONCORD_HAVE_MPI
  if (initialised_) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

}  // namespace concord
