// The static conditions of the paper's Theorem 1, checked on given gains and a scenario: each
// with a fixed id, a scope, a signed margin (positive where it holds) and the reading it applies.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "lib/theorem1/eq09_lyapunov.h"
#include "lib/theorem1/eq20_bound.h"
#include "lib/theorem1/series_summary.h"
#include "lib/scenario/scenario.h"
#include "lib/network/simulation.h"

namespace concord {

struct ConditionCheck {
  std::string id;       // e.g. lmi_form8
  std::string scope;    // "robot 3" or "network"
  int robot = 0;        // 0: network
  bool holds = false;
  double margin = 0.0;  // > 0 where it holds
  std::string detail;
  std::string reading;  // which interpretation of the paper, where there is more than one
};

// Every static check, in a fixed order (robots first, then the network). The suprema of
// qmin_gt_2 come from concord synth's max-qmin (Ipopt) and the form (8) null-space bound.
std::vector<ConditionCheck> StaticConditions(const Scenario& s);

// Along a simulation of the scenario: Vdot_nonpositive (V of (9) with the scenario's gamma_i1,
// gamma_i2, V-dot exact from the right-hand side), dynamic_margin (the bound (20) term by term),
// step14_norm, c_gt_gamma1, gains_bounded and ultimate_bound_xi.
// lambda_min(Qbar) for (20): the smallest, over robots, of the largest lambda_min(Q_i) each P_i
// admits under the proof's form (the form its V-dot uses).
double ProofQbarMin(const Scenario& s);

std::vector<ConditionCheck> DynamicConditions(const Scenario& s, const SimulationResult& r, const LyapunovSeries& L,
                                              const BoundSeries& B);

}  // namespace concord
