// How results.jsonl records the static checks that fail at a point. Up to kRobotColumnsUpTo
// followers (and without robot files) as the list of labels, as always; with robot files a count
// per check id and its first few labels, so a line stays small at N = 10,000 (where a platoon can
// fail 30,000 rows: 1.3 MB of labels per line).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/verify/checks/check.h"

namespace concord {

// Labels kept per check id in the counted form.
inline constexpr std::size_t kFailingWitnesses = 3;

struct FailingCount {
  std::string id;                  // ToString(CheckId)
  std::size_t count = 0;
  std::vector<std::string> first;  // the first kFailingWitnesses labels, in report order
};

// The failing rows of checks counted per id, ids in the order they first fail.
std::vector<FailingCount> CountFailing(const std::vector<ConditionCheck>& checks);

// {"count": total, "by_check": [{"id", "count", "first"}, ...]}.
nlohmann::json FailingCountsJson(const std::vector<FailingCount>& counts);

}  // namespace concord
