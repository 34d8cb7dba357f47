// The Lyapunov function (9) of the paper along a simulated trajectory, and its exact derivative.
#pragma once

#include <vector>

#include "lib/network/simulation.h"
#include "lib/scenario/scenario.h"
#include "lib/theorem1/samples.h"

namespace concord {

// V = sum_i xi_i^T P_i xi_i + (c_i - gamma_i1)^2 + (beta_i - gamma_i2)^2, with the adaptive terms
// of the law's states whose role is the coupling gain c and the feedback gain beta (only those the
// law has). V-dot is computed exactly from the right-hand side: d(xi^T P xi)/dt =
// xi^T (P + P^T) (x_i' - x_0'), since d_i is constant. On the samples before the network first
// changes (FixedNetworkUntil).
struct LyapunovSeries {
  std::vector<double> t, V, Vdot;
};
LyapunovSeries LyapunovAlong(const Scenario& s, const SimulationResult& r);
// V and V-dot at the sample at() holds, appended to out (LyapunovAlong is this over the samples).
void AppendLyapunov(const Scenario& s, const ClosedLoopSamples& at, LyapunovSeries& out);

}  // namespace concord
