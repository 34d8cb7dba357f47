#include "studies/verify/checks/gains.h"

#include <algorithm>

#include <fmt/format.h>

#include "lib/theorem1/exact_conditions.h"
#include "solvers/linalg/certificates.h"

namespace concord {

namespace {

// The printed K and Gamma carry 4 decimals: relative agreement to 1e-3 is what the rounding
// carried through the product allows (DESIGN.md).
constexpr double kConsistencyTol = 1e-3;
constexpr double kSymmetryTol = 1e-12;

// The matrix of the gains file against the one computed from P (by formula).
ConditionCheck Consistency(CheckId id, int i, const Eigen::MatrixXd& file, const Eigen::MatrixXd& computed,
                           const std::string& formula) {
  if (file.size() == 0)
    return RobotCheck(id, i, true, kConsistencyTol, fmt::format("not in the gains file: {} is computed from P", formula));
  const double d = (file - computed).norm() / std::max(file.norm(), 1e-300);
  return RobotCheck(id, i, d <= kConsistencyTol, kConsistencyTol - d,
                    fmt::format("||file - ({})||_F / ||file||_F = {:.3e} (tolerance {:g}: the printed rounding)",
                                formula, d, kConsistencyTol));
}

bool Inverse(const Scenario& s) { return s.gains.convention == "inverse"; }

void PSymmetric(const CheckContext& c, std::vector<ConditionCheck>& out) {
  const Eigen::MatrixXd& P = c.scenario.gains.robots.at(c.robot).P;
  const double asym = (P - P.transpose()).norm() / std::max(P.norm(), 1e-300);
  out.push_back(RobotCheck(CheckId::kPSymmetric, c.robot, asym <= kSymmetryTol, kSymmetryTol - asym,
                           fmt::format("||P - P^T||_F / ||P||_F = {:.3e}", asym)));
}

void PPositiveDefinite(const CheckContext& c, std::vector<ConditionCheck>& out) {
  const Eigen::MatrixXd& P = c.scenario.gains.robots.at(c.robot).P;
  const Eigen::VectorXd ev = linalg::SymmetricPartEigenvalues(P);
  out.push_back(RobotCheck(CheckId::kPPositiveDefinite, c.robot, ev(0) > 0, ev(0),
                           fmt::format("eigenvalues of (P + P^T)/2: [{:.6g} .. {:.6g}]", ev(0), ev(ev.size() - 1)),
                           "symmetric part (P is used as given)"));
  out.back().proof = ProvePPositiveDefinite(P);
}

void KConsistent(const CheckContext& c, std::vector<ConditionCheck>& out) {
  const Scenario& s = c.scenario;
  const AgentGains& g = s.gains.robots.at(c.robot);
  const Eigen::MatrixXd K = GainK(g.P, s.robots.at(c.robot).B, s.gains.convention);
  out.push_back(Consistency(CheckId::kKConsistent, c.robot, g.K_file, K, Inverse(s) ? "-B^T P^-1" : "-B^T P"));
}

void GammaConsistent(const CheckContext& c, std::vector<ConditionCheck>& out) {
  const Scenario& s = c.scenario;
  const AgentGains& g = s.gains.robots.at(c.robot);
  const Eigen::MatrixXd G = GainGamma(g.P, s.robots.at(c.robot).B, s.gains.convention);
  out.push_back(Consistency(CheckId::kGammaConsistent, c.robot, g.Gamma_file, G,
                            Inverse(s) ? "P^-1 B B^T P^-1" : "P B B^T P"));
}

}  // namespace

CheckEntry PSymmetricCheck() {
  return MakeCheck(CheckId::kPSymmetric, CheckScope::kRobot, CheckPhase::kStatic, CheckLoop::kOnce,
                   "P_i is symmetric (relative asymmetry at most 1e-12)", PSymmetric);
}

CheckEntry PPositiveDefiniteCheck() {
  return MakeCheck(CheckId::kPPositiveDefinite, CheckScope::kRobot, CheckPhase::kStatic, CheckLoop::kOnce,
                   "P_i > 0: the smallest eigenvalue of its symmetric part (P is used as given)", PPositiveDefinite);
}

CheckEntry KConsistentCheck() {
  return MakeCheck(CheckId::kKConsistent, CheckScope::kRobot, CheckPhase::kStatic, CheckLoop::kOnce,
                   "the gains file's K_i is the one P_i gives, to the printed rounding (1e-3 relative)", KConsistent);
}

CheckEntry GammaConsistentCheck() {
  return MakeCheck(CheckId::kGammaConsistent, CheckScope::kRobot, CheckPhase::kStatic, CheckLoop::kOnce,
                   "the gains file's Gamma_i is the one P_i gives, to the printed rounding (1e-3 relative)",
                   GammaConsistent);
}

}  // namespace concord
