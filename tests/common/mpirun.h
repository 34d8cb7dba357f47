// Sweeps over MPI ranks: whether mpirun is installed, and the command line that runs concord on
// two ranks (root needs --allow-run-as-root; the single-copy mechanism is off for containers).
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "concord_cli.h"

namespace concord_test {

inline bool HasMpirun() { return std::system("command -v mpirun >/dev/null 2>&1") == 0; }

// The exit code tests/CMakeLists.txt declares as "skipped" (SKIP_RETURN_CODE) for a test whose
// whole executable needs mpirun: the executable exits with it, so ctest reports a skip, never a pass.
constexpr int kSkipped = 77;
[[noreturn]] inline void SkipWithoutMpirun() {
  std::fprintf(stderr, "SKIPPED: mpirun is not installed (scripts/setup.sh installs openmpi-bin)\n");
  std::fflush(nullptr);
  std::_Exit(kSkipped);
}

// `concord ARGS` on two ranks.
inline std::string MpirunTwoRanks(const std::string& args) {
  const std::string root = geteuid() == 0 ? " --allow-run-as-root" : "";
  return "OMPI_MCA_btl_vader_single_copy_mechanism=none mpirun" + root + " --oversubscribe -np 2 " + kConcord + " " +
         args;
}

}  // namespace concord_test
