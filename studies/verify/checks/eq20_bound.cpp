#include "studies/verify/checks/eq20_bound.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "solvers/linalg/sparse_spectra.h"
#include "studies/verify/checks/eq08_lmi.h"

namespace concord {

double ProofQbarMin(const Scenario& s) {
  double qbar = INFINITY;
  for (const auto& [i, a] : s.robots)
    qbar = std::min(qbar, AdmittedQmin(LmiForm::kProof, a.A, a.B, s.gains.robots.at(i).P));
  return qbar;
}

std::string IterativeNote(const BoundSeries& B, const char* norm, std::size_t certified, std::size_t refined,
                          const char* decision) {
  if (!B.iterative) return "";
  return fmt::format("; {} iterative (values: estimates from below, |M v| / |v|): {} decided at {} of {} output times "
                     "by a certified bracket [estimate, upper bound] (Lanczos to a Ritz tolerance of {:.0e} or {:.0e} "
                     "where a closer estimate was needed: {} times), at the other {} by the Lanczos estimate alone "
                     "(not certified)",
                     norm, decision, certified, B.t.size(), B.loose_tolerance, linalg::kRitzTolerance, refined,
                     B.t.size() - certified);
}

namespace {

void DynamicMargin(const CheckContext& c, std::vector<ConditionCheck>& out) {
  const double qbar = ProofQbarMin(c.scenario);
  const SeriesSummary& sum = c.run->summary;
  const BoundSeries& B = c.run->bound;
  const double K = std::max<double>(1.0, static_cast<double>(B.t.size()));
  out.push_back(NetworkCheck(CheckId::kDynamicMargin, sum.margin_min > 0, sum.margin_min,
                             fmt::format("min margin(t) {:.6g} at t = {:.4g} s; positive at {:.4g} % of the output times; "
                                         "lambda_min(Qbar) = {:.6g}{}",
                                         sum.margin_min, sum.margin_min_t, 100.0 * sum.margin_positive / K, qbar,
                                         IterativeNote(B, "sigma_max(M_R)", B.r_certified, B.r_refined, "the sign of margin(t)")),
                             "(20) with Kronecker blocks, spectral norms; Q_i: the largest the P_i admit (proof form); "
                             "R and Pi0 use absolute states (they depend on the origin)"));
}

// Settled: over the run's last 10 % the state moves by less than 1e-2 (relative).
void GainsBounded(const CheckContext& c, std::vector<ConditionCheck>& out) {
  const int i = c.robot;
  const std::string& name = c.run->adaptive_names[c.variant];
  const AdaptiveRange g = RangeOf(*c.run, i, c.variant);
  const double drift = (g.late_hi - g.late_lo) / std::max(1.0, std::abs(g.late_hi));
  out.push_back(RobotCheck(CheckId::kGainsBounded, i, std::isfinite(g.hi) && std::isfinite(g.lo) && drift < 1e-2,
                           1e-2 - drift,
                           fmt::format("{}_{} in [{:.6g}, {:.6g}] over the run; over its last 10 % it moves by {:.3g} "
                                       "(relative): {}",
                                       name, i, g.lo, g.hi, drift, drift < 1e-2 ? "settled" : "not settled"),
                           name));
}

// After the last fault window closes (none after a permanent fault).
void UltimateBoundXi(const CheckContext& c, std::vector<ConditionCheck>& out) {
  double last_close = 0.0;
  bool permanent = false;
  for (const auto& f : c.scenario.faults.signals) {
    if (std::isinf(f.t_off)) permanent = true;
    else last_close = std::max(last_close, f.t_off);
  }
  const double t_end = std::isnan(c.run->t_last) ? 0.0 : c.run->t_last;  // streamed or kept, the run's last sample
  if (!permanent && last_close >= t_end) {
    out.push_back(NotDecidedCheck(CheckId::kUltimateBoundXi, 0,
                                  fmt::format("the run ends at t = {:.6g} s, before the last fault window closes at "
                                              "{:.6g} s: there is no 'after the last fault' to bound",
                                              t_end, last_close),
                                  "margin: the bound itself, max |xi| after the last fault (a size, not a pass/fail)"));
    return;
  }
  const BoundSeries& B = c.run->bound;
  double ub = 0.0;
  for (std::size_t k = 0; k < B.t.size(); ++k)
    if (B.t[k] >= last_close) ub = std::max(ub, std::sqrt(B.xi_norm2[k]));
  out.push_back(NetworkCheck(CheckId::kUltimateBoundXi, !permanent && last_close < c.run->t_last, ub,
                             permanent ? "a permanent fault never ends: no ultimate bound after the last fault"
                                       : fmt::format("max |xi(t)| = {:.6g} over t >= {:.4g} s (after the last fault window)",
                                                     ub, last_close),
                             "margin: the bound itself, max |xi| after the last fault (a size, not a pass/fail)"));
}

}  // namespace

CheckEntry DynamicMarginCheck() {
  return MakeCheck(CheckId::kDynamicMargin, CheckScope::kNetwork, CheckPhase::kDynamic, CheckLoop::kOnce,
                   "(20) term by term: the margin (positive where (20) certifies V-dot <= 0) at every output time",
                   DynamicMargin);
}

CheckEntry GainsBoundedCheck() {
  return MakeCheck(CheckId::kGainsBounded, CheckScope::kRobot, CheckPhase::kDynamic, CheckLoop::kEachAdaptiveState,
                   "each adaptive gain (c_i, beta_i) settles over the last 10 % of the run", GainsBounded);
}

CheckEntry UltimateBoundXiCheck() {
  return MakeCheck(CheckId::kUltimateBoundXi, CheckScope::kNetwork, CheckPhase::kDynamic, CheckLoop::kOnce,
                   "the ultimate bound of |xi| after the last fault window (a size, not a pass/fail)",
                   UltimateBoundXi);
}

}  // namespace concord
