// The Lyapunov function (9) of the paper along a simulated trajectory, and its exact derivative.
#pragma once

#include <vector>

#include "lib/scenario/scenario.h"
#include "lib/network/simulation.h"

namespace concord {

// V = sum_i xi_i^T P_i xi_i + (c_i - gamma_i1)^2 + (beta_i - gamma_i2)^2, with the adaptive terms
// of the law's states named c and beta (only those the law has). V-dot is computed exactly from
// the right-hand side: d(xi^T P xi)/dt = xi^T (P + P^T) (x_i' - x_0'), since d_i is constant.
// At an output time on a fault discontinuity the right-continuous piece is used.
// The network of (9) and (20) is the scenario's until its first change: a withdrawal or an applied
// graph edit (+inf without one). After it the graph and the robots taking part differ, so V, V-dot
// and (20) are evaluated on the output samples strictly before it only.
double FixedNetworkUntil(const SimulationResult& r);

struct LyapunovSeries {
  std::vector<double> t, V, Vdot;
};
LyapunovSeries LyapunovAlong(const Scenario& s, const SimulationResult& r);

// The right-hand side of (20), term by term, along the trajectory (DESIGN.md, "Lyapunov
// conditions"), with the Kronecker readings: xi, x in R^{nN} stacked over followers,
//   margin = -[-lambda_min(Qbar) |xi|^2 + 2 |xi|^2 - 2 lambda_min(phi) |cbar - gamma1|_F |cbar - I|_F^2
//              - R + F + Pi0],  positive where (20) certifies V-dot <= 0;
//   R   = 2 |xi| sigma_max(M_R) |x|,  M_R = (beta ⊗ I) Pbar Bbar Bbar^T (r (L + G) ⊗ I (I - gamma2 beta^-1 ⊗ I) - I);
//   F   = 2 |xi| |Pbar fbar|;
//   Pi0 = |Pbar (Abar - I ⊗ A_0)|^2 |1 ⊗ x_0|^2 + |Pbar (I ⊗ B_0)|^2 |1 ⊗ u_0|^2 (spectral norms; the
//         reading of (16): (19) prints |Pbar Abar - I ⊗ A_0|).
// qbar_min is lambda_min(Qbar) (a reading: the caller says where Q comes from). Also the norm of
// step (14): |(cbar + wbar)(L + G) + (cbar - gamma1)(L + G)^2| (spectral), which (14) needs in (0, 1).
struct BoundSeries {
  std::vector<double> t, xi_norm2, q_term, phi_term, R, F, Pi0, margin, step14;
};
BoundSeries BoundAlong(const Scenario& s, const SimulationResult& r, double qbar_min);

}  // namespace concord
