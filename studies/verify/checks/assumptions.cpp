#include "studies/verify/checks/assumptions.h"

#include <fmt/format.h>

#include "solvers/linalg/certificates.h"

namespace concord {

namespace {

void Controllable(const CheckContext& c, std::vector<ConditionCheck>& out) {
  const Agent& a = c.scenario.robots.at(c.robot);
  const auto k = linalg::ControllabilityRank(a.A, a.B);
  out.push_back(RobotCheck(CheckId::kControllable, c.robot, k.full_rank,
                           k.full_rank ? k.smallest_kept_rel : -1.0 * (k.n - k.rank),
                           fmt::format("rank of [B, AB, ...] = {} of {} (smallest kept singular value {:.3e} relative)",
                                       k.rank, k.n, k.smallest_kept_rel),
                           "Assumption 2"));
}

void SpanningTree(const CheckContext& c, std::vector<ConditionCheck>& out) {
  const auto lost = c.scenario.graph.UnreachableFromLeader();
  std::string lost_text;
  for (int i : lost) lost_text += fmt::format("{}{}", lost_text.empty() ? "" : ", ", i);
  out.push_back(NetworkCheck(CheckId::kSpanningTree, lost.empty(), lost.empty() ? 1.0 : -static_cast<double>(lost.size()),
                             lost.empty() ? "every follower is reachable from the leader"
                                          : "followers " + lost_text + " cannot be reached from the leader",
                             "Assumption 1"));
}

}  // namespace

CheckEntry ControllableCheck() {
  return MakeCheck(CheckId::kControllable, CheckScope::kRobot, CheckPhase::kStatic, CheckLoop::kOnce,
                   "Assumption 2: (A_i, B_i) is controllable (rank of [B, AB, ...])", Controllable);
}

CheckEntry SpanningTreeCheck() {
  return MakeCheck(CheckId::kSpanningTree, CheckScope::kNetwork, CheckPhase::kStatic, CheckLoop::kOnce,
                   "Assumption 1: every follower is reachable from the leader (a spanning tree rooted at it)",
                   SpanningTree);
}

}  // namespace concord
