// A fault that starts after the run's end decides no fault class: the steady state is
// "undetermined" with its reason, never "none" for a fault the run never saw.
#define BOOST_TEST_MODULE fault_after_horizon
#include <boost/test/unit_test.hpp>

#include "lib/network/simulation.h"
#include "lib/scenario/scenario.h"

using namespace concord;

namespace {
const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";
}

BOOST_AUTO_TEST_CASE(a_horizon_that_ends_before_the_fault_leaves_its_class_undetermined) {
  // The paper's faults: robots 1 and 2 from 30 s, robot 4 from 40 s; robots 3 and 5 have none.
  const SimulationResult r = Simulate(LoadScenario(kPaper, {"horizon=25", "faults.noise_sigma=0"}));
  BOOST_TEST_REQUIRE(r.ok());
  for (int i : {1, 2, 4}) {
    const FaultClass& fc = r.robots[i - 1].fault;
    BOOST_TEST(fc.steady_state == "undetermined", "robot " << i);
    const std::string start = i == 4 ? "40" : "30";
    BOOST_TEST(fc.reason == "the robot's first fault starts at t = " + start + " s, not before the run ends (t = 25 s)",
               fc.reason);
  }
  for (int i : {3, 5}) BOOST_TEST(r.robots[i - 1].fault.reason.empty(), "robot " << i);
  // Once the run sees the fault, the class is decided from the run and carries no reason.
  const SimulationResult seen = Simulate(LoadScenario(kPaper, {"horizon=60", "faults.noise_sigma=0"}));
  BOOST_TEST_REQUIRE(seen.ok());
  BOOST_TEST(seen.robots[0].fault.reason.empty());
  BOOST_TEST(seen.robots[0].fault.steady_state != "undetermined");
}
