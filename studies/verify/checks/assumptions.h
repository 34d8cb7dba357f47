// The paper's assumptions: 1, a directed spanning tree rooted at the leader; 2, every (A_i, B_i)
// controllable.
#pragma once

#include "studies/verify/checks/check.h"

namespace concord {

CheckEntry ControllableCheck();   // Assumption 2, per robot
CheckEntry SpanningTreeCheck();   // Assumption 1, the network

}  // namespace concord
