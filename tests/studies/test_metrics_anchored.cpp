// The per-robot metrics users read (control_energy, peak_u, iae_position, and beside them ise, iae,
// ise_position) against computations made outside concord: a linear closed loop with a closed
// form (tests/common/linear_robot1.h), and the trapezoid rule on a fine trajectory of the adaptive
// law. Each tolerance says where it comes from.
#define BOOST_TEST_MODULE metrics_anchored
#include <boost/test/unit_test.hpp>

#include <cmath>

#include <nlohmann/json.hpp>

#include "lib/network/simulation.h"
#include "lib/scenario/scenario.h"
#include "../common/concord_cli.h"
#include "../common/linear_robot1.h"

using namespace concord;
using concord_test::kPaper;

namespace {

// Robot 1's fault at low severity: (0, 0, 2, -2) on [30, 50), no noise, over 0..60 s.
concord_test::Robot1Integrals Robot1() {
  return concord_test::LinearRobot1(
      {{0, 30, Eigen::Vector4d::Zero()}, {30, 50, Eigen::Vector4d(0, 0, 2, -2)}, {50, 60, Eigen::Vector4d::Zero()}});
}

bool Close(double got, double want, double rel) { return std::abs(got - want) <= rel * std::abs(want); }

}  // namespace

BOOST_AUTO_TEST_CASE(linear_robot_metrics_match_the_closed_form) {
  const Scenario s = LoadScenario(kPaper, {"horizon=60", "law.name=none", "integrator.rtol=1e-10", "integrator.atol=1e-12"});
  const SimulationResult r = Simulate(s);
  BOOST_REQUIRE(r.ok());
  const RobotMetrics& m = r.robots.at(0);
  BOOST_REQUIRE(m.id == 1);
  const auto x = Robot1();
  // quadratures integrated with the state at rtol 1e-10: 1e-7 relative
  BOOST_TEST(Close(m.ise, x.ise_v, 1e-7), m.ise << " vs " << x.ise_v);
  BOOST_TEST(Close(m.iae, x.iae_v, 1e-7), m.iae << " vs " << x.iae_v);
  BOOST_TEST(Close(m.ise_p, x.ise_p, 1e-7), m.ise_p << " vs " << x.ise_p);
  BOOST_TEST(Close(m.iae_p, x.iae_p, 1e-7), m.iae_p << " vs " << x.iae_p);
  BOOST_TEST(Close(m.energy, x.energy, 1e-7), m.energy << " vs " << x.energy);
  // peak_u is the largest |u_1| at accepted steps and output times (README), the reference the
  // largest on a 1e-4 s grid: neither exceeds the true supremum (to rounding); both may miss a
  // smooth maximum by O(h^2 |u''|)
  BOOST_TEST(m.peak_u <= x.peak_u * (1 + 1e-7), m.peak_u << " vs " << x.peak_u);
  BOOST_TEST(Close(m.peak_u, x.peak_u, 1e-3), m.peak_u << " vs " << x.peak_u);
}

BOOST_AUTO_TEST_CASE(metrics_json_names_the_numbers_it_prints) {
  // simulate writes those numbers under the README's names (a swapped key would pass the library test)
  const auto dir = concord_test::Scratch("metrics_anchored", "none");
  const auto run = concord_test::Concord("metrics_anchored", "simulate " + kPaper + " --out " + dir.string() +
                                                                " --no-plots --set horizon=60 --set law.name=none"
                                                                " --set integrator.rtol=1e-10 --set integrator.atol=1e-12");
  BOOST_REQUIRE_MESSAGE(run.code == 0, run.err);
  BOOST_TEST(run.err.empty(), "a short run prints nothing on stderr (README): " << run.err);
  const auto j = nlohmann::json::parse(concord_test::Slurp(dir / "metrics.json"));
  const auto& r1 = j.at("robots").at(0);
  BOOST_REQUIRE(r1.at("id") == 1);
  const auto x = Robot1();
  for (const auto& [key, want, rel] : {std::tuple{"ise", x.ise_v, 1e-7}, {"iae", x.iae_v, 1e-7},
                                       {"ise_position", x.ise_p, 1e-7}, {"iae_position", x.iae_p, 1e-7},
                                       {"control_energy", x.energy, 1e-7}, {"peak_u", x.peak_u, 1e-3}})
    BOOST_TEST(Close(r1.at(key).get<double>(), want, rel), key << ": " << r1.at(key) << " vs " << want);
}

BOOST_AUTO_TEST_CASE(adaptive_law_metrics_match_the_trapezoid_rule) {
  // The proposed law is not linear: its energy and IAE of position by the trapezoid rule on the
  // output grid every 1 ms (the integrands are continuous, |.| has kinks: error O(dt^2) = 1e-6 of
  // scale, so 1e-5 relative), peak_u against the largest |u_i| on that grid (1e-3, as above).
  const Scenario s = LoadScenario(kPaper, {"horizon=60", "output.dt=0.001", "faults.noise_sigma=0",
                                           "integrator.rtol=1e-10", "integrator.atol=1e-12"});
  const SimulationResult r = Simulate(s);
  BOOST_REQUIRE(r.ok());
  const Trajectory& T = r.trajectory;
  const int n = r.n, m = r.m, N = r.followers;
  BOOST_REQUIRE(n == 4 && m == 2 && N == 5);
  for (int i = 1; i <= N; ++i) {
    double energy = 0, iae_p = 0, peak = 0;
    auto u2 = [&](std::size_t k) { return std::pow(T.U(k, m * (i - 1)), 2) + std::pow(T.U(k, m * (i - 1) + 1), 2); };
    auto ep = [&](std::size_t k) { return std::abs(T.Y(k, n * i) - T.Y(k, 0) + 20.0 * i); };  // d_xi = -20 i
    for (std::size_t k = 0; k < T.t.size(); ++k) {
      peak = std::max(peak, std::sqrt(u2(k)));
      if (k == 0) continue;
      const double dt = T.t[k] - T.t[k - 1];
      energy += 0.5 * dt * (u2(k - 1) + u2(k));
      iae_p += 0.5 * dt * (ep(k - 1) + ep(k));
    }
    const RobotMetrics& rm = r.robots.at(i - 1);
    BOOST_TEST(Close(rm.energy, energy, 1e-5), "robot " << i << " energy " << rm.energy << " vs " << energy);
    BOOST_TEST(Close(rm.iae_p, iae_p, 1e-5), "robot " << i << " iae_position " << rm.iae_p << " vs " << iae_p);
    // README: the maximum over accepted steps and output times, so never below the grid's
    BOOST_TEST(rm.peak_u >= peak * (1 - 1e-14), "robot " << i << " peak_u " << rm.peak_u << " vs " << peak);
    BOOST_TEST(rm.peak_u <= peak * (1 + 1e-3), "robot " << i << " peak_u " << rm.peak_u << " vs " << peak);
  }
}
