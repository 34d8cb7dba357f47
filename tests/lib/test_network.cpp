#define BOOST_TEST_MODULE network
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>
#include <cstdlib>
#include <new>

#include "lib/network/network.h"
#include "lib/scenario/scenario.h"
#include "solvers/common/errors.h"

#include "tests/common/count_allocations.h"  // to check the right-hand side allocates nothing

using namespace concord;

namespace {

const std::string kScenario = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";

std::vector<double> PerturbedState(const PlatoonSystem& sys) {
  std::vector<double> y = sys.InitialState();
  for (std::size_t k = 0; k < y.size(); ++k) y[k] += 0.01 * std::sin(1.7 * k + 0.3);
  return y;
}

}  // namespace

BOOST_AUTO_TEST_CASE(rhs_matches_the_closed_loop_by_hand) {
  const Scenario s = LoadScenario(kScenario, {"law.name=none", "topology=fig14"});
  const Platoon p = BuildPlatoon(s);
  auto law = MakeLaw(s.law, 4, 2);
  PlatoonSystem sys(p, *law);
  BOOST_TEST(sys.StateSize() == 4 * 6);
  BOOST_TEST(sys.QuadratureSize() == 5 * 5);
  const std::vector<double> y = PerturbedState(sys);
  const double t = 45.0;  // robot 1, 2 and 4 faults active
  sys.BeginSegment(45.0, 45.001);
  std::vector<double> ydot(sys.StateSize());
  BOOST_REQUIRE(sys.Rhs(t, y.data(), ydot.data()));

  auto X = [&](int i) { return Eigen::Map<const Eigen::VectorXd>(y.data() + 4 * i, 4); };
  // leader
  const Eigen::VectorXd l = p.leader.A * X(0) + p.leader.B * p.leader_u;
  for (int k = 0; k < 4; ++k) BOOST_TEST(std::abs(ydot[k] - l(k)) < 1e-14);
  // followers: u_i = K_i eta_i with eta_i = sum_j a_ij ((x_i - d_i) - (x_j - d_j)), a_i0 = g_i
  FaultModel f = p.faults;
  f.BeginSegment(45.0, 45.001);
  for (int i = 1; i <= 5; ++i) {
    const Agent& a = p.followers[i - 1];
    Eigen::VectorXd eta = p.graph.g(i) * (X(i) - a.offset - X(0));
    for (int j = 1; j <= 5; ++j)
      if (p.graph.a(i, j) > 0) eta += p.graph.a(i, j) * ((X(i) - a.offset) - (X(j) - p.followers[j - 1].offset));
    Eigen::VectorXd fi = Eigen::VectorXd::Zero(4);
    f.AddTo(i, t, fi.data());
    const Eigen::VectorXd ref = a.A * X(i) + a.B * p.gains.robots.at(i).K * eta + fi;
    for (int k = 0; k < 4; ++k)
      BOOST_TEST(std::abs(ydot[4 * i + k] - ref(k)) < 1e-12, "robot " << i << " component " << k);
  }
  // faults are in: robot 1's v_x fault is a = 2 at t = 45
  Eigen::VectorXd f1 = Eigen::VectorXd::Zero(4);
  f.AddTo(1, t, f1.data());
  BOOST_TEST(f1(2) == 2.0);
  BOOST_TEST(f1(3) == -2.0);

  // quadratures: (v_xi - v_x0)^2, |.|, position error, ||u||^2
  std::vector<double> q(sys.QuadratureSize());
  BOOST_REQUIRE(sys.QuadratureRhs(t, y.data(), q.data()));
  for (int i = 1; i <= 5; ++i) {
    const double ev = X(i)(2) - X(0)(2);
    const double ep = X(i)(0) - X(0)(0) - p.followers[i - 1].offset(0);
    BOOST_TEST(std::abs(q[5 * (i - 1) + kIseV] - ev * ev) < 1e-15);
    BOOST_TEST(std::abs(q[5 * (i - 1) + kIaeV] - std::abs(ev)) < 1e-15);
    BOOST_TEST(std::abs(q[5 * (i - 1) + kIseP] - ep * ep) < 1e-15);
  }
}

BOOST_AUTO_TEST_CASE(rhs_allocates_nothing_for_every_law) {
  for (const std::string law_name : {"proposed", "lv", "hu", "none"}) {
    // sum_form is the proposed law's option (another law's --set of it is refused as unused).
    const std::vector<std::string> sums =
        law_name == "proposed" ? std::vector<std::string>{"eta", "printed"} : std::vector<std::string>{""};
    for (const std::string& sum : sums) {
      std::vector<std::string> sets = {"law.name=" + law_name};
      if (!sum.empty()) sets.push_back("law.sum_form=" + sum);
      const Scenario s = LoadScenario(kScenario, sets);
      const Platoon p = BuildPlatoon(s);
      auto law = MakeLaw(s.law, 4, 2);
      PlatoonSystem sys(p, *law);
      std::vector<double> y = PerturbedState(sys);
      std::vector<double> ydot(sys.StateSize()), q(sys.QuadratureSize());
      sys.BeginSegment(40.0, 40.001);
      const long before = g_allocations.load();
      for (int k = 0; k < 100; ++k) {
        y[2] += 1e-6;  // defeat the control cache: every call evaluates the law
        sys.Rhs(40.0005, y.data(), ydot.data());
        sys.QuadratureRhs(40.0005, y.data(), q.data());
        sys.OnStep(40.0005, y.data());
      }
      BOOST_TEST(g_allocations.load() - before == 0, "law " << law_name << " sum_form " << sum);
    }
  }
}

