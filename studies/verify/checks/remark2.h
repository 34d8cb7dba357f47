// Remark 2: the convergence rate eta = lambda_min(Q) / lambda_max(P) of the consensus, per robot,
// and the adaptive coupling gain condition c_i > gamma_i1 along the run.
#pragma once

#include "studies/verify/checks/check.h"

namespace concord {

CheckEntry ConvergenceRateCheck();  // static, per robot
CheckEntry CGtGamma1Check();        // dynamic, kEachAdaptiveState: a row for the state with c's role only

}  // namespace concord
