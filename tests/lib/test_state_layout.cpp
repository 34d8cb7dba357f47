#define BOOST_TEST_MODULE state_layout
#include <boost/test/unit_test.hpp>

#include "lib/network/network.h"
#include "lib/network/simulation.h"
#include "lib/network/state_layout.h"
#include "lib/scenario/scenario.h"

using namespace concord;

BOOST_AUTO_TEST_CASE(offsets_by_hand) {
  // n = 4, N = 3, na = 2: y = [x_0 (0..3), x_1 (4..7), x_2, x_3 (12..15), z_1 (16, 17), z_2, z_3 (20, 21)]
  const StateLayout L(4, 3, 2);
  BOOST_TEST(L.size() == 22);
  BOOST_TEST(L.Leader(2) == 2);
  BOOST_TEST(L.RobotOffset(0) == 0);
  BOOST_TEST(L.Robot(1, 0) == 4);
  BOOST_TEST(L.Robot(3, 3) == 15);
  BOOST_TEST(L.AdaptiveOffset(1) == 16);
  BOOST_TEST(L.Adaptive(1, 1) == 17);
  BOOST_TEST(L.Adaptive(3, 0) == 20);
  BOOST_TEST(L.Adaptive(3, 1) == 21);
  // a law without adaptive states: the state ends with x_N
  BOOST_TEST(StateLayout(4, 3, 0).size() == 16);
}

BOOST_AUTO_TEST_CASE(the_network_and_a_run_agree_with_it) {
  const Scenario s = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml", {"horizon=0.1"});
  const Platoon p = BuildPlatoon(s);
  auto law = MakeLaw(s.law, 4, 2);
  PlatoonSystem sys(p, *law);
  const StateLayout L = sys.layout();
  BOOST_TEST(L.size() == sys.StateSize());
  BOOST_TEST(L.followers() == 5);
  BOOST_TEST(L.adaptive_per_robot() == 2);
  for (int i = 1; i <= 5; ++i) {
    BOOST_TEST(L.RobotOffset(i) == sys.RobotOffset(i));
    BOOST_TEST(L.AdaptiveOffset(i) == sys.AdaptiveOffset(i));
  }
  // the run's trajectory has that layout: c_i(0) = 2 and beta_i(0) = 1 sit where it says
  const SimulationResult r = Simulate(s);
  const StateLayout R = StateLayoutOf(r);
  BOOST_TEST(R.size() == r.trajectory.state_size);
  for (int i = 1; i <= 5; ++i) {
    BOOST_TEST(r.trajectory.Y(0, R.Adaptive(i, 0)) == 2.0);
    BOOST_TEST(r.trajectory.Y(0, R.Adaptive(i, 1)) == 1.0);
    BOOST_TEST(r.trajectory.Y(0, R.Robot(i, 0)) == s.robots.at(i).x0(0));
  }
}