BOOST_AUTO_TEST_CASE(non_finite_state_is_reported) {
  const Scenario s = LoadScenario(kScenario);
  const Platoon p = BuildPlatoon(s);
  auto law = MakeLaw(s.law, 4, 2);
  PlatoonSystem sys(p, *law);
  std::vector<double> y = sys.InitialState();
  y[6] = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> ydot(sys.StateSize());
  sys.BeginSegment(0.0, 1.0);
  BOOST_TEST(!sys.Rhs(0.5, y.data(), ydot.data()));
}

// The integrators skip their own scan of f and the quadratures when ChecksFinite() says the
// system checks every value it writes (dopri5.cpp): so whenever Rhs or QuadratureRhs writes a value
// that is not finite, it must return false. Every entry of y in turn is made NaN, infinite or so
// large that a square or a product overflows.
BOOST_AUTO_TEST_CASE(every_value_that_is_not_finite_is_reported_by_the_system) {
  for (const std::string law_name : {"proposed", "lv", "hu", "none"}) {
    const Scenario s = LoadScenario(kScenario, {"law.name=" + law_name});
    const Platoon p = BuildPlatoon(s);
    auto law = MakeLaw(s.law, 4, 2);
    PlatoonSystem sys(p, *law);
    BOOST_REQUIRE(sys.ChecksFinite());
    const std::vector<double> y0 = PerturbedState(sys);
    std::vector<double> ydot(sys.StateSize()), q(sys.QuadratureSize());
    sys.BeginSegment(40.0, 40.001);
    auto all_finite = [](const std::vector<double>& v) {
      for (double x : v)
        if (!std::isfinite(x)) return false;
      return true;
    };
    int caught = 0;
    for (std::size_t k = 0; k < y0.size(); ++k) {
      for (double bad : {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::infinity(), 1e200}) {
        std::vector<double> y = y0;
        y[k] = bad;
        std::fill(ydot.begin(), ydot.end(), 0.0);
        std::fill(q.begin(), q.end(), 0.0);
        const bool rhs = sys.Rhs(40.0005, y.data(), ydot.data());
        BOOST_TEST((!rhs || all_finite(ydot)), law_name << ": Rhs true with a value not finite, y[" << k << "] = " << bad);
        if (!rhs) {
          ++caught;
          continue;
        }
        const bool quad = sys.QuadratureRhs(40.0005, y.data(), q.data());
        BOOST_TEST((!quad || all_finite(q)), law_name << ": QuadratureRhs true with a value not finite, y[" << k
                                                      << "] = " << bad);
        caught += !quad;
      }
    }
    BOOST_TEST(caught > 0);  // the cases do reach both checks
  }
}

BOOST_AUTO_TEST_CASE(initial_state_is_the_formation_at_rest) {
  const Scenario s = LoadScenario(kScenario);
  const Platoon p = BuildPlatoon(s);
  auto law = MakeLaw(s.law, 4, 2);
  PlatoonSystem sys(p, *law);
  const auto y = sys.InitialState();
  for (int i = 1; i <= 5; ++i) {
    BOOST_TEST(y[4 * i] == -20.0 * i);
    BOOST_TEST(y[4 * i + 2] == 0.0);
    BOOST_TEST(y[sys.AdaptiveOffset(i)] == 2.0);      // c_i(0)
    BOOST_TEST(y[sys.AdaptiveOffset(i) + 1] == 1.0);  // beta_i(0)
  }
}

BOOST_AUTO_TEST_CASE(an_inconsistent_platoon_is_refused_by_name) {
  const Scenario s = LoadScenario(kScenario);
  auto law = MakeLaw(s.law, 4, 2);
  auto message = [&](const Platoon& p) -> std::string {
    try {
      PlatoonSystem sys(p, *law);
    } catch (const InputError& e) {
      BOOST_TEST(ExitCode(e) == 2);
      return e.what();
    }
    return "accepted";
  };
  Platoon p = BuildPlatoon(s);
  p.followers[1].B = Eigen::MatrixXd::Zero(4, 1);
  BOOST_TEST(message(p) == "PlatoonSystem: robot 2: B is 4 x 1, expected 4 x 2");
  p = BuildPlatoon(s);
  p.followers[4].offset = Eigen::VectorXd::Zero(2);
  BOOST_TEST(message(p) == "PlatoonSystem: robot 5: offset is 2 x 1, expected 4 x 1");
  p = BuildPlatoon(s);
  p.leader_u = Eigen::VectorXd::Zero(3);
  BOOST_TEST(message(p) == "PlatoonSystem: leader: leader_u is 3 x 1, expected 2 x 1");
  p = BuildPlatoon(s);
  p.graph = Graph(4);
  BOOST_TEST(message(p) == "PlatoonSystem: graph: has 4 followers, the platoon 5");
  p = BuildPlatoon(s);
  p.gains.robots.erase(3);
  BOOST_TEST(message(p) == "PlatoonSystem: gains: has no gains for robot 3");
  p = BuildPlatoon(s);
  p.participation.assign(2, Participation::kActive);
  BOOST_TEST(message(p).find("participation") != std::string::npos);
  BOOST_TEST(message(BuildPlatoon(s)) == "accepted");
}
