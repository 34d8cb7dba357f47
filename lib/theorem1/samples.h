// The closed loop of a scenario re-evaluated on a run's output samples: the analysis of (9) and
// (20) needs the state y and its exact derivative y' at each sample, which the trajectory alone
// does not hold.
#pragma once

#include <memory>
#include <vector>

#include "lib/network/network.h"
#include "lib/network/simulation.h"
#include "lib/network/state_layout.h"
#include "lib/scenario/scenario.h"

namespace concord {

// The network of (9) and (20) is the scenario's until its first change: a withdrawal or an applied
// graph edit (+inf without one). After it the graph and the robots taking part differ, so V, V-dot
// and (20) are evaluated on the output samples strictly before it only.
double FixedNetworkUntil(const SimulationResult& r);

// Sample by sample, y and y' of the scenario's closed loop along r. At an output time on a fault
// discontinuity y' is the right-continuous piece (the one just after t).
class ClosedLoopSamples {
 public:
  ClosedLoopSamples(const Scenario& s, const SimulationResult& r);
  ClosedLoopSamples(const ClosedLoopSamples&) = delete;  // the system refers to platoon_
  ClosedLoopSamples& operator=(const ClosedLoopSamples&) = delete;

  // The samples before FixedNetworkUntil(r): the analysis covers k = 0 .. count() - 1.
  std::size_t count() const { return count_; }
  // Evaluates sample k: t(), y(), ydot() refer to it until the next call.
  void At(std::size_t k);
  // Evaluates a sample given as it comes (streaming analyses: r's trajectory need not be kept; y
  // and u must stay valid until the next call).
  void Set(double t, const double* y, const double* u);
  double t() const { return t_; }
  const double* y() const { return y_; }
  const double* ydot() const { return ydot_.data(); }
  const double* u() const { return u_; }  // u_1 .. u_N, m each
  // xi_i = x_i - x_0 - d_i at the current sample, entry j.
  double Xi(int i, int j) const;

  const Platoon& platoon() const { return platoon_; }
  const StateLayout& layout() const { return layout_; }
  int inputs() const { return r_.m; }  // m, per robot
  // Index in z_i of c_i and beta_i (AdaptiveRole), -1 when the law has none.
  int coupling() const { return coupling_; }
  int feedback() const { return feedback_; }

 private:
  const SimulationResult& r_;
  Platoon platoon_;
  std::unique_ptr<ControlLaw> law_;
  std::unique_ptr<PlatoonSystem> sys_;
  StateLayout layout_;
  int coupling_ = -1, feedback_ = -1;
  std::size_t count_ = 0;
  double t_ = 0.0;
  const double* y_ = nullptr;
  const double* u_ = nullptr;
  std::vector<double> ydot_;
};

}  // namespace concord
