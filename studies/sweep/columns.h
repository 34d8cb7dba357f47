// The fields a sweep point records, defined once: each is a results.csv column, an entry of the
// results.jsonl object, or both, with what it means and how it is read off the point's outcome.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lib/network/simulation.h"
#include "lib/theorem1/series_summary.h"
#include "studies/sweep/spec.h"

#include "studies/sweep/status.h"

namespace concord {

// What one point produced, part by part. A part is complete or absent: a point that failed
// part-way keeps the parts it finished, and its record shows them (their cells filled, their
// JSON objects present).
struct PointOutcome {
  const SweepPoint* point = nullptr;
  PointStatus status = PointStatus::kOk;
  double diverged_time = 0.0;  // diverged: the time of the blow-up or the integrator's failure
  std::string reason;          // diverged, failed: why
  struct Simulation {
    ode::IntegrationResult integration;
    std::vector<RobotMetrics> robots;
  };
  std::optional<Simulation> simulation;
  struct Statics {  // verify's static checks
    int failing = 0;
    std::vector<std::string> failing_labels;  // "id (scope, reading)"; empty when counted
    std::optional<nlohmann::json> failing_counts;  // with robot files: studies/sweep/failing.h
    double lmi_proof_min = INFINITY, lmi_form8_min = INFINITY;
    std::optional<double> r_lg_eig_margin, r_lg_sym_margin;
    std::optional<bool> spanning_tree;
  };
  std::optional<Statics> statics;
  struct Lyapunov {  // verify's dynamic checks on the analysis grid (ok points only)
    SeriesSummary summary;
    double vdot_samples = 1.0, bound_samples = 1.0;  // at least 1 (the fractions' denominators)
    double c_gt_gamma1_min = INFINITY;               // +inf: the law has no c
    bool gains_bounded = true;
    double xi_ultimate_bound = NAN;
  };
  std::optional<Lyapunov> lyapunov;
};

// per_robot: auto puts the per-robot metrics in files above this many followers (the threshold
// of metrics.json, studies/common/simulate_outputs.h).
constexpr int kRobotColumnsUpTo = 100;
// True when the spec's points write their per-robot metrics to robots/point_<index>.csv (and
// results.csv has aggregate columns in place of ise_<i>, ...).
bool RobotFiles(const SweepSpec& spec, int followers);

// The results.csv header: index, law, the axes, status, diverged_time, reason, the summary and
// Lyapunov columns, then per robot i the metrics (ise_i, iae_i, ...) — or, with robot files, the
// aggregates over robots (ise_max, ...) and robots_csv.
std::vector<std::string> SweepColumns(const SweepSpec& spec, int followers);
// What each column means (sweep.json, the summary page).
nlohmann::json SweepColumnDefinitions(bool robot_files = false);

// The point's results.csv row (one cell per SweepColumns entry) and results.jsonl object (with
// robot files: no metrics.robots, metrics.robots_csv instead).
std::vector<std::string> SweepCells(const SweepSpec& spec, int followers, const PointOutcome& o);
nlohmann::json SweepRecord(const SweepSpec& spec, const PointOutcome& o, bool robot_files = false);
// The point's per-robot table (robots/point_<index>.csv): id and the per-robot columns of
// results.csv, one row per robot; empty when the point has no simulation.
std::string SweepRobotsCsv(const PointOutcome& o);
std::string SweepRobotsCsvName(int index);  // "robots/point_<index>.csv"

}  // namespace concord
