// The bound (20) along the run (lib/theorem1/eq20_bound.h) and what the proof concludes from it:
// the margin stays positive, the adaptive gains settle (are bounded), and |xi| is ultimately
// bounded once the faults end.
#pragma once

#include <string>

#include "studies/verify/checks/check.h"

namespace concord {

// lambda_min(Qbar) for (20): the smallest, over robots, of the largest lambda_min(Q_i) each P_i
// admits under the proof's form (the form its V-dot uses).
double ProofQbarMin(const Scenario& s);

// Above the dense threshold: how a per-sample Lanczos norm was decided (BoundSeries), for a
// check's detail; empty on the dense path (the outputs of small networks stay as they were).
std::string IterativeNote(const BoundSeries& B, const char* norm, std::size_t certified, std::size_t refined,
                          const char* decision);

CheckEntry DynamicMarginCheck();    // dynamic, the network
CheckEntry GainsBoundedCheck();     // dynamic, kEachAdaptiveState
CheckEntry UltimateBoundXiCheck();  // dynamic, the network

}  // namespace concord
