// The qualitative claims of the paper's Section IV, each decided on concord's runs by a criterion
// written out with the claim. The criteria are fixed here, the same for every run, and never
// adjusted to the outcome.
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include <fmt/format.h>

#include "lib/network/state_layout.h"
#include "studies/paper/claims.h"
#include "studies/paper/run_measures.h"

namespace concord {

namespace {

const RunId kNoneLow(PaperLaw::kNone, Severity::kLow);
const RunId kProposedLow(PaperLaw::kProposed, Severity::kLow);
const RunId kProposedHigh(PaperLaw::kProposed, Severity::kHigh);
const RunId kHuLow(PaperLaw::kHu, Severity::kLow);
const RunId kHuHigh(PaperLaw::kHu, Severity::kHigh);
const RunId kLvLow(PaperLaw::kLv, Severity::kLow);
const RunId kIsolationChain = RunId::Table3Case("isolation_fig3");
const RunId kIsolationFig14 = RunId::Table3Case("isolation_fig14");

std::string T(double t) { return std::isinf(t) ? std::string("never") : fmt::format("{:.2f} s", t); }
nlohmann::json TimeJson(double t) { return std::isinf(t) ? nlohmann::json(nullptr) : nlohmann::json(t); }
std::string Key(int robot) { return std::to_string(robot); }

// ---- Windows: a claim speaks of a window of its runs; evidence that does not cover it decides nothing.

ClaimOutcome NotDecided(std::string why) {
  ClaimOutcome o;
  o.evidence = "not decided: " + std::move(why);
  return o;
}

// The end of the run's evidence: its last output sample (the horizon when there are none).
double EvidenceEnd(const StudyRun& run) {
  const auto& t = run.result.trajectory.t;
  return t.empty() ? run.scenario.horizon : std::min(run.scenario.horizon, t.back());
}

// Faults are written but none starts before the horizon: a window "before / after the fault"
// does not exist in this run. robot 0: any robot's fault.
std::optional<std::string> FaultAfterHorizon(const StudyRun& run, int robot = 0) {
  double first = kNever;
  for (const auto& f : run.scenario.faults.signals)
    if (robot == 0 || f.robot == robot) first = std::min(first, f.t_on);
  if (std::isinf(first) || first < run.scenario.horizon) return std::nullopt;
  return fmt::format("run '{}': the horizon {} s ends before {} starts at {} s", run.id.str(), run.scenario.horizon,
                     robot ? fmt::format("f_{}", robot) : std::string("the first fault"), first);
}

// Robot `robot`'s fault window is written but does not close before the horizon.
std::optional<std::string> WindowOpenAtHorizon(const StudyRun& run, int robot) {
  if (auto why = FaultAfterHorizon(run, robot)) return why;
  double close = -kNever;
  for (const auto& f : run.scenario.faults.signals)
    if (f.robot == robot) close = std::max(close, f.t_off);
  if (!(close >= run.scenario.horizon)) return std::nullopt;
  return fmt::format("run '{}': f_{}'s window closes at {} s, not before the horizon {} s: nothing after it can be "
                     "judged", run.id.str(), robot, close, run.scenario.horizon);
}

// The run's evidence ends before t (the window [.., t] is cut).
std::optional<std::string> EndsBefore(const StudyRun& run, double t, const std::string& window) {
  const double end = EvidenceEnd(run);
  if (end >= t - 1e-9) return std::nullopt;
  return fmt::format("run '{}' ends at {} s, before the window {} it speaks of is over", run.id.str(), end, window);
}

// The first of the runs' reasons, if any.
std::optional<std::string> FirstReason(const ClaimRuns& r,
                                       const std::function<std::optional<std::string>(const StudyRun&)>& why) {
  for (const StudyRun* run : r)
    if (auto w = why(*run)) return w;
  return std::nullopt;
}

// Why robot 2 did not withdraw when that is no evidence against isolation: the rule was never
// armed, or its fault starts after the horizon. Empty when it did withdraw, or should have.
std::optional<std::string> NoWithdrawalReason(const StudyRun& run) {
  if (Withdrew(run, 2)) return std::nullopt;
  if (auto why = FaultAfterHorizon(run, 2)) return why;
  if (run.scenario.isolation.enabled && !run.result.events.armed_at)
    return fmt::format("run '{}': isolation was never armed (the followers never stayed inside the band for the "
                       "dwell), so robot 2 could not withdraw", run.id.str());
  return std::nullopt;
}

// ---- Convergence times ----------------------------------------------------------------------

ClaimOutcome NoAdaptationMisses30s(const ClaimRuns& r) {
  if (auto why = FaultAfterHorizon(*r[0])) return NotDecided(*why + ": the window before it is not whole");
  ClaimOutcome o;
  bool all = true;
  for (int i : Followers(*r[0])) {
    const double t = ConvergedAt(*r[0], i, 0.0);
    o.values[Key(i)] = TimeJson(t);
    o.evidence += fmt::format("robot {}: {}; ", i, T(t));
    all = all && std::isinf(t);
  }
  o.decision = DecisionOf(all);
  o.evidence = fmt::format("first fault at {} s; converged: ", FirstFault(*r[0])) + o.evidence;
  return o;
}

// Lv (runs[0]) against the others (runs[1..]): "for good" convergence in the first phase decides;
// the first entry into the band is listed beside it as context.
std::function<ClaimOutcome(const ClaimRuns&)> LvSlowerThan(std::vector<PaperLaw> others) {
  return [others](const ClaimRuns& r) {
    if (auto why = FirstReason(r, [](const StudyRun& run) { return FaultAfterHorizon(run); }))
      return NotDecided(*why + ": the first phase is not whole");
    ClaimOutcome o;
    Tally tally;
    const double end = FirstFault(*r[0]);
    for (int i : Followers(*r[0])) {
      const double lv = ConvergedAt(*r[0], i, 0.0), lv_entry = FirstEntry(*r[0], i, 0, end);
      nlohmann::json v = {{"lv", TimeJson(lv)}, {"lv_first_entry", TimeJson(lv_entry)}};
      o.evidence += fmt::format("robot {}: Lv {} (first entry {})", i, T(lv), T(lv_entry));
      for (std::size_t k = 0; k < others.size(); ++k) {
        const double t = ConvergedAt(*r[k + 1], i, 0.0);
        v[ToString(others[k])] = TimeJson(t);
        o.evidence += fmt::format(", {} {} (first entry {})", ToString(others[k]), T(t),
                                  T(FirstEntry(*r[k + 1], i, 0, end)));
        // Neither converging in the phase cannot tell which is slower.
        tally.Add(std::isinf(lv) && std::isinf(t) ? Decision::kNotDecided : DecisionOf(lv > t));
      }
      o.evidence += "; ";
      o.values[Key(i)] = v;
    }
    o.decision = tally.Verdict();
    o.evidence = fmt::format("first phase [0, {} s]; ", end) + o.evidence;
    return o;
  };
}

// Per follower from `from` on: the time from the close of f_2's window (in runs[window_run]) to
// entering the band for good, in runs[0] (named a) and runs[1] (named b), judged robot by robot.
struct Named {
  std::string json, text;  // the key in claims.json, the word in the evidence
};
ClaimOutcome AfterF2Window(const ClaimRuns& r, std::size_t window_run, int from, const Named& a, const Named& b,
                           const std::function<Decision(double, double)>& judge) {
  if (auto why = FirstReason(r, [](const StudyRun& run) { return WindowOpenAtHorizon(run, 2); })) return NotDecided(*why);
  ClaimOutcome o;
  const double t0 = FaultWindowClose(*r[window_run], 2);
  Tally tally;
  for (int i : Followers(*r[0], from)) {
    const double ta = ConvergedAt(*r[0], i, t0) - t0, tb = ConvergedAt(*r[1], i, t0) - t0;
    o.values[Key(i)] = {{a.json, TimeJson(ta)}, {b.json, TimeJson(tb)}};
    o.evidence += fmt::format("robot {}: {} {}, {} {}; ", i, a.text, T(ta), b.text, T(tb));
    tally.Add(judge(ta, tb));
  }
  o.decision = tally.Verdict();
  o.evidence = fmt::format("after t = {} s: ", t0) + o.evidence;
  return o;
}

// Hu's law (runs[0]) takes more than twice the proposed law's time (runs[1]) at high severity.
ClaimOutcome HuTwiceSlowerAtHighSeverity(const ClaimRuns& r) {
  return AfterF2Window(r, 1, 2, {"hu", "Hu"}, {"proposed", "proposed"}, [](double hu, double pr) {
    if (std::isinf(pr)) return std::isinf(hu) ? Decision::kNotDecided : Decision::kNotSupported;
    return DecisionOf(hu > 2.0 * pr);
  });
}

// The proposed law's time at high severity (runs[0]) is within 10 % of the low-severity one (runs[1]).
ClaimOutcome ProposedSameConvergenceTime(const ClaimRuns& r) {
  return AfterF2Window(r, 0, 1, {"high", "high"}, {"low", "low"}, [](double hi, double lo) {
    if (std::isinf(hi) && std::isinf(lo)) return Decision::kNotDecided;
    return DecisionOf(!std::isinf(hi) && !std::isinf(lo) && std::abs(hi - lo) <= 0.1 * lo);
  });
}

// ---- Performance indices --------------------------------------------------------------------

// Law a (runs[0]) has a lower ISE than law b (runs[1]) for every follower from `from` on.
std::function<ClaimOutcome(const ClaimRuns&)> LowerIse(PaperLaw a, PaperLaw b, int from) {
  return [=](const ClaimRuns& r) {
    if (auto why = FirstReason(r, [](const StudyRun& run) { return FaultAfterHorizon(run); }))
      return NotDecided(*why + ": the ISE does not see the fault");
    ClaimOutcome o;
    const std::string an = ToString(a), bn = ToString(b);
    bool all = true;
    for (int i : Followers(*r[0], from)) {
      const double ia = MetricsOf(*r[0], i)->ise, ib = MetricsOf(*r[1], i)->ise;
      o.values[Key(i)] = {{an, ia}, {bn, ib}};
      o.evidence += fmt::format("robot {}: {} {:.4g}, {} {:.4g}; ", i, an, ia, bn, ib);
      all = all && ia < ib;
    }
    o.decision = DecisionOf(all);
    return o;
  };
}

// Robot 1's ISE is the same at both severities under the proposed law (runs 0, 1) and Hu's (2, 3).
ClaimOutcome Robot1UnaffectedByF2(const ClaimRuns& r) {
  if (auto why = FirstReason(r, [](const StudyRun& run) { return FaultAfterHorizon(run, 2); }))
    return NotDecided(*why + ": robot 1's ISE cannot show f_2's effect");
  ClaimOutcome o;
  const double p0 = MetricsOf(*r[0], 1)->ise, p1 = MetricsOf(*r[1], 1)->ise;
  const double h0 = MetricsOf(*r[2], 1)->ise, h1 = MetricsOf(*r[3], 1)->ise;
  o.values = {{"proposed", {p0, p1}}, {"hu", {h0, h1}}};
  o.decision = DecisionOf(std::abs(p1 - p0) <= 1e-9 * p0 && std::abs(h1 - h0) <= 1e-9 * h0);
  o.evidence = fmt::format("proposed {:.6g} / {:.6g}; Hu {:.6g} / {:.6g}", p0, p1, h0, h1);
  return o;
}

// ---- Adaptive gains and control effort ------------------------------------------------------

// A fault window that acts on the last 10 % [T0, T1] of the run (closes inside it, or is still
// open at its end): the gains may still be adapting to it, so "settled" cannot be judged there.
std::optional<std::string> FaultInsideLastTenth(const StudyRun& run, double T0, double T1) {
  for (const auto& f : run.scenario.faults.signals) {
    if (!(f.t_on < T1 && f.t_off > T0)) continue;
    const std::string what = f.t_off >= T1 ? fmt::format("is still open at the end of the run ({} s)", T1)
                                           : fmt::format("closes inside the last 10 % [{}, {}] s of the run", T0, T1);
    return fmt::format("run '{}': f_{}'s window [{}, {}] s {}: the gains may still be adapting to it", run.id.str(),
                       f.robot, f.t_on, f.t_off, what);
  }
  return std::nullopt;
}

ClaimOutcome AdaptiveGainsSettle(const ClaimRuns& r) {
  const StudyRun& run = *r[0];
  const double T1 = run.result.trajectory.t.back(), T0 = 0.9 * T1;
  if (auto why = FaultAfterHorizon(run)) return NotDecided(*why + ": no new value after a fault to settle to");
  if (auto why = FaultInsideLastTenth(run, T0, T1)) return NotDecided(*why);
  ClaimOutcome o;
  const int N = run.result.followers;
  const int na = static_cast<int>(run.result.adaptive_names.size());
  bool all = true;
  for (int i = 1; i <= N; ++i)
    for (int a = 0; a < na; ++a) {
      const int col = StateLayoutOf(run.result).Adaptive(i, a);
      const double end = StateAt(run, col, T1), before = StateAt(run, col, T0);
      const double change = std::abs(end - before);
      const bool settled = change < 1e-3 * std::max(1.0, std::abs(end));
      all = all && settled;
      const std::string& name = run.result.adaptive_names[a];
      o.values[Key(i)][name] = {{"final", end}, {"change_last_10pct", change}};
      if (!settled) o.evidence += fmt::format("robot {} {}: {:.4g} -> {:.4g}; ", i, name, before, end);
    }
  o.decision = DecisionOf(all);
  if (all) o.evidence = "every gain settled";
  else o.evidence = fmt::format("still moving over [{:.0f}, {:.0f}] s: ", T0, T1) + o.evidence;
  return o;
}

// "High effort" against "smooth and non-fluctuating": how fast u_x2 changes decides (its steepest
// change between output samples); the total variation and the peak, which at t = 50 s is the
// compensation of f_2's end under every law, are listed beside it. Runs: Hu, Lv, proposed.
ClaimOutcome HuEffortNotSmoothAt50s(const ClaimRuns& r) {
  if (auto why = FirstReason(r, [](const StudyRun& run) { return EndsBefore(run, 55.0, "[45, 55] s"); }))
    return NotDecided(*why);
  ClaimOutcome o;
  double tv[3], steep[3], peak[3];
  for (int k = 0; k < 3; ++k) {
    const UxVariation v = VariationUx(*r[k], 2, 45, 55);
    tv[k] = v.total;
    steep[k] = v.steepest;
    peak[k] = PeakUx(*r[k], 2, 45, 55);
  }
  o.values = {{"steepest_change", {{"hu", steep[0]}, {"lv", steep[1]}, {"proposed", steep[2]}}},
              {"total_variation", {{"hu", tv[0]}, {"lv", tv[1]}, {"proposed", tv[2]}}},
              {"peak", {{"hu", peak[0]}, {"lv", peak[1]}, {"proposed", peak[2]}}}};
  o.decision = DecisionOf(steep[0] > steep[1] && steep[0] > steep[2]);
  o.evidence = fmt::format("steepest |du_x2/dt| on [45, 55] s: Hu {:.4g}, Lv {:.4g}, proposed {:.4g} (total "
                           "variation {:.4g}, {:.4g}, {:.4g}; peak |u_x2| {:.4g}, {:.4g}, {:.4g})",
                           steep[0], steep[1], steep[2], tv[0], tv[1], tv[2], peak[0], peak[1], peak[2]);
  return o;
}

// Runs: Hu, Lv, proposed.
ClaimOutcome OvershootAtStart(const ClaimRuns& r) {
  if (auto why = FirstReason(r, [](const StudyRun& run) { return EndsBefore(run, 5.0, "[0, 5] s"); }))
    return NotDecided(*why);
  ClaimOutcome o;
  double peak[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (int i : Followers(*r[k])) peak[k] = std::max(peak[k], PeakUx(*r[k], i, 0, 5));
  o.values = {{"hu", peak[0]}, {"lv", peak[1]}, {"proposed", peak[2]}};
  o.decision = DecisionOf(peak[0] > peak[1] && peak[2] > peak[1]);
  o.evidence =
      fmt::format("max |u_xi| on [0, 5] s: Hu {:.4g}, Lv {:.4g}, proposed {:.4g}", peak[0], peak[1], peak[2]);
  return o;
}

// ---- Isolation (Figs 13-15, Table 3) --------------------------------------------------------

ClaimOutcome IsolatedRobotStops(const ClaimRuns& r) {
  if (auto why = FirstReason(r, NoWithdrawalReason)) return NotDecided(*why);
  ClaimOutcome o;
  bool all = true;
  for (const StudyRun* run : r) {
    const RobotMetrics* m = MetricsOf(*run, 2);
    const bool withdrew = m && m->isolated_at;
    const double v = StateAt(*run, StateLayoutOf(run->result).Robot(2, run->scenario.leader.vx_index), run->result.trajectory.t.back());
    o.values[run->id.str()] = {{"isolated_at", withdrew ? nlohmann::json(*m->isolated_at) : nlohmann::json(nullptr)},
                               {"final_vx", v}};
    o.evidence += withdrew ? fmt::format("{}: withdrew at {:.4f} s, final v_x2 = {:.3g}; ", run->id.str(),
                                         *m->isolated_at, v)
                           : fmt::format("{}: robot 2 never withdrew; ", run->id.str());
    all = all && withdrew && v == 0.0;
  }
  o.decision = DecisionOf(all);
  return o;
}

// Robot 2 withdraws in the isolation run, and each of robots 3.. ends inside the band without
// withdrawing (within_band) or outside it or withdrawn (!within_band). `withdrew_at` adds a
// withdrawal's time to the evidence.
ClaimOutcome OthersAfterIsolation(const StudyRun& run, bool within_band, bool withdrew_at) {
  // The claim is about what follows robot 2's withdrawal: without one there is nothing to judge.
  if (!Withdrew(run, 2))
    return NotDecided(NoWithdrawalReason(run).value_or(
        fmt::format("run '{}': robot 2 never withdrew, so what follows its withdrawal cannot be judged", run.id.str())));
  ClaimOutcome o;
  bool all = true;
  for (int i : Followers(run, 3)) {
    const bool withdrew = Withdrew(run, i);
    const double error = FinalSpeedError(run, i);
    const double band = run.scenario.metrics.band;
    const bool as_wanted = within_band ? !withdrew && error <= band : withdrew || error > band;
    o.values[Key(i)] = {{"withdrew", withdrew}, {"final_error", error}};
    if (!withdrew) o.evidence += fmt::format("robot {}: final |v_x error| {:.3g}; ", i, error);
    else if (withdrew_at) o.evidence += fmt::format("robot {}: withdrew at {:.4f} s; ", i, *MetricsOf(run, i)->isolated_at);
    else o.evidence += fmt::format("robot {}: withdrew; ", i);
    all = all && as_wanted;
  }
  o.decision = DecisionOf(all);
  return o;
}

ClaimOutcome ChainIsolationCascades(const ClaimRuns& r) { return OthersAfterIsolation(*r[0], false, true); }
ClaimOutcome AddedLinkSparesTheOthers(const ClaimRuns& r) { return OthersAfterIsolation(*r[0], true, false); }

// Robots 3.. in the Fig. 14 isolation run (runs[0], to the horizon) against the run without
// isolation (runs[1]).
ClaimOutcome IsolationWithAddedLinkBeatsBefore(const ClaimRuns& r) {
  if (!Withdrew(*r[0], 2))
    return NotDecided(NoWithdrawalReason(*r[0]).value_or(
        fmt::format("run '{}': robot 2 never withdrew: there is no 'after isolation' to compare", r[0]->id.str())));
  if (auto why = FaultAfterHorizon(*r[1])) return NotDecided(*why + ": the ISE does not see the fault");
  ClaimOutcome o;
  bool all = true;
  for (int i : Followers(*r[0], 3)) {
    const double after = MetricsOf(*r[0], i)->ise_horizon, before = MetricsOf(*r[1], i)->ise;
    o.values[Key(i)] = {{"isolation_fig14", after}, {"before_isolation", before}};
    o.evidence += fmt::format("robot {}: {:.4g} vs {:.4g}; ", i, after, before);
    all = all && after < before;
  }
  o.decision = DecisionOf(all);
  return o;
}

using L = PaperLaw;

// Figs 5-8 and Table 2: who converges first, whose ISE is lower.
std::vector<ClaimSpec> TrackingClaims() {
  return {
      {"no-adaptation-misses-30s", "Section IV, Fig. 5",
       "the robots were unable to achieve convergence within 30 s [without the adaptive law]",
       "law none, low severity: no follower's |v_xi - v_x0| is inside the band for good before the first fault "
       "starts (the first phase's convergence time is empty for every follower)",
       {kNoneLow}, NoAdaptationMisses30s},
      {"lv-slower-than-proposed", "Section IV, Figs 7(b) and 8(b)",
       "the adaptive law proposed in [28] (Lv) has a slower convergence performance than that of the proposed "
       "adaptive law",
       "low severity: every follower's first-phase convergence time (inside the band for good) under Lv's law is "
       "later than under the proposed law (never converging counts as later; neither converging in the phase "
       "leaves that robot undecided)",
       {kLvLow, kProposedLow}, LvSlowerThan({L::kProposed})},
      {"lv-slowest-to-converge", "Section IV, Figs 6(b), 7(b) and 8(b)",
       "Lv's law is the slowest of the three to converge (slower than the proposed law, which Hu's outweighs)",
       "low severity: every follower's first-phase convergence time under Lv's law is later than under both the "
       "proposed law and Hu's (never converging counts as later; neither converging leaves that pair undecided)",
       {kLvLow, kProposedLow, kHuLow}, LvSlowerThan({L::kProposed, L::kHu})},
      {"hu-tracks-better-at-low-severity", "Section IV, Fig. 6(b) and Table 2",
       "consensus results for [30] (Hu) outweighed the proposed law",
       "low severity: ISE of v_xi - v_x0 under Hu's law is below the proposed law's for robots 2-5 (Table 2's "
       "pattern)",
       {kHuLow, kProposedLow}, LowerIse(L::kHu, L::kProposed, 2)},
      {"proposed-beats-hu-at-high-severity", "Section IV, Table 2",
       "the proposed adaptive law outperforms Hu's law [30] for relatively large fault magnitudes",
       "high severity (10 x f_2): ISE under the proposed law is below Hu's for robots 2-5",
       {kProposedHigh, kHuHigh}, LowerIse(L::kProposed, L::kHu, 2)},
      {"proposed-beats-lv-at-low-severity", "Section IV, Table 2",
       "[the proposed law] outperforms Lv's law [28] for small fault magnitudes",
       "low severity: ISE under the proposed law is below Lv's for every follower",
       {kProposedLow, kLvLow}, LowerIse(L::kProposed, L::kLv, 1)},
  };
}

// Figs 9-12 and Table 2: convergence after the larger fault, the gains, robot 1, control effort.
std::vector<ClaimSpec> SeverityAndEffortClaims() {
  return {
      {"hu-twice-slower-at-high-severity", "Section IV, Figs 10 and 11",
       "with a larger magnitude of f_x2 and f_y2, [30] produces a longer convergence time, more than twice that "
       "of the proposed adaptive law",
       "high severity: for robots 2-5, the time from the close of f_2's window to entering the band for good "
       "(within that phase) under Hu's law exceeds twice the proposed law's; a robot neither law brings into "
       "the band is undecided, one only Hu's law does counts against",
       {kHuHigh, kProposedHigh}, HuTwiceSlowerAtHighSeverity},
      {"proposed-same-convergence-time-at-high-severity", "Section IV, Figs 8(b) and 11(b)",
       "the proposed adaptive law produces the same convergence time as in the previous results in Fig. 8(b)",
       "for every follower, the convergence time after f_2's window closes at high severity is within 10 % of "
       "the low-severity one (only one finite: not the same; neither: undecided)",
       {kProposedHigh, kProposedLow}, ProposedSameConvergenceTime},
      {"adaptive-gains-settle", "Section IV, Fig. 9",
       "the coupling gains c_i and beta_i for the proposed law converged to a new finite value",
       "low severity: over the last 10 % of the run every follower's c_i and beta_i change by less than "
       "1e-3 x max(1, |final value|)",
       {kProposedLow}, AdaptiveGainsSettle},
      {"robot1-unaffected-by-f2", "Section IV, Table 2",
       "robot 1's indices are the same at low and high severity (0.008551 vs 0.00855)",
       "under the proposed and Hu's laws robot 1's ISE at high severity equals the low-severity one to 1e-9 "
       "relative (in the chain robot 1 hears only the leader)",
       {kProposedLow, kProposedHigh, kHuLow, kHuHigh}, Robot1UnaffectedByF2},
      {"hu-effort-not-smooth-at-50s", "Section IV, Fig. 12",
       "Hu's law produced high control effort at 50 s during the fault occurrence period, in contrast to the "
       "smooth and non-fluctuating control input u_x2 obtained using Lv's law and the proposed law",
       "low severity: the steepest change of robot 2's u_x2 over [45, 55] s (largest |du_x2| / dt between "
       "output samples) under Hu's law exceeds both Lv's and the proposed law's",
       {kHuLow, kLvLow, kProposedLow}, HuEffortNotSmoothAt50s},
      {"overshoot-at-start", "Section IV, Fig. 12(a) and (c)",
       "both Hu's law and the proposed law exhibit very high overshoot in the beginning instances",
       "low severity: the largest |u_xi| over the followers on [0, 5] s under Hu's law and under the proposed "
       "law each exceed Lv's",
       {kHuLow, kLvLow, kProposedLow}, OvershootAtStart},
  };
}

// Figs 13-15 and Table 3: robot 2's withdrawal and what it does to the others.
std::vector<ClaimSpec> IsolationClaims() {
  return {
      {"isolated-robot-stops", "Section IV, Fig. 13",
       "robot 2 automatically initiates self-removal from the MRS and stops moving",
       "in both isolation runs robot 2 withdraws (its monitored signal crosses the threshold) and its v_x is 0 "
       "at the horizon (instant braking makes v_x = 0 by construction: the test is that the withdrawal happens)",
       {kIsolationChain, kIsolationFig14}, IsolatedRobotStops},
      {"chain-isolation-cascades", "Section IV, Fig. 13 and Table 3",
       "the ejection of robot 2 [in the chain] ... a cascading effect on the remaining robots that are indirectly "
       "connected to robot 2 leads to a failed mission",
       "isolation in the Fig. 3 chain: robot 2 withdraws and each of robots 3-5 ends outside the band "
       "(|v_xi - v_x0| > metrics.band at the horizon, or withdrawn too)",
       {kIsolationChain}, ChainIsolationCascades},
      {"added-link-spares-the-others", "Section IV, Fig. 15",
       "with the additional communication link, the isolated faulty robot 2 does not affect the remaining healthy "
       "robots",
       "isolation in the Fig. 14 topology: robot 2 withdraws, none of robots 3-5 withdraws, and each ends inside "
       "the band",
       {kIsolationFig14}, AddedLinkSparesTheOthers},
      {"isolation-with-added-link-beats-before-isolation", "Section IV, Table 3",
       "the proposed adaptive law with modified topology is much more acceptable for efficient and robust "
       "fault-tolerant control (Table 3: robots 3-5 lower ISE after isolation with Fig. 14 than before isolation)",
       "ISE over the run of robots 3-5 in the Fig. 14 isolation run is below their ISE in the low-severity run "
       "without isolation (Table 3's 'before isolation')",
       {kIsolationFig14, kProposedLow}, IsolationWithAddedLinkBeatsBefore},
  };
}

}  // namespace

const std::vector<ClaimSpec>& ClaimTable() {
  static const std::vector<ClaimSpec> table = [] {
    std::vector<ClaimSpec> all;
    for (auto part : {TrackingClaims, SeverityAndEffortClaims, IsolationClaims})
      for (auto& c : part()) all.push_back(std::move(c));
    return all;
  }();
  return table;
}

}  // namespace concord
