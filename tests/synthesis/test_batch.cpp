// Many robots at once: identical agents share one solve, and the answers do not depend on the
// number of threads.
#define BOOST_TEST_MODULE batch
#include <boost/test/unit_test.hpp>

#include "synthesis/batch.h"

using namespace concord::synthesis;

namespace {

// A double integrator in the plane with mass m (the paper's agents).
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> MassAgent(double m) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 2);
  A(0, 2) = A(1, 3) = 1.0;
  B(2, 0) = B(3, 1) = 1.0 / m;
  return {A, B};
}

}  // namespace

BOOST_AUTO_TEST_CASE(identical_agents_are_solved_once_and_threads_change_nothing) {
  const std::vector<double> masses = {1.0, 3.0, 1.0, 0.8, 3.0, 1.0, 2.5, 0.8};
  std::vector<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> agents;
  for (double m : masses) agents.push_back(MassAgent(m));
  std::vector<AgentProblem> problems;
  for (std::size_t k = 0; k < agents.size(); ++k)
    problems.push_back({static_cast<int>(k + 1), &agents[k].first, &agents[k].second});
  for (const std::string backend : {"care", "ipopt"}) {
    SynthOptions o;
    o.form = Form::kProof;
    o.objective = Objective::kMinTrace;
    o.qmin = 1.0;
    o.backend = backend;
    BatchStatistics one, three;
    const auto a = SynthesizeAgents(problems, o, {backend}, 1, &one);
    const auto b = SynthesizeAgents(problems, o, {backend}, 3, &three);
    BOOST_TEST(one.distinct == 4);
    BOOST_TEST(three.jobs == 3);
    for (std::size_t k = 0; k < problems.size(); ++k) {
      BOOST_TEST_INFO(backend << " robot " << k + 1);
      BOOST_REQUIRE(a[k].size() == 1);
      BOOST_TEST(a[k][0].robot == static_cast<int>(k + 1));
      BOOST_TEST(b[k][0].robot == static_cast<int>(k + 1));
      BOOST_TEST(a[k][0].P.size() == 16);
      BOOST_TEST((a[k][0].P - b[k][0].P).cwiseAbs().maxCoeff() == 0.0);
      BOOST_TEST((a[k][0].K - b[k][0].K).cwiseAbs().maxCoeff() == 0.0);
      BOOST_TEST(a[k][0].objective == b[k][0].objective);
      // a shared answer is the one its own solve gives
      const AgentResult alone = SynthesizeAgent(static_cast<int>(k + 1), agents[k].first, agents[k].second, o);
      BOOST_TEST((alone.P - a[k][0].P).cwiseAbs().maxCoeff() == 0.0);
      BOOST_TEST(alone.status == a[k][0].status);
    }
  }
}

BOOST_AUTO_TEST_CASE(an_ipopt_solve_that_runs_another_does_not_deadlock) {
  // form8 max-rate first finds the supremum of lambda_min(Q) with Ipopt, inside its own solve.
  const auto a = MassAgent(1.0), b = MassAgent(2.0);
  const std::vector<AgentProblem> problems = {{1, &a.first, &a.second}, {2, &b.first, &b.second}};
  SynthOptions o;
  o.form = Form::kForm8;
  o.objective = Objective::kMaxRate;
  o.qmin = 0.01;
  const auto r = SynthesizeAgents(problems, o, {"ipopt"}, 2);
  BOOST_REQUIRE(r.size() == 2);
  for (const auto& one : r) BOOST_TEST(one.front().P.size() == 16);
}
