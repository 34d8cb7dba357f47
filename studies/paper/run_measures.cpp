#include "lib/network/state_layout.h"
#include "studies/paper/run_measures.h"

#include <algorithm>
#include <cmath>

namespace concord {

double ConvergedAt(const StudyRun& run, int robot, double start) {
  for (const auto& m : run.result.robots)
    if (m.id == robot)
      for (const auto& c : m.convergence)
        if (std::abs(c.start - start) < 1e-9) return c.time ? c.start + *c.time : kNever;
  return kNever;
}

double FirstEntry(const StudyRun& run, int robot, double t0, double t1) {
  const Trajectory& tr = run.result.trajectory;
  const int vx = run.scenario.leader.vx_index;
  bool left = false;
  for (std::size_t k = 0; k < tr.size() && tr.t[k] <= t1; ++k) {
    const bool inside = std::abs(tr.Y(k, StateLayoutOf(run.result).Robot(robot, vx)) - tr.Y(k, vx)) <= run.scenario.metrics.band;
    if (!inside) left = true;
    else if (left && tr.t[k] >= t0) return tr.t[k];
  }
  return kNever;
}

const RobotMetrics* MetricsOf(const StudyRun& run, int robot) {
  for (const auto& m : run.result.robots)
    if (m.id == robot) return &m;
  return nullptr;
}

std::vector<int> Followers(const StudyRun& run, int from) {
  std::vector<int> ids;
  for (const auto& m : run.result.robots)
    if (m.id >= from) ids.push_back(m.id);
  return ids;
}

bool Withdrew(const StudyRun& run, int robot) {
  const RobotMetrics* m = MetricsOf(run, robot);
  return m && m->isolated_at;
}

double PeakUx(const StudyRun& run, int robot, double t0, double t1) {
  const Trajectory& tr = run.result.trajectory;
  double peak = 0.0;
  for (std::size_t k = 0; k < tr.size(); ++k)
    if (tr.t[k] >= t0 && tr.t[k] <= t1) peak = std::max(peak, std::abs(tr.U(k, (robot - 1) * run.result.m)));
  return peak;
}

UxVariation VariationUx(const StudyRun& run, int robot, double t0, double t1) {
  const Trajectory& tr = run.result.trajectory;
  const int col = (robot - 1) * run.result.m;
  UxVariation v;
  for (std::size_t k = 1; k < tr.size(); ++k)
    if (tr.t[k - 1] >= t0 && tr.t[k] <= t1) {
      const double d = std::abs(tr.U(k, col) - tr.U(k - 1, col));
      v.total += d;
      v.steepest = std::max(v.steepest, d / (tr.t[k] - tr.t[k - 1]));
    }
  return v;
}

double StateAt(const StudyRun& run, int column, double t) {
  const Trajectory& tr = run.result.trajectory;
  std::size_t k = 0;
  while (k + 1 < tr.size() && tr.t[k + 1] <= t + 1e-12) ++k;
  return tr.Y(k, column);
}

double FinalSpeedError(const StudyRun& run, int robot) {
  const int vx = run.scenario.leader.vx_index;
  const double t = run.result.trajectory.t.back();
  return std::abs(StateAt(run, StateLayoutOf(run.result).Robot(robot, vx), t) - StateAt(run, vx, t));
}

double FaultWindowClose(const StudyRun& run, int robot) {
  double close = 0.0;
  for (const auto& f : run.scenario.faults.signals)
    if (f.robot == robot) close = std::max(close, std::min(f.t_off, run.scenario.horizon));
  return close;
}

double FirstFault(const StudyRun& run) {
  double first = run.scenario.horizon;
  for (const auto& f : run.scenario.faults.signals) first = std::min(first, f.t_on);
  return first;
}

}  // namespace concord
