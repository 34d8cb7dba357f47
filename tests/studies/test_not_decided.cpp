// Every result says what it is: a claim or a check whose evidence does not cover its window is
// not decided, with its reason, never yes or no; verify on a diverged run says the run diverged.
#define BOOST_TEST_MODULE not_decided
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include "studies/paper/claims.h"
#include "studies/paper/run_measures.h"
#include "studies/verify/conditions.h"
#include "../common/claim_runs.h"
#include "../common/concord_cli.h"

using namespace concord;
using namespace concord_test;

namespace {

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Followers 1..N with ISE 1, one output sample at t_end (leader and followers at v_x = 1), a
// fault of robot 2 over [t_on, t_off] and the horizon given.
StudyRun MakeRun(RunId id, int N, double horizon, double t_on, double t_off) {
  StudyRun r = RunWithIse(id, std::vector<double>(N, 1.0));
  r.scenario.horizon = horizon;
  FaultSpec f;
  f.robot = 2;
  f.t_on = t_on;
  f.t_off = t_off;
  r.scenario.faults.signals = {f};
  r.scenario.leader.vx_index = 2;
  r.result.n = 4;
  r.result.m = 2;
  for (RobotMetrics& m : r.result.robots) {
    m.ise_horizon = 1.0;
    m.convergence = {{0.0, std::min(t_on, horizon), std::nullopt}};
  }
  Trajectory& tr = r.result.trajectory;
  tr.state_size = 4 * (N + 1);
  tr.t = {horizon};
  tr.y.assign(tr.state_size, 0.0);
  for (int i = 0; i <= N; ++i) tr.y[4 * i + 2] = 1.0;
  return r;
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_horizon_that_ends_before_the_fault_decides_no_claim_about_it) {
  // docs/errors.md: result-claim-before-fault
  // The fault starts at 30 s, the runs end at 20 s: "no convergence before the first fault"
  // would have been decided yes on a window [0, 20] s that is not the claim's.
  Study st;
  st.runs.push_back(MakeRun(RunId(PaperLaw::kNone, Severity::kLow), 3, 20.0, 30.0, 50.0));
  const Claim c = CheckClaim(Spec("no-adaptation-misses-30s"), st);
  BOOST_TEST((c.decision == Decision::kNotDecided));
  BOOST_TEST(c.evidence == "not decided: run 'none-low': the horizon 20 s ends before the first fault starts at 30 s: "
                           "the window before it is not whole");

  // The ISE claims: an ISE that does not see the fault decides nothing about its magnitude.
  st.runs.push_back(MakeRun(RunId(PaperLaw::kProposed, Severity::kHigh), 3, 20.0, 30.0, 50.0));
  st.runs.push_back(MakeRun(RunId(PaperLaw::kHu, Severity::kHigh), 3, 20.0, 30.0, 50.0));
  st.runs.back().result.robots[1].ise = 2.0;  // would have decided "yes" before
  const Claim ise = CheckClaim(Spec("proposed-beats-hu-at-high-severity"), st);
  BOOST_TEST((ise.decision == Decision::kNotDecided));
  BOOST_TEST(Contains(ise.evidence, "the ISE does not see the fault"), ise.evidence);

  // The same runs with the fault inside the horizon are decided.
  for (auto& r : st.runs) r.scenario.faults.signals[0].t_on = 10.0;
  BOOST_TEST((CheckClaim(Spec("no-adaptation-misses-30s"), st).decision == Decision::kSupported));
}

BOOST_AUTO_TEST_CASE(a_window_that_closes_after_the_horizon_decides_no_convergence_after_it) {
  // docs/errors.md: result-claim-window-after-horizon
  Study st;
  st.runs.push_back(MakeRun(RunId(PaperLaw::kHu, Severity::kHigh), 3, 40.0, 20.0, 50.0));
  st.runs.push_back(MakeRun(RunId(PaperLaw::kProposed, Severity::kHigh), 3, 40.0, 20.0, 50.0));
  const Claim c = CheckClaim(Spec("hu-twice-slower-at-high-severity"), st);
  BOOST_TEST((c.decision == Decision::kNotDecided));
  BOOST_TEST(c.evidence == "not decided: run 'hu-high': f_2's window closes at 50 s, not before the horizon 40 s: "
                           "nothing after it can be judged");
}

BOOST_AUTO_TEST_CASE(windows_of_the_effort_claims_must_lie_inside_the_run) {
  // docs/errors.md: result-claim-effort-window
  Study st;
  for (PaperLaw law : {PaperLaw::kHu, PaperLaw::kLv, PaperLaw::kProposed})
    st.runs.push_back(MakeRun(RunId(law, Severity::kLow), 3, 50.0, 30.0, 40.0));
  const Claim c = CheckClaim(Spec("hu-effort-not-smooth-at-50s"), st);
  BOOST_TEST((c.decision == Decision::kNotDecided));
  BOOST_TEST(c.evidence == "not decided: run 'hu-low' ends at 50 s, before the window [45, 55] s it speaks of is over");
}

BOOST_AUTO_TEST_CASE(gains_that_a_fault_still_drives_in_the_last_tenth_are_not_judged_settled) {
  // docs/errors.md: result-claim-settle-window-open
  // adaptive-gains-settle looks at the last 10 % of the run: a fault window still open at the end
  // (f_4's [40, 80] at horizon 60) or closing inside it leaves nothing settled to judge.
  const ClaimSpec& settle = Spec("adaptive-gains-settle");
  auto decide = [&](double horizon, double t_on, double t_off) {
    Study st;
    st.runs.push_back(MakeRun(RunId(PaperLaw::kProposed, Severity::kLow), 3, horizon, t_on, t_off));
    return CheckClaim(settle, st);
  };
  const Claim open = decide(60.0, 40.0, 80.0);
  BOOST_TEST((open.decision == Decision::kNotDecided));
  BOOST_TEST(open.evidence == "not decided: run 'proposed-low': f_2's window [40, 80] s is still open at the end of "
                              "the run (60 s): the gains may still be adapting to it");
  const Claim closing = decide(100.0, 30.0, 95.0);
  BOOST_TEST((closing.decision == Decision::kNotDecided));
  BOOST_TEST(closing.evidence == "not decided: run 'proposed-low': f_2's window [30, 95] s closes inside the last "
                                 "10 % [90, 100] s of the run: the gains may still be adapting to it");
  BOOST_TEST((decide(60.0, 40.0, kNever).decision == Decision::kNotDecided));  // permanent
  // Closed by the start of the last tenth (the paper's windows at 100 s): decided.
  BOOST_TEST((decide(100.0, 30.0, 90.0).decision == Decision::kSupported));
  BOOST_TEST((decide(100.0, 30.0, 50.0).decision == Decision::kSupported));
}

BOOST_AUTO_TEST_CASE(a_run_where_no_robot_withdraws_decides_no_isolation_claim) {
  // docs/errors.md: result-claim-isolation-never-armed
  // docs/errors.md: result-claim-no-withdrawal
  // Isolation on but never armed (no converged_at, no armed_at): robot 2 could not withdraw.
  StudyRun fig14 = MakeRun(RunId::Table3Case("isolation_fig14"), 5, 100.0, 20.0, 50.0);
  fig14.scenario.isolation.enabled = true;
  StudyRun chain = fig14;
  chain.id = RunId::Table3Case("isolation_fig3");
  Study st;
  st.runs = {chain, fig14, MakeRun(RunId(PaperLaw::kProposed, Severity::kLow), 5, 100.0, 20.0, 50.0)};
  const std::string never_armed = "isolation was never armed (the followers never stayed inside the band for the "
                                  "dwell), so robot 2 could not withdraw";
  for (const char* id : {"isolated-robot-stops", "chain-isolation-cascades", "added-link-spares-the-others",
                         "isolation-with-added-link-beats-before-isolation"}) {
    const Claim c = CheckClaim(Spec(id), st);
    BOOST_TEST((c.decision == Decision::kNotDecided), id);
    BOOST_TEST(Contains(c.evidence, never_armed), id << ": " << c.evidence);
  }
  // Armed, the fault inside the horizon, and still no withdrawal: evidence against the claim.
  for (auto& r : st.runs) r.result.events.armed_at = 5.0;
  BOOST_TEST((CheckClaim(Spec("isolated-robot-stops"), st).decision == Decision::kNotSupported));
  // The claims about what follows a withdrawal stay undecided without one.
  const Claim after = CheckClaim(Spec("added-link-spares-the-others"), st);
  BOOST_TEST((after.decision == Decision::kNotDecided));
  BOOST_TEST(after.evidence ==
             "not decided: run 'isolation-fig14': robot 2 never withdrew, so what follows its withdrawal cannot be judged");
}

BOOST_AUTO_TEST_CASE(a_fault_after_the_horizon_leaves_the_withdrawal_undecided) {
  // docs/errors.md: result-claim-fault-after-horizon
  StudyRun fig14 = MakeRun(RunId::Table3Case("isolation_fig14"), 5, 20.0, 30.0, 50.0);
  fig14.scenario.isolation.enabled = true;
  fig14.result.events.armed_at = 5.0;
  StudyRun chain = fig14;
  chain.id = RunId::Table3Case("isolation_fig3");
  Study st;
  st.runs = {chain, fig14};
  const Claim c = CheckClaim(Spec("isolated-robot-stops"), st);
  BOOST_TEST((c.decision == Decision::kNotDecided));
  BOOST_TEST(c.evidence == "not decided: run 'isolation-fig3': the horizon 20 s ends before f_2 starts at 30 s");
}

BOOST_AUTO_TEST_CASE(every_dynamic_check_of_a_failed_run_is_not_decided) {
  Scenario s;
  SimulationResult r;
  r.n = 4;
  r.m = 2;
  r.followers = 3;
  r.adaptive_names = {"c", "beta"};
  r.integration.status = ode::IntegratorStatus::kNonFinite;
  r.integration.t_reached = 7.5;
  r.integration.message = "dopri5: right-hand side or state not finite at t = 7.5";
  r.integration.options.name = "dopri5";
  Trajectory& tr = r.trajectory;
  tr.state_size = StateLayout(4, 3, 2).size();
  tr.t = {7.0};
  tr.y.assign(tr.state_size, 1.0);
  tr.y[StateLayout(4, 3, 2).Robot(2, 1)] = 1e200;
  s.horizon = 100.0;
  const std::string why = RunFailureReason(s, r);
  BOOST_TEST(Contains(why, "stopped at t = 7.5 s of 100 s (non_finite"), why);
  BOOST_TEST(Contains(why, "the largest state is robot 2's"), why);
  const auto rows = UndecidedDynamicConditions(s, r, why);
  BOOST_TEST(!rows.empty());
  std::size_t gains_bounded = 0;
  for (const auto& c : rows) {
    BOOST_TEST(!c.decided);
    BOOST_TEST(!c.fails());
    BOOST_TEST(c.detail == "not decided: " + why);
    gains_bounded += c.id == CheckId::kGainsBounded;
  }
  BOOST_TEST(gains_bounded == 6u);  // per adaptive state, per robot, as DynamicConditions gives them
  r.integration.status = ode::IntegratorStatus::kOk;
  BOOST_TEST(RunFailureReason(s, r).empty());
}

// leader.x0 = 1e38 is inside the magnitudes (1e300 is refused up front); the run fails at t = 0.
BOOST_AUTO_TEST_CASE(verify_on_a_diverged_run_says_it_diverged_and_exits_1) {
  const fs::path out = Scratch("not_decided", "diverged");
  const concord_test::Run run = Shell("not_decided", kConcord + " verify " + kPaper + " --out " + out.string() +
                                           " --set 'leader.x0=[1e38, 0, 0, 0]'");
  BOOST_TEST(run.code == 1, run.err);
  BOOST_TEST(!Contains(run.err, "SpectralNorm"), run.err);
  BOOST_TEST(Contains(run.err, "concord: verify: the simulation stopped at t = "), run.err);
  BOOST_TEST(Contains(run.err, "the dynamic checks are not decided"), run.err);
  const nlohmann::json report = nlohmann::json::parse(Slurp(out / "report.json"));
  BOOST_TEST(report["simulation"]["status"] == "failed");
  BOOST_TEST(!report["summary"]["not_decided"].empty());
  for (const auto& c : report["conditions"])
    if (c["id"] == "Vdot_nonpositive" || c["id"] == "dynamic_margin") {
      BOOST_TEST(c["holds"].is_null());
      BOOST_TEST(c["detail"].get<std::string>().rfind("not decided: the simulation stopped at t = ", 0) == 0u);
    }
}

BOOST_AUTO_TEST_CASE(verify_bounds_nothing_after_a_fault_window_that_outlasts_the_run) {
  // docs/errors.md: result-xi-bound-before-window
  const fs::path out = Scratch("not_decided", "short");
  const concord_test::Run run = Shell("not_decided", kConcord + " verify " + kPaper + " --out " + out.string() + " --set horizon=40");
  BOOST_TEST(run.code == 0, run.err);
  const nlohmann::json report = nlohmann::json::parse(Slurp(out / "report.json"));
  bool seen = false;
  for (const auto& c : report["conditions"])
    if (c["id"] == "ultimate_bound_xi") {
      seen = true;
      BOOST_TEST(c["holds"].is_null());
      BOOST_TEST(c["detail"].get<std::string>().rfind("not decided: the run ends at t = 40 s, before the last fault", 0) ==
                 0u, c["detail"]);
    }
  BOOST_TEST(seen);
}
