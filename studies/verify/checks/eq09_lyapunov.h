// V of (9) along the run (lib/theorem1/eq09_lyapunov.h): does V-dot stay <= 0, and where not?
#pragma once

#include "studies/verify/checks/check.h"

namespace concord {

CheckEntry VdotNonpositiveCheck();  // dynamic, the network

}  // namespace concord
