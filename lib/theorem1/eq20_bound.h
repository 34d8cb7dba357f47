// The right-hand side of (20), term by term, along a simulated trajectory (DESIGN.md, "Lyapunov
// conditions"), with the Kronecker readings: xi, x in R^{nN} stacked over followers,
//   margin = -[-lambda_min(Qbar) |xi|^2 + 2 |xi|^2 - 2 lambda_min(phi) |cbar - gamma1|_F |cbar - I|_F^2
//              - R + F + Pi0],  positive where (20) certifies V-dot <= 0;
//   R   = 2 |xi| sigma_max(M_R) |x|,  M_R = (beta ⊗ I) Pbar Bbar Bbar^T (r (L + G) ⊗ I (I - gamma2 beta^-1 ⊗ I) - I);
//   F   = 2 |xi| |Pbar fbar|;
//   Pi0 = |Pbar (Abar - I ⊗ A_0)|^2 |1 ⊗ x_0|^2 + |Pbar (I ⊗ B_0)|^2 |1 ⊗ u_0|^2 (spectral norms; the
//         reading of (16): (19) prints |Pbar Abar - I ⊗ A_0|).
// Along with it the norm of step (14) (eq14_step_norm.h), on the same samples.
#pragma once

#include <memory>
#include <vector>

#include "lib/network/simulation.h"
#include "lib/scenario/scenario.h"
#include "lib/theorem1/samples.h"

namespace concord {

// Up to this many followers the nN x nN matrices of (20) are formed densely (the paper's numbers,
// bit for bit; each sample costs O((nN)^3)); above, the norms come from products with per robot
// blocks and the sparse L + G (Lanczos, warm-started from the previous sample).
inline constexpr int kDenseBoundUpTo = 50;

// Above the threshold each sample's two norms are decided for the sample's decision (margin(t) > 0,
// step (14) inside (0, 1); norm_bracket.h): by a bracket [estimate from below, certified upper
// bound] where it suffices, else by Lanczos to this Ritz tolerance, then to linalg::kRitzTolerance
// (docs/theorem1.md, "At scale").
inline constexpr double kBoundLooseTolerance = 1e-6;

// qbar_min is lambda_min(Qbar) (a reading: the caller says where Q comes from). On the samples
// before the network first changes (FixedNetworkUntil). dense_up_to: the threshold (tests lower it
// to compare both paths); loose_tolerance: the first Lanczos' (tests raise it; at or below
// linalg::kRitzTolerance every value is the strict Lanczos', for comparisons of values).
struct BoundSeries {
  std::vector<double> t, xi_norm2, q_term, phi_term, R, F, Pi0, margin, step14;
  // The iterative path only (iterative = false on the dense one): how the norms were decided.
  // Values of R and step14 are then estimates from below (|M v| / |v|).
  bool iterative = false;
  double loose_tolerance = 0.0;
  std::size_t r_certified = 0, step14_certified = 0;  // samples decided by a certified bracket
  std::size_t r_lanczos = 0, step14_lanczos = 0;      // samples that took a Lanczos (any tolerance)
  std::size_t r_refined = 0, step14_refined = 0;      // samples that took the strict Lanczos
  long products = 0;                                  // products with M and M^T of every norm
};
BoundSeries BoundAlong(const Scenario& s, const SimulationResult& r, double qbar_min,
                       int dense_up_to = kDenseBoundUpTo, double loose_tolerance = kBoundLooseTolerance);

// The same, sample by sample as a run produces them (BoundAlong is Add over the samples): the
// blocks of (20) are built once and the norms warm-start from the previous sample, so a streamed
// series equals BoundAlong's on the same samples, bit for bit.
class BoundStream {
 public:
  BoundStream(const Scenario& s, const ClosedLoopSamples& at, double qbar_min, int dense_up_to = kDenseBoundUpTo,
              double loose_tolerance = kBoundLooseTolerance);
  ~BoundStream();
  BoundStream(const BoundStream&) = delete;
  BoundStream& operator=(const BoundStream&) = delete;
  void Add(const ClosedLoopSamples& at);  // the sample at() holds
  BoundSeries& series();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace concord
