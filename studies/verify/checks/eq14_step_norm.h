// The step before (14) along the run (lib/theorem1/eq14_step_norm.h): is the norm inside (0, 1)?
#pragma once

#include "studies/verify/checks/check.h"

namespace concord {

CheckEntry Step14NormCheck();  // dynamic, the network

}  // namespace concord
