#include "studies/verify/checks/check.h"

#include <algorithm>

#include <fmt/format.h>

#include "lib/laws/law.h"

namespace concord {

const char* ToString(CheckId id) {
  switch (id) {
    case CheckId::kPSymmetric: return "P_symmetric";
    case CheckId::kPPositiveDefinite: return "P_positive_definite";
    case CheckId::kLmiForm8: return "lmi_form8";
    case CheckId::kLmiProofForm: return "lmi_proof_form";
    case CheckId::kQminGt2: return "qmin_gt_2";
    case CheckId::kKConsistent: return "K_consistent";
    case CheckId::kGammaConsistent: return "Gamma_consistent";
    case CheckId::kControllable: return "controllable";
    case CheckId::kConvergenceRate: return "convergence_rate";
    case CheckId::kSpanningTree: return "spanning_tree";
    case CheckId::kLemma1LgSymmetricPd: return "lemma1_LG_symmetric_pd";
    case CheckId::kRLgGeI: return "r_LG_ge_I";
    case CheckId::kVdotNonpositive: return "Vdot_nonpositive";
    case CheckId::kDynamicMargin: return "dynamic_margin";
    case CheckId::kStep14Norm: return "step14_norm";
    case CheckId::kCGtGamma1: return "c_gt_gamma1";
    case CheckId::kGainsBounded: return "gains_bounded";
    case CheckId::kUltimateBoundXi: return "ultimate_bound_xi";
  }
  CONCORD_THROW_UNLESS(false, fmt::format("CheckId {}", static_cast<int>(id)));
}

const char* ToString(CheckScope scope) { return scope == CheckScope::kRobot ? "robot" : "network"; }
const char* ToString(CheckPhase phase) { return phase == CheckPhase::kStatic ? "static" : "dynamic"; }

std::string ConditionCheck::scope() const { return robot ? fmt::format("robot {}", robot) : "network"; }

std::string ConditionCheck::Label() const {
  return std::string(ToString(id)) + " (" + scope() + (reading.empty() ? "" : ", " + reading) + ")";
}

ConditionCheck RobotCheck(CheckId id, int i, bool holds, double margin, std::string detail, std::string reading) {
  return {id, i, holds, margin, std::move(detail), std::move(reading)};
}

ConditionCheck NetworkCheck(CheckId id, bool holds, double margin, std::string detail, std::string reading) {
  return {id, 0, holds, margin, std::move(detail), std::move(reading)};
}

ConditionCheck NotDecidedCheck(CheckId id, int robot, const std::string& why, std::string reading) {
  ConditionCheck c{id, robot, false, 0.0, "not decided: " + why, std::move(reading)};
  c.decided = false;
  return c;
}

CheckEntry MakeCheck(CheckId id, CheckScope scope, CheckPhase phase, CheckLoop loop, std::string summary,
                     CheckFunction run) {
  return {ToString(id), std::move(summary), id, scope, phase, loop, std::move(run)};
}

RunInputs::RunInputs(const Scenario& s, const SimulationResult& r, const LyapunovSeries& L, const BoundSeries& B,
                     const StreamedRanges* streamed)
    : run(r), lyapunov(L), bound(B), summary(Summarise(L, B)), layout(r.n, r.followers, 0), streamed(streamed) {
  t_last = streamed ? streamed->t_last : r.trajectory.t.empty() ? NAN : r.trajectory.t.back();
  const auto law = MakeLaw(s.law, r.n, r.m);
  adaptive_names = law->AdaptiveNames();
  coupling = law->AdaptiveIndex(AdaptiveRole::kCouplingGain);
  layout = StateLayout(r.n, r.followers, static_cast<int>(adaptive_names.size()));
}

AdaptiveRange RangeOf(const RunInputs& in, int i, int a) {
  if (in.streamed) return in.streamed->ranges.at(static_cast<std::size_t>(a) * in.layout.followers() + (i - 1));
  const Trajectory& tr = in.run.trajectory;
  const int col = in.layout.Adaptive(i, a);
  AdaptiveRange g;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    const double v = tr.Y(k, col);
    g.lo = std::min(g.lo, v);
    g.hi = std::max(g.hi, v);
    if (tr.t[k] >= 0.9 * tr.t.back()) {
      g.late_lo = std::min(g.late_lo, v);
      g.late_hi = std::max(g.late_hi, v);
    }
  }
  return g;
}

}  // namespace concord
