#define BOOST_TEST_MODULE claims
#include <boost/test/unit_test.hpp>

#include <set>

#include "solvers/common/errors.h"
#include "studies/paper/claims.h"
#include "studies/paper/run_measures.h"
#include "../common/claim_runs.h"

using namespace concord;

namespace {

using concord_test::RunWithIse;
using concord_test::Spec;

// One output sample at t = 10 with the leader at v_x = 1 and follower i at v_x = vx[i - 1];
// withdrawn robots (ids) carry an isolation time.
StudyRun IsolationRun(const std::vector<double>& vx, const std::set<int>& withdrawn) {
  StudyRun r = RunWithIse(RunId::Table3Case("isolation_fig14"), std::vector<double>(vx.size(), 1.0));
  const int n = 4, N = static_cast<int>(vx.size());
  r.result.n = n;
  r.result.m = 2;
  r.scenario.leader.vx_index = 2;
  r.scenario.metrics.band = 0.05;
  Trajectory& tr = r.result.trajectory;
  tr.state_size = n * (N + 1);
  tr.t = {10.0};
  tr.y.assign(tr.state_size, 0.0);
  tr.y[2] = 1.0;
  for (int i = 1; i <= N; ++i) tr.y[n * i + 2] = vx[i - 1];
  for (auto& m : r.result.robots)
    if (withdrawn.count(m.id)) m.isolated_at = 5.0;
  return r;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_table_lists_the_16_claims_of_section_iv_once_each) {
  const auto& table = ClaimTable();
  BOOST_TEST(table.size() == 16u);
  std::set<std::string> ids;
  for (const auto& c : table) {
    BOOST_TEST(ids.insert(c.id).second, "duplicate id " << c.id);
    BOOST_TEST(c.source.rfind("Section IV", 0) == 0u, c.id);
    BOOST_TEST(!c.statement.empty(), c.id);
    BOOST_TEST(!c.criterion.empty(), c.id);
    BOOST_TEST(!c.needs.empty(), c.id);
    BOOST_TEST(static_cast<bool>(c.decide), c.id);
  }
  BOOST_TEST(table.front().id == "no-adaptation-misses-30s");
  BOOST_TEST(table.back().id == "isolation-with-added-link-beats-before-isolation");
}

BOOST_AUTO_TEST_CASE(decisions_print_as_the_outputs_write_them) {
  BOOST_TEST(ToString(Decision::kSupported) == "yes");
  BOOST_TEST(ToString(Decision::kNotSupported) == "no");
  BOOST_TEST(ToString(Decision::kNotDecided) == "undecided");
  BOOST_TEST(ToJson(Decision::kSupported) == nlohmann::json(true));
  BOOST_TEST(ToJson(Decision::kNotSupported) == nlohmann::json(false));
  BOOST_TEST(ToJson(Decision::kNotDecided).is_null());
  BOOST_TEST(SummaryText(Decision::kNotSupported) == "NOT supported");
}

BOOST_AUTO_TEST_CASE(a_tally_is_not_supported_by_one_no_and_undecided_by_one_unknown) {
  Tally all_yes, one_open, one_no;
  for (Tally* t : {&all_yes, &one_open, &one_no}) t->Add(Decision::kSupported);
  one_open.Add(Decision::kNotDecided);
  one_no.Add(Decision::kNotDecided);
  one_no.Add(Decision::kNotSupported);
  BOOST_TEST((all_yes.Verdict() == Decision::kSupported));
  BOOST_TEST((one_open.Verdict() == Decision::kNotDecided));
  BOOST_TEST((one_no.Verdict() == Decision::kNotSupported));
}

BOOST_AUTO_TEST_CASE(run_ids_name_the_runs_as_the_outputs_do) {
  BOOST_TEST(RunId(PaperLaw::kProposed, Severity::kLow).str() == "proposed-low");
  BOOST_TEST(RunId(PaperLaw::kHu, Severity::kHigh).str() == "hu-high");
  BOOST_TEST(RunId::Table3Case("isolation_fig3_stopped_broadcast").str() == "isolation-fig3-stopped-broadcast");
  BOOST_TEST((ParseStudyScope("figures") == StudyScope::kFigures));
  BOOST_CHECK_THROW(ParseStudyScope("table9"), InputError);
}

BOOST_AUTO_TEST_CASE(an_ise_claim_is_decided_on_hand_made_runs) {
  const ClaimSpec& spec = Spec("proposed-beats-lv-at-low-severity");  // every follower, proposed below Lv
  Study st;
  st.runs.push_back(RunWithIse(RunId(PaperLaw::kProposed, Severity::kLow), {1.0, 2.0}));
  st.runs.push_back(RunWithIse(RunId(PaperLaw::kLv, Severity::kLow), {1.5, 2.5}));
  Claim c = CheckClaim(spec, st);
  BOOST_TEST((c.decision == Decision::kSupported));
  BOOST_TEST(c.values["2"]["lv"].get<double>() == 2.5);
  BOOST_TEST(c.evidence == "robot 1: proposed 1, lv 1.5; robot 2: proposed 2, lv 2.5; ");

  st.runs[1].result.robots[1].ise = 1.9;  // robot 2 better under Lv
  BOOST_TEST((CheckClaim(spec, st).decision == Decision::kNotSupported));
}

BOOST_AUTO_TEST_CASE(a_claim_without_its_runs_or_with_a_failed_one_is_not_decided) {
  const ClaimSpec& spec = Spec("proposed-beats-lv-at-low-severity");
  Study st;
  st.runs.push_back(RunWithIse(RunId(PaperLaw::kProposed, Severity::kLow), {1.0}));
  Claim missing = CheckClaim(spec, st);
  BOOST_TEST((missing.decision == Decision::kNotDecided));
  BOOST_TEST(missing.evidence.find("run 'lv-low' is not part of this reproduction") != std::string::npos);
  BOOST_TEST(missing.values.is_null());

  st.runs.push_back(RunWithIse(RunId(PaperLaw::kLv, Severity::kLow), {2.0}));
  st.runs[0].result.integration.status = ode::IntegratorStatus::kTooMuchWork;
  Claim failed = CheckClaim(spec, st);
  BOOST_TEST((failed.decision == Decision::kNotDecided));
  BOOST_TEST(failed.evidence == "not decided: run 'proposed-low' failed before its horizon");
}

BOOST_AUTO_TEST_CASE(the_added_link_claim_wants_every_other_robot_inside_the_band) {
  const ClaimSpec& spec = Spec("added-link-spares-the-others");
  Study st;
  st.runs.push_back(IsolationRun({1.0, 0.0, 1.01, 0.99, 1.0}, {2}));
  BOOST_TEST((CheckClaim(spec, st).decision == Decision::kSupported));
  BOOST_TEST(FinalSpeedError(st.runs[0], 3) == 0.01, boost::test_tools::tolerance(1e-12));

  st.runs[0] = IsolationRun({1.0, 0.0, 1.01, 0.8, 1.0}, {2});  // robot 4 ends outside
  Claim c = CheckClaim(spec, st);
  BOOST_TEST((c.decision == Decision::kNotSupported));
  BOOST_TEST(c.values["4"]["withdrew"].get<bool>() == false);

  st.runs[0] = IsolationRun({1.0, 0.0, 1.0, 1.0, 1.0}, {2, 5});  // robot 5 withdraws too
  BOOST_TEST((CheckClaim(spec, st).decision == Decision::kNotSupported));
  // Robot 2 never withdraws: the claim is about what follows a withdrawal (test_not_decided.cpp).
  st.runs[0] = IsolationRun({1.0, 1.0, 1.0, 1.0, 1.0}, {});
  BOOST_TEST((CheckClaim(spec, st).decision == Decision::kNotDecided));
}

BOOST_AUTO_TEST_CASE(the_chain_claim_wants_every_other_robot_outside_or_withdrawn) {
  const ClaimSpec& spec = Spec("chain-isolation-cascades");
  Study st;
  StudyRun chain = IsolationRun({1.0, 0.0, 0.5, 0.0, 0.2}, {2, 4});
  chain.id = RunId::Table3Case("isolation_fig3");
  st.runs.push_back(chain);
  Claim c = CheckClaim(spec, st);
  BOOST_TEST((c.decision == Decision::kSupported));
  BOOST_TEST(c.evidence == "robot 3: final |v_x error| 0.5; robot 4: withdrew at 5.0000 s; robot 5: final |v_x error| 0.8; ");
  st.runs[0].result.trajectory.y[4 * 5 + 2] = 1.0;  // robot 5 back in the band
  BOOST_TEST((CheckClaim(spec, st).decision == Decision::kNotSupported));
}

BOOST_AUTO_TEST_CASE(hu_twice_slower_measures_from_the_close_of_f2s_window) {
  // f_2's window closes at 50 s; robot 2 enters the band for good 9 s later under Hu's law and
  // 4 s later under the proposed law; robot 3 only under Hu's law (counts against).
  auto run = [](RunId id, std::optional<double> robot2, std::optional<double> robot3) {
    StudyRun r = RunWithIse(id, {1.0, 1.0, 1.0});
    r.scenario.horizon = 100.0;
    FaultSpec f;
    f.robot = 2;
    f.t_on = 20.0;
    f.t_off = 50.0;
    r.scenario.faults.signals = {f};
    r.result.robots[1].convergence = {{0.0, 20.0, std::nullopt}, {50.0, 100.0, robot2}};
    r.result.robots[2].convergence = {{0.0, 20.0, std::nullopt}, {50.0, 100.0, robot3}};
    return r;
  };
  const ClaimSpec& spec = Spec("hu-twice-slower-at-high-severity");
  Study st;
  st.runs.push_back(run(RunId(PaperLaw::kHu, Severity::kHigh), 9.0, std::nullopt));
  st.runs.push_back(run(RunId(PaperLaw::kProposed, Severity::kHigh), 4.0, std::nullopt));
  Claim c = CheckClaim(spec, st);
  BOOST_TEST((c.decision == Decision::kNotDecided));  // robot 3: neither law brings it in
  BOOST_TEST(c.evidence == "after t = 50 s: robot 2: Hu 9.00 s, proposed 4.00 s; robot 3: Hu never, proposed never; ");
  BOOST_TEST(c.values["2"]["hu"].get<double>() == 9.0);
  BOOST_TEST(c.values["3"]["proposed"].is_null());

  st.runs[0] = run(RunId(PaperLaw::kHu, Severity::kHigh), 9.0, 3.0);
  BOOST_TEST((CheckClaim(spec, st).decision == Decision::kNotSupported));
  st.runs[1] = run(RunId(PaperLaw::kProposed, Severity::kHigh), 4.0, 1.0);
  BOOST_TEST((CheckClaim(spec, st).decision == Decision::kSupported));
}
