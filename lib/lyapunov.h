// The Lyapunov function (9) of the paper along a simulated trajectory, and its exact derivative.
#pragma once

#include <vector>

#include "lib/scenario.h"
#include "lib/simulation.h"

namespace concord {

// V = sum_i xi_i^T P_i xi_i + (c_i - gamma_i1)^2 + (beta_i - gamma_i2)^2, with the adaptive terms
// of the law's states named c and beta (only those the law has). V-dot is computed exactly from
// the right-hand side: d(xi^T P xi)/dt = xi^T (P + P^T) (x_i' - x_0'), since d_i is constant.
// At an output time on a fault discontinuity the right-continuous piece is used.
struct LyapunovSeries {
  std::vector<double> t, V, Vdot;
};
LyapunovSeries LyapunovAlong(const Scenario& s, const SimulationResult& r);

}  // namespace concord
