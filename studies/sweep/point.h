// One sweep point: the base scenario with the point's overrides, simulated, its metrics and its
// Lyapunov margins, as a results.csv row and a results.jsonl object (columns.h defines both). No
// printing, no files.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "studies/sweep/columns.h"
#include "studies/sweep/spec.h"
#include "studies/verify/conditions.h"

namespace concord {

struct SweepPointResult {
  int index = 0;
  PointStatus status = PointStatus::kOk;
  double diverged_time = 0.0;       // diverged: the time of the blow-up or the integrator's failure
  std::string reason;               // diverged, failed: why
  std::vector<std::string> cells;   // the results.csv row, one cell per SweepColumns entry
  std::string json;                 // the results.jsonl line (no newline)
  std::string robots_csv;           // with robot files (RobotFiles): robots/point_<index>.csv's text
  double wall_s = 0.0;              // not part of the results (timings.csv)
};

// Static conditions depend on the robots' (A, B), the gains and the graph only, and cost an Ipopt
// solve per robot (form (8)'s supremum): computed once per distinct input, shared by threads.
class StaticConditionCache {
 public:
  std::vector<ConditionCheck> Get(const Scenario& s);

 private:
  struct Entry {
    std::once_flag once;
    std::vector<ConditionCheck> checks;
  };
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Entry>> entries_;
};

// The loaded base scenario's YAML and the context every point shares.
struct SweepContext {
  const SweepSpec* spec = nullptr;
  YAML::Node base_root;  // the base scenario as read
  int followers = 0;     // of the base scenario
  bool run_progress = false;  // each point's run reports on stderr when it is long (RunProgress)
  StaticConditionCache statics;
};

// Never throws for a point's own trouble: a bad value, a failed synthesis or integration is the
// point's status. Thread-safe (the context's cache is shared).
SweepPointResult RunSweepPoint(SweepContext& ctx, const SweepPoint& p);

// One CSV line (RFC 4180 quoting where needed), without the newline.
std::string CsvLine(const std::vector<std::string>& cells);

}  // namespace concord
