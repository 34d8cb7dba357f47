// Claims checked on hand-built study runs (test_claims, test_not_decided): the claim table's
// entry by id, and a run of followers with given ISEs and nothing else.
#pragma once

#include <string>
#include <vector>

#include <boost/test/unit_test.hpp>

#include "studies/paper/claims.h"
#include "studies/paper/run_measures.h"

namespace concord_test {

// The claim `id` of the table (the test fails when there is none).
inline const concord::ClaimSpec& Spec(const std::string& id) {
  for (const auto& s : concord::ClaimTable())
    if (s.id == id) return s;
  BOOST_FAIL("no claim " << id);
  throw;
}

// A run of ises.size() followers, robot i with ISE ises[i - 1], no samples.
inline concord::StudyRun RunWithIse(concord::RunId id, const std::vector<double>& ises) {
  concord::StudyRun r;
  r.id = id;
  for (std::size_t i = 0; i < ises.size(); ++i) {
    concord::RobotMetrics m;
    m.id = static_cast<int>(i + 1);
    m.ise = ises[i];
    r.result.robots.push_back(m);
  }
  r.result.followers = static_cast<int>(ises.size());
  return r;
}

}  // namespace concord_test
