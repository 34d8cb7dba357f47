// The gains of Theorem 1's statement, as given: P_i symmetric and positive definite,
// K_i = -B_i^T P_i and Gamma_i = P_i B_i B_i^T P_i (or the inverse convention of the gains file).
#pragma once

#include "studies/verify/checks/check.h"

namespace concord {

CheckEntry PSymmetricCheck();
CheckEntry PPositiveDefiniteCheck();
CheckEntry KConsistentCheck();
CheckEntry GammaConsistentCheck();

}  // namespace concord
