#define BOOST_TEST_MODULE nonnegative_metrics
#include <boost/test/unit_test.hpp>
#include <boost/test/data/test_case.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "lib/network/simulation.h"
#include "lib/scenario/scenario.h"

// Every metric of a run that is >= 0 by definition (the integrals, peak ||u||) is reported >= 0,
// whatever the integrator and its tolerance (issue 11). Each case below printed a negative value
// before the driver held its quadratures non-decreasing (scripts/hunt_negative.py found them):
// the first three an ISE of about -1e-28 (Hu's law keeps the error at round-off, where dopri5's
// negative weight and CVODES' corrections move the integral below 0), the last a failed rk4 run
// whose last grid value of every integral came from a cubic through the blow-up (-1.7e74).

using namespace concord;
namespace bdata = boost::unit_test::data;

namespace {

const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";

const std::vector<std::vector<std::string>> kCases = {
    {"law.name=hu", "integrator.name=dopri5", "integrator.rtol=1e-6", "integrator.atol=1e-8"},
    {"law.name=hu", "integrator.name=cvode-bdf", "integrator.rtol=1e-6", "integrator.atol=1e-8"},
    {"law.name=hu", "integrator.name=cvode-bdf", "integrator.rtol=1e-4", "integrator.atol=1e-6",
     "integrator.quadrature_error_control=false"},
    {"law.name=proposed", "integrator.name=rk4", "integrator.step=0.05", "isolation.enabled=true",
     "faults.signals=[{robot: 1, component: vx, window: [1, 2], constant: 50}]"},
};

}  // namespace

BOOST_DATA_TEST_CASE(every_nonnegative_metric_is_reported_nonnegative, bdata::xrange(kCases.size()), k) {
  std::vector<std::string> sets = kCases[k];
  sets.push_back("horizon=20");
  const SimulationResult r = Simulate(LoadScenario(kPaper, sets));
  BOOST_TEST_MESSAGE("case " << k << ": " << ToString(r.integration.status) << " " << r.integration.message);
  BOOST_TEST_REQUIRE(r.robots.size() == 5u);
  for (const RobotMetrics& m : r.robots) {
    for (const double v : {m.ise, m.iae, m.ise_p, m.iae_p, m.energy, m.peak_u, m.ise_horizon, m.iae_horizon}) {
      BOOST_TEST(!std::signbit(v), "robot " << m.id << ": " << v);
    }
  }
}

// A held value is no further from the truth than the tolerance the run was asked for: the
// integrals of the first case against cvode-bdf at rtol 1e-10.
BOOST_AUTO_TEST_CASE(held_values_stay_within_the_tolerance) {
  const std::vector<std::string> hu = {"horizon=20", "law.name=hu"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), hu.begin(), hu.end());
    return Simulate(LoadScenario(kPaper, more));
  };
  const SimulationResult r = with({"integrator.name=dopri5", "integrator.rtol=1e-6", "integrator.atol=1e-8"});
  const SimulationResult ref = with({"integrator.name=cvode-bdf", "integrator.rtol=1e-10", "integrator.atol=1e-12"});
  BOOST_TEST_REQUIRE(r.ok(), r.integration.message);
  BOOST_TEST_REQUIRE(ref.ok(), ref.integration.message);
  for (std::size_t i = 0; i < r.robots.size(); ++i) {
    const RobotMetrics &a = r.robots[i], &b = ref.robots[i];
    BOOST_TEST(std::abs(a.ise - b.ise) <= 1e-8, "robot " << a.id << ": " << a.ise << " against " << b.ise);
    BOOST_TEST(std::abs(a.ise_p - b.ise_p) <= 1e-6 * std::max(1.0, b.ise_p), "robot " << a.id);
    BOOST_TEST(std::abs(a.energy - b.energy) <= 1e-5 * std::max(1.0, b.energy), "robot " << a.id);
  }
}
