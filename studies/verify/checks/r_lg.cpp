#include "studies/verify/checks/r_lg.h"

#include <fmt/format.h>

#include "lib/theorem1/exact_conditions.h"
#include "lib/theorem1/r_lg.h"
#include "solvers/linalg/certificates.h"
#include "synthesis/network_r.h"

namespace concord {

ConditionCheck RLgCheck(const Graph& graph, double r, const std::string& reading, bool prove) {
  const auto rr = synthesis::MinimalR(graph, reading);
  const double margin = r * rr.lambda - 1.0;
  std::string how;
  if (rr.how.iterative_blocks) {
    const linalg::SpectralEstimate& e = rr.how.at_min;
    how = fmt::format(" ({} blocks, the largest {} robots; at the minimum {}, residual {:.3g}, {})", rr.how.blocks,
                      rr.how.largest_block, linalg::ToString(e.method), e.residual,
                      rr.how.certified ? "certified" : "NOT certified");
  }
  // An iterative estimate that is not certified proves nothing: the check fails (its margin says
  // by how much the estimate would have passed).
  const bool proven = !rr.how.iterative_blocks || rr.how.certified;
  ConditionCheck check = NetworkCheck(CheckId::kRLgGeI, margin >= 0 && proven, margin,
                      fmt::format("r = {} gives r * {:.6g} - 1 = {:.6g}; {}{}", r, rr.lambda, margin, rr.detail, how),
                      reading);
  // The symmetric-part reading is a definiteness claim: r (L + G + (L + G)^T) / 2 - I >= 0.
  if (prove && reading == std::string("symmetric_part")) check.proof = ProveRLgSymmetricPart(graph, r, rr.lambda);
  return check;
}

namespace {

void Lemma1(const CheckContext& c, std::vector<ConditionCheck>& out) {
  const Graph& g = c.scenario.graph;
  double hasym = 0.0, hmin = 0.0;
  if (g.size() <= kDenseReadingsUpTo) {
    const Eigen::MatrixXd H = g.H();
    hasym = (H - H.transpose()).norm();
    hmin = linalg::MinEigSym(H);
  } else {
    const SparseMatrix H = SparseH(g);
    hasym = (H - SparseMatrix(H.transpose())).norm();
    hmin = SymmetricPartReading(g).lambda;
  }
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
