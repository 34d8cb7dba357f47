#include "studies/sweep/failing.h"

#include <algorithm>

namespace concord {

std::vector<FailingCount> CountFailing(const std::vector<ConditionCheck>& checks) {
  std::vector<FailingCount> out;
  for (const auto& c : checks) {
    if (c.holds) continue;
    const std::string id = ToString(c.id);
    auto it = std::find_if(out.begin(), out.end(), [&](const FailingCount& f) { return f.id == id; });
    if (it == out.end()) it = out.insert(out.end(), FailingCount{id, 0, {}});
    ++it->count;
    if (it->first.size() < kFailingWitnesses) it->first.push_back(c.Label());
  }
  return out;
}

nlohmann::json FailingCountsJson(const std::vector<FailingCount>& counts) {
  std::size_t total = 0;
  nlohmann::json by = nlohmann::json::array();
  for (const auto& f : counts) {
    total += f.count;
    by.push_back({{"id", f.id}, {"count", f.count}, {"first", f.first}});
  }
  return {{"count", total}, {"by_check", by}};
}

}  // namespace concord
