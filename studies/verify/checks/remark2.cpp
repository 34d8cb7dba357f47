#include "studies/verify/checks/remark2.h"

#include <algorithm>

#include <fmt/format.h>

#include "solvers/linalg/certificates.h"
#include "studies/verify/checks/eq08_lmi.h"

namespace concord {

namespace {

// With the largest lambda_min(Q) the given P admits under either form.
void ConvergenceRate(const CheckContext& c, std::vector<ConditionCheck>& out) {
  const Agent& a = c.scenario.robots.at(c.robot);
  const Eigen::MatrixXd& P = c.scenario.gains.robots.at(c.robot).P;
  const double form8 = AdmittedQmin(LmiForm::kForm8, a.A, a.B, P), proof = AdmittedQmin(LmiForm::kProof, a.A, a.B, P);
  const Eigen::VectorXd ev = linalg::SymmetricPartEigenvalues(P);
  const double lmax = ev(ev.size() - 1);
  const double eta = lmax > 0 ? std::max(proof, form8) / lmax : 0.0;
  out.push_back(RobotCheck(CheckId::kConvergenceRate, c.robot, eta > 0, eta,
                           fmt::format("eta = lambda_min(Q) / lambda_max(P) = {:.6g} with the largest lambda_min(Q) "
                                       "these P admit under either form (form8 {:.6g}, proof {:.6g})",
                                       eta, form8, proof),
                           "Remark 2, per robot"));
}

void CGtGamma1(const CheckContext& c, std::vector<ConditionCheck>& out) {
  if (c.variant != c.run->coupling) return;
  const int i = c.robot;
  const double lo = RangeOf(*c.run, i, c.variant).lo;
  const double g1 = c.scenario.lyapunov.gamma1.at(i);
  out.push_back(RobotCheck(CheckId::kCGtGamma1, i, lo > g1, lo - g1,
                           fmt::format("min c_{}(t) = {:.6g} against gamma_{}1 = {:.6g}", i, lo, i, g1), "Remark 2"));
}

}  // namespace

CheckEntry ConvergenceRateCheck() {
  return MakeCheck(CheckId::kConvergenceRate, CheckScope::kRobot, CheckPhase::kStatic, CheckLoop::kOnce,
                   "Remark 2's convergence rate eta = lambda_min(Q) / lambda_max(P_i) > 0", ConvergenceRate);
}

CheckEntry CGtGamma1Check() {
  return MakeCheck(CheckId::kCGtGamma1, CheckScope::kRobot, CheckPhase::kDynamic, CheckLoop::kEachAdaptiveState,
                   "Remark 2: the coupling gain c_i(t) stays above gamma_i1 over the run", CGtGamma1);
}

}  // namespace concord
