// The result files of a finished sweep, ordered by point index: results.csv, results.jsonl,
// timings.csv and sweep.json (the report, summary.html and the heat maps: studies/sweep/report.h).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lib/scenario/scenario.h"
#include "studies/sweep/journal.h"
#include "studies/sweep/spec.h"
#include "studies/sweep/status.h"

namespace concord {

struct SweepTotals {
  StatusCounts counts;
  double wall_s = 0.0;  // point time, summed
};
// results.csv, results.jsonl and timings.csv into dir; entries ordered by index.
SweepTotals WriteSweepResults(const std::filesystem::path& dir, const std::vector<std::string>& columns,
                              const std::vector<JournalEntry>& entries);

// How the sweep ran (recorded in sweep.json).
struct SweepRunRecord {
  std::string spec_file;
  std::size_t points = 0;
  int jobs = 1, ranks = 1;
  bool resume = false, force = false, plots = true;
  bool robot_files = false;  // per-robot metrics in robots/ (RobotFiles)
};
nlohmann::json SweepJson(const SweepSpec& spec, const SweepRunRecord& run, const StatusCounts& counts,
                         const std::vector<std::string>& columns, const Scenario& base);

}  // namespace concord
