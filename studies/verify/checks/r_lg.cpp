#include "studies/verify/checks/r_lg.h"

#include <fmt/format.h>

#include "solvers/linalg/certificates.h"
#include "synthesis/network_r.h"

namespace concord {

ConditionCheck RLgCheck(const Graph& graph, double r, const std::string& reading) {
  const auto rr = synthesis::MinimalR(graph, reading);
  const double margin = r * rr.lambda - 1.0;
  return NetworkCheck(CheckId::kRLgGeI, margin >= 0, margin,
                      fmt::format("r = {} gives r * {:.6g} - 1 = {:.6g}; {}", r, rr.lambda, margin, rr.detail), reading);
}

namespace {

void Lemma1(const CheckContext& c, std::vector<ConditionCheck>& out) {
  const Eigen::MatrixXd H = c.scenario.graph.H();
  const double hasym = (H - H.transpose()).norm();
  const double hmin = linalg::MinEigSym(H);
  out.push_back(NetworkCheck(CheckId::kLemma1LgSymmetricPd, hasym == 0.0 && hmin > 0, hasym == 0.0 ? hmin : -hasym,
                             fmt::format("||(L + G) - (L + G)^T||_F = {:.6g}; lambda_min of the symmetric part {:.6g}{}",
                                         hasym, hmin,
                                         hasym == 0.0 ? ""
                                                      : ": L + G of a directed graph is not symmetric, as Lemma 1 claims"),
                             "Lemma 1 as printed"));
}

void RLgGeI(const CheckContext& c, std::vector<ConditionCheck>& out) {
  for (const char* reading : kRLgReadings) out.push_back(RLgCheck(c.scenario.graph, c.scenario.law.Robots("r").all, reading));
}

}  // namespace

CheckEntry Lemma1Check() {
  return MakeCheck(CheckId::kLemma1LgSymmetricPd, CheckScope::kNetwork, CheckPhase::kStatic, CheckLoop::kOnce,
                   "Lemma 1 as printed: L + G is symmetric and positive definite", Lemma1);
}

CheckEntry RLgGeICheck() {
  return MakeCheck(CheckId::kRLgGeI, CheckScope::kNetwork, CheckPhase::kStatic, CheckLoop::kOnce,
                   "r (L + G) >= I under the eigenvalues and the symmetric_part readings", RLgGeI);
}

}  // namespace concord
