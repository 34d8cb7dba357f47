// Measures of one study run that the claims of Section IV are decided on: convergence into the
// band, inputs over a window, states at a time, fault windows, withdrawals.
#pragma once

#include <limits>
#include <vector>

#include "studies/paper/study.h"

namespace concord {

inline constexpr double kNever = std::numeric_limits<double>::infinity();

// Convergence time (absolute t) in the phase that starts at `start`; kNever when the robot does
// not enter the band for good by the phase's end, or no phase starts there.
double ConvergedAt(const StudyRun& run, int robot, double start);
// First time in [t0, t1] that |v_xi - v_x0| comes back inside the band after having been outside
// it (the platoon starts inside, at rest in formation); kNever if it does not.
double FirstEntry(const StudyRun& run, int robot, double t0, double t1);

// The robot's metrics, or null when the run has no such robot.
const RobotMetrics* MetricsOf(const StudyRun& run, int robot);
// The followers' ids from `from` on, in the run's order.
std::vector<int> Followers(const StudyRun& run, int from = 1);
bool Withdrew(const StudyRun& run, int robot);

// Largest |u_x| of the robot on [t0, t1] over the output grid.
double PeakUx(const StudyRun& run, int robot, double t0, double t1);
// Over the output samples in [t0, t1]: the sum of |u_x(k+1) - u_x(k)| (total variation) and the
// largest |u_x(k+1) - u_x(k)| / dt (steepest change).
struct UxVariation {
  double total = 0.0, steepest = 0.0;
};
UxVariation VariationUx(const StudyRun& run, int robot, double t0, double t1);

// Value of state column `column` at the last output sample at or before t.
double StateAt(const StudyRun& run, int column, double t);
// |v_xi - v_x0| at the horizon (a stopped robot keeps its error -v_x0).
double FinalSpeedError(const StudyRun& run, int robot);

// When the robot's last fault window closes (capped at the horizon; 0 without faults).
double FaultWindowClose(const StudyRun& run, int robot);
// When the first fault starts (the horizon without faults).
double FirstFault(const StudyRun& run);

}  // namespace concord
