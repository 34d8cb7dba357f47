// One closed-loop run of a scenario: trajectory on the output grid, metrics, statistics.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lib/scenario.h"
#include "solvers/ode/integrator.h"

namespace concord {

struct Trajectory {
  int state_size = 0, inputs = 0, quadratures = 0;
  std::vector<double> t;
  std::vector<double> y;  // row-major: y[k * state_size + j]
  std::vector<double> u;  // row-major: u[k * inputs + j], inputs = N * m
  std::vector<double> q;  // row-major: quadratures
  std::size_t size() const { return t.size(); }
  double Y(std::size_t k, int j) const { return y[k * state_size + j]; }
  double U(std::size_t k, int j) const { return u[k * inputs + j]; }
};

// Convergence of |v_xi - v_x0| into the band per phase: from t = 0 and after each fault window
// closes, until the next window event (or the horizon).
struct PhaseConvergence {
  double start = 0.0, end = 0.0;
  std::optional<double> time;  // after start; empty: not inside the band (to stay) by the end
};

struct RobotMetrics {
  int id = 0;
  double ise = 0.0, iae = 0.0;      // of v_xi - v_x0 (Table 2)
  double ise_p = 0.0, iae_p = 0.0;  // of the position error p_xi - p_x0 - d_xi
  double energy = 0.0;              // integral of ||u_i||^2
  double peak_u = 0.0;              // max over accepted steps of ||u_i||
  std::vector<PhaseConvergence> convergence;
};

struct SimulationResult {
  ode::IntegrationResult integration;
  Trajectory trajectory;
  std::vector<RobotMetrics> robots;
  std::vector<std::string> adaptive_names;  // per robot, e.g. {"c", "beta"}
  std::vector<std::pair<std::string, std::string>> readings;
  int n = 0, m = 0, followers = 0;
  bool ok() const { return integration.ok(); }
};

SimulationResult Simulate(const Scenario& scenario);

// Phase convergence of a sampled error signal (linear interpolation between samples).
std::vector<PhaseConvergence> ConvergenceTimes(const std::vector<double>& t,
                                               const std::vector<double>& e, double band,
                                               const std::vector<double>& phase_starts,
                                               const std::vector<double>& phase_ends);

}  // namespace concord
