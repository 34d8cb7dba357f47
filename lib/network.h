// The closed loop of a platoon as one ODE: leader, followers, adaptive states, metric quadratures.
#pragma once

#include <vector>

#include "lib/agent.h"
#include "lib/faults.h"
#include "lib/gains.h"
#include "lib/graph.h"
#include "lib/laws.h"
#include "solvers/ode/integrator.h"

namespace concord {

struct Platoon {
  Agent leader;                 // id 0; leader_u is its constant input
  Eigen::VectorXd leader_u;
  std::vector<Agent> followers;  // followers[i - 1] is robot i
  Graph graph;
  GainSet gains;                // completed (K, Gamma filled)
  FaultModel faults;
};

// Per-robot metric quadratures, in this order.
enum Metric : int { kIseV = 0, kIaeV, kIseP, kIaeP, kEnergy, kMetricCount };

// y = [x_0, x_1, ..., x_N, z_1, ..., z_N]; q = [metrics of robot 1, ..., robot N].
// Work per evaluation is O(N + edges) and allocation-free.
class PlatoonSystem final : public ode::OdeSystem {
 public:
  PlatoonSystem(const Platoon& platoon, ControlLaw& law);

  int StateSize() const override { return size_; }
  int QuadratureSize() const override { return kMetricCount * N_; }
  std::vector<double> Breakpoints(double t0, double t1) const override;
  void BeginSegment(double ta, double tb) override;
  bool Rhs(double t, const double* y, double* ydot) override;
  bool QuadratureRhs(double t, const double* y, double* qdot) override;
  void OnStep(double t, const double* y) override;

  std::vector<double> InitialState() const;
  int followers() const { return N_; }
  int n() const { return n_; }
  int m() const { return m_; }
  int adaptive_per_robot() const { return na_; }
  int RobotOffset(int i) const { return n_ * i; }  // i = 0: leader
  int AdaptiveOffset(int i) const { return n_ * (N_ + 1) + na_ * (i - 1); }

  // u_1..u_N (m each) at (t, y); valid until the next call.
  const double* Controls(double t, const double* y);
  // Largest ||u_i|| seen at the end of any accepted step (and at Controls calls through OnStep).
  const std::vector<double>& peak_u() const { return peak_u_; }

 private:
  void Evaluate(double t, const double* y);
  const Platoon& p_;
  ControlLaw& law_;
  FaultModel faults_;  // own copy: it holds the current segment's piece
  int N_, n_, m_, na_, size_;
  Eigen::VectorXd leader_drift_;  // B_0 u_0
  std::vector<double> xi_, eta_, u_, zdot_, last_y_;
  double last_t_ = 0.0;
  bool cached_ = false;
  std::vector<double> peak_u_;
};

}  // namespace concord
