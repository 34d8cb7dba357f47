#include "solvers/versions.h"

#include <Eigen/Core>
#include <IpoptConfig.h>
#include <nlopt.hpp>
#include <sundials/sundials_config.h>

#include <string>

namespace concord {

SolverVersions GetSolverVersions() {
  SolverVersions v;
  v.sundials = SUNDIALS_VERSION;
  v.ipopt = IPOPT_VERSION;
  int major = 0, minor = 0, bugfix = 0;
  nlopt::version(major, minor, bugfix);  // the library actually linked, not the header
  v.nlopt = std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix);
  v.eigen = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
            std::to_string(EIGEN_MINOR_VERSION);
  return v;
}

}  // namespace concord
