// The paper's Section II.C classification of each robot's fault: from the windows as written and
// from the steady-state criterion on the run.
#define BOOST_TEST_MODULE fault_class
#include <boost/test/unit_test.hpp>

#include <string>
#include <vector>

#include "lib/scenario/scenario.h"
#include "lib/network/simulation.h"

using namespace concord;

namespace {

const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";

}  // namespace

BOOST_AUTO_TEST_CASE(windows_never_closing_are_permanent) {
  const SimulationResult r = Simulate(LoadScenario(
      kPaper, {"horizon=40", "faults.signals=[{robot: 2, component: vx, window: [30, .inf], constant: 0.05},"
               " {robot: 1, component: vx, window: [30, 35], constant: 2}]"}));
  BOOST_TEST_REQUIRE(r.ok());
  BOOST_TEST(r.robots[0].fault.windows == "intermittent");
  BOOST_TEST(r.robots[1].fault.windows == "permanent");
  BOOST_TEST(r.robots[2].fault.windows == "none");
}

BOOST_AUTO_TEST_CASE(steady_state_criterion_low_and_high_severity) {
  // Isolation off: the first convergence comes from the output grid; the threshold is the
  // isolation default (1.5 m/s on |v_xi|).
  const SimulationResult low = Simulate(LoadScenario(kPaper, {"horizon=60", "faults.noise_sigma=0"}));
  BOOST_TEST_REQUIRE(low.ok());
  const FaultClass& l2 = low.robots[1].fault;
  BOOST_TEST_REQUIRE(l2.from.has_value());
  BOOST_TEST(*l2.from > 10.0);
  BOOST_TEST(*l2.from < 13.0);
  BOOST_TEST(l2.steady_state == "intermittent");  // off the leader, below the threshold
  BOOST_TEST(l2.peak_signal < 1.5);
  BOOST_TEST(l2.peak_error > 0.01);

  const SimulationResult high =
      Simulate(LoadScenario(kPaper, {"horizon=60", "faults.noise_sigma=0", "faults.robot_scale.2=10"}));
  BOOST_TEST_REQUIRE(high.ok());
  BOOST_TEST(high.robots[1].fault.steady_state == "permanent");
  BOOST_TEST(high.robots[1].fault.peak_signal >= 1.5);
  BOOST_TEST(high.robots[1].fault.windows == "intermittent");  // as written, the window closes

  // A threshold above every peak: intermittent again.
  const SimulationResult lenient = Simulate(LoadScenario(
      kPaper, {"horizon=60", "faults.noise_sigma=0", "faults.robot_scale.2=10", "isolation.threshold=5"}));
  BOOST_TEST(lenient.robots[1].fault.steady_state == "intermittent");
}

BOOST_AUTO_TEST_CASE(no_convergence_is_undetermined) {
  const SimulationResult r = Simulate(LoadScenario(kPaper, {"horizon=5", "faults.noise_sigma=0"}));
  BOOST_TEST_REQUIRE(r.ok());
  for (const auto& m : r.robots) {
    BOOST_TEST(m.fault.steady_state == "undetermined");
    BOOST_TEST(!m.fault.from.has_value());
  }
}
