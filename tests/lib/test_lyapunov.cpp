#define BOOST_TEST_MODULE lyapunov
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "lib/theorem1/eq09_lyapunov.h"
#include "lib/theorem1/eq14_step_norm.h"
#include "lib/theorem1/eq20_bound.h"

using namespace concord;

BOOST_AUTO_TEST_CASE(vdot_matches_a_finite_difference_of_v) {
  // Fine output grid, tight tolerance: a central difference of V agrees with the exact V-dot away
  // from the fault discontinuities (30, 40, 50, 80 s; noise windows excluded by turning noise off).
  const Scenario s = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml",
                                  {"horizon=60", "output.dt=0.001", "faults.noise_sigma=0", "integrator.rtol=1e-11",
                                   "integrator.atol=1e-13", "lyapunov.gamma1=1.5", "lyapunov.gamma2=0.5"});
  const SimulationResult r = Simulate(s);
  BOOST_REQUIRE(r.ok());
  const LyapunovSeries L = LyapunovAlong(s, r);
  BOOST_REQUIRE(L.t.size() == r.trajectory.size());
  double worst = 0.0, scale = 0.0, where = 0.0, worst_off = 0.0;
  int checked = 0;
  for (std::size_t k = 2; k + 2 < L.t.size(); ++k) {
    const double t = L.t[k];
    bool near = false;
    for (double d : {30.0, 40.0, 50.0}) near |= std::abs(t - d) < 0.01;
    if (near || t < 0.05) continue;
    // fourth-order central difference: its truncation error (h^4 V^(5) / 30) stays far below the bound
    const double h = L.t[k + 1] - L.t[k];
    const double fd = (L.V[k - 2] - 8 * L.V[k - 1] + 8 * L.V[k + 1] - L.V[k + 2]) / (12 * h);
    if (std::abs(fd - L.Vdot[k]) > worst) {
      worst = std::abs(fd - L.Vdot[k]);
      where = t;
    }
    scale = std::max(scale, std::abs(L.Vdot[k]));
    // the same comparison against a V-dot 1% off (a wrong factor in one term would be larger)
    worst_off = std::max(worst_off, std::abs(fd - 1.01 * L.Vdot[k]));
    ++checked;
  }
  BOOST_TEST(checked > 50000);
  BOOST_TEST(worst < 1e-4 * scale, "worst |fd - Vdot| " << worst << " at t = " << where << " of max |Vdot| " << scale);
  // and the check can fail: the same difference, against a V-dot off by 1%, is outside the bound
  BOOST_TEST(worst_off > 1e-4 * scale, "a V-dot 1% off: worst " << worst_off << " of max |Vdot| " << scale);
}

BOOST_AUTO_TEST_CASE(v_at_the_start) {
  // Followers start in formation at rest with the leader at rest: xi = 0, so V(0) is the adaptive
  // terms alone: N ((c0 - gamma1)^2 + (beta0 - gamma2)^2) = 5 ((2 - 1.5)^2 + (1 - 0.5)^2) = 2.5.
  const Scenario s = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml",
                                  {"horizon=1", "lyapunov.gamma1=1.5", "lyapunov.gamma2=0.5"});
  const LyapunovSeries L = LyapunovAlong(s, Simulate(s));
  BOOST_TEST(std::abs(L.V[0] - 2.5) < 1e-14);
  // lv has c only: 5 (1 - 1.5)^2
  const Scenario lv = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml",
                                   {"horizon=1", "law.name=lv", "lyapunov.gamma1=1.5"});
  BOOST_TEST(std::abs(LyapunovAlong(lv, Simulate(lv)).V[0] - 1.25) < 1e-14);
}

BOOST_AUTO_TEST_CASE(v_and_the_bound_stop_where_the_network_changes) {
  // Robot 2 withdraws at ~31.14 s: after it the graph and the robots of (9) differ, so the series
  // end strictly before; before it V-dot still matches a difference of V.
  const Scenario s = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml",
                                  {"horizon=40", "faults.noise_sigma=0", "isolation.enabled=true",
                                   "faults.robot_scale.2=10", "output.dt=0.001"});
  const SimulationResult r = Simulate(s);
  BOOST_REQUIRE(r.ok());
  BOOST_REQUIRE(!r.events.isolations.empty());
  const double t_iso = r.events.isolations.front().t;
  BOOST_TEST(FixedNetworkUntil(r) == t_iso);
  const LyapunovSeries L = LyapunovAlong(s, r);
  const BoundSeries B = BoundAlong(s, r, 1.0);
  BOOST_REQUIRE(!L.t.empty());
  BOOST_TEST(L.t.back() < t_iso);
  BOOST_TEST(L.t.back() > t_iso - 0.0011);
  BOOST_TEST(B.t.size() == L.t.size());
  // the last samples before the withdrawal (and after the fault window opened at 30 s)
  const std::size_t k = L.t.size() - 10;
  const double h = L.t[k + 1] - L.t[k];
  const double fd = (L.V[k - 2] - 8 * L.V[k - 1] + 8 * L.V[k + 1] - L.V[k + 2]) / (12 * h);
  BOOST_TEST(std::abs(fd - L.Vdot[k]) < 1e-4 * std::max(1.0, std::abs(L.Vdot[k])), fd << " vs " << L.Vdot[k]);
  // without a change the series cover the whole run
  const Scenario plain = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml",
                                      {"horizon=5", "faults.noise_sigma=0"});
  const SimulationResult rp = Simulate(plain);
  BOOST_TEST(std::isinf(FixedNetworkUntil(rp)));
  BOOST_TEST(LyapunovAlong(plain, rp).t.size() == rp.trajectory.size());
}

BOOST_AUTO_TEST_CASE(step14_norm_by_hand) {
  // A chain of two: H = L + G = [[1, 0], [-1, 1]], H^2 = [[1, 0], [-2, 1]]. With c + w = (2, 3) and
  // c - gamma1 = (0.5, -1): M = diag(2, 3) H + diag(0.5, -1) H^2 = [[2.5, 0], [-1, 2]], and
  // M^T M = [[7.25, -2], [-2, 4]] has trace 11.25 and determinant 25.
  Eigen::MatrixXd H(2, 2);
  H << 1, 0, -1, 1;
  const double norm = Step14Norm(Eigen::Vector2d(2, 3), Eigen::Vector2d(0.5, -1), H);
  BOOST_TEST(std::abs(norm - std::sqrt((11.25 + std::sqrt(11.25 * 11.25 - 100.0)) / 2)) < 1e-14);
  // (14) asks for the open interval (0, 1)
  BOOST_TEST(!Step14Inside(0.0));
  BOOST_TEST(Step14Inside(0.5));
  BOOST_TEST(!Step14Inside(1.0));
  BOOST_TEST(!Step14Inside(norm));
}
