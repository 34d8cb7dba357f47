// Versions of the numerical libraries concord was built with.
#pragma once

#include <string>

namespace concord {

struct SolverVersions {
  std::string sundials, ipopt, nlopt, eigen;
};
SolverVersions GetSolverVersions();

}  // namespace concord
