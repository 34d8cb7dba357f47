// The closed loop with withdrawn robots and root monitors: what a stopped and a coasting robot
// contribute, the Jacobian against finite differences, and the hot loop still allocation-free.
#define BOOST_TEST_MODULE network_withdrawn
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "lib/network/network.h"
#include "lib/scenario/scenario.h"

#include "tests/common/count_allocations.h"  // to check the hot loop allocates nothing

using namespace concord;

namespace {

const std::string kScenario = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";

// Robot 2 stopped, robot 4 coasting; everyone else active.
Platoon Withdrawn(const Scenario& s) {
  Platoon p = BuildPlatoon(s);
  p.participation.assign(p.followers.size(), Participation::kActive);
  p.participation[1] = Participation::kStopped;
  p.participation[3] = Participation::kCoasting;
  return p;
}

std::vector<double> State(const PlatoonSystem& sys) {
  std::vector<double> y = sys.InitialState();
  for (std::size_t k = 0; k < y.size(); ++k) y[k] += 0.3 * std::sin(1.3 * k + 0.2);
  return y;
}

}  // namespace

BOOST_AUTO_TEST_CASE(stopped_and_coasting_robots) {
  const Scenario s = LoadScenario(kScenario, {"faults.noise_sigma=0"});
  const Platoon p = Withdrawn(s);
  auto law = MakeLaw(s.law, 4, 2);
  PlatoonSystem sys(p, *law);
  const std::vector<double> y = State(sys);
  std::vector<double> f(sys.StateSize());
  sys.BeginSegment(45.0, 45.001);  // faults of robots 1, 2 and 4 active
  BOOST_REQUIRE(sys.Rhs(45.0005, y.data(), f.data()));
  for (int k = 0; k < 4; ++k) BOOST_TEST(f[4 * 2 + k] == 0.0);  // robot 2 frozen
  const double* u = sys.Controls(45.0005, y.data());
  BOOST_TEST(u[2] == 0.0);
  BOOST_TEST(u[3] == 0.0);
  BOOST_TEST(u[6] == 0.0);  // robot 4: no control
  // Robot 4 drifts: v' = -v / m + f_x4 (1.5).
  const double m4 = 0.5;
  BOOST_TEST(std::abs(f[4 * 4 + 2] - (-y[4 * 4 + 2] / m4 + 1.5)) < 1e-12);
  BOOST_TEST(std::abs(f[4 * 4 + 0] - y[4 * 4 + 2]) < 1e-15);
  // Adaptive states of withdrawn robots are frozen.
  for (int k = 0; k < 2; ++k) {
    BOOST_TEST(f[sys.AdaptiveOffset(2) + k] == 0.0);
    BOOST_TEST(f[sys.AdaptiveOffset(4) + k] == 0.0);
  }
}

BOOST_AUTO_TEST_CASE(monitors_give_band_and_threshold_roots) {
  const Scenario s = LoadScenario(kScenario);
  const Platoon p = BuildPlatoon(s);
  auto law = MakeLaw(s.law, 4, 2);
  PlatoonSystem sys(p, *law);
  sys.SetMonitors({{RootMonitor::Kind::kBand, 1, 0.01},
                   {RootMonitor::Kind::kVxAbove, 2, 1.5},
                   {RootMonitor::Kind::kUAbove, 3, 50.0}});
  BOOST_TEST(sys.RootCount() == 3);
  BOOST_TEST(sys.RootDirection(0) == 0);
  BOOST_TEST(sys.RootDirection(1) == 1);
  BOOST_TEST(sys.RootDirection(2) == 1);
  const std::vector<double> y = State(sys);
  std::vector<double> g(3);
  BOOST_REQUIRE(sys.Roots(10.0, y.data(), g.data()));
  BOOST_TEST(std::abs(g[0] - (0.01 - std::abs(y[4 + 2] - y[2]))) < 1e-15);
  BOOST_TEST(std::abs(g[1] - (std::abs(y[8 + 2]) - 1.5)) < 1e-15);
  const double* u = sys.Controls(10.0, y.data());
  BOOST_TEST(std::abs(g[2] - (std::hypot(u[4], u[5]) - 50.0)) < 1e-12);
}

BOOST_AUTO_TEST_CASE(jacobian_with_withdrawn_robots_matches_differences) {
  const Scenario s = LoadScenario(kScenario);
  const Platoon p = Withdrawn(s);
  auto law = MakeLaw(s.law, 4, 2);
  PlatoonSystem sys(p, *law);
  BOOST_REQUIRE(sys.HasJacobian());
  const int n = sys.StateSize();
  std::vector<int> colptr, rowind;
  sys.JacobianPattern(colptr, rowind);
  std::vector<double> y = State(sys), values(rowind.size()), f0(n), f1(n);
  sys.BeginSegment(45.0, 45.001);
  const double t = 45.0005;
  BOOST_REQUIRE(sys.Jacobian(t, y.data(), values.data()));
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  for (int c = 0; c < n; ++c)
    for (int k = colptr[c]; k < colptr[c + 1]; ++k) J(rowind[k], c) = values[k];
  double worst = 0.0;
  for (int c = 0; c < n; ++c) {
    const double h = 1e-6 * std::max(1.0, std::abs(y[c]));
    std::vector<double> yp = y, ym = y;
    yp[c] += h;
    ym[c] -= h;
    sys.Rhs(t, yp.data(), f1.data());
    sys.Rhs(t, ym.data(), f0.data());
    for (int r = 0; r < n; ++r) {
      const double fd = (f1[r] - f0[r]) / (2 * h);
      worst = std::max(worst, std::abs(fd - J(r, c)) / std::max(1.0, std::abs(fd)));
    }
  }
  BOOST_TEST(worst < 1e-5);
}

BOOST_AUTO_TEST_CASE(hot_loop_allocates_nothing) {
  const Scenario s = LoadScenario(kScenario);
  const Platoon p = Withdrawn(s);
  auto law = MakeLaw(s.law, 4, 2);
  PlatoonSystem sys(p, *law);
  sys.SetMonitors({{RootMonitor::Kind::kBand, 1, 0.01}, {RootMonitor::Kind::kUAbove, 3, 50.0}});
  std::vector<double> y = State(sys), f(sys.StateSize()), q(sys.QuadratureSize()), g(2);
  std::vector<int> colptr, rowind;
  sys.JacobianPattern(colptr, rowind);
  std::vector<double> values(rowind.size());
  sys.BeginSegment(40.0, 40.001);
  const long before = g_allocations.load();
  for (int k = 0; k < 100; ++k) {
    y[2] += 1e-6;
    sys.Rhs(40.0005, y.data(), f.data());
    sys.QuadratureRhs(40.0005, y.data(), q.data());
    sys.Roots(40.0005, y.data(), g.data());
    sys.Jacobian(40.0005, y.data(), values.data());
    sys.OnStep(40.0005, y.data());
  }
  BOOST_TEST(g_allocations.load() - before == 0);
}
