// Planned graph edits (topology_edits) as time events: the integrator stops exactly at them.
#define BOOST_TEST_MODULE topology_edits
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "lib/scenario/scenario.h"
#include "lib/network/simulation.h"

using namespace concord;

namespace {

const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";

}  // namespace

BOOST_AUTO_TEST_CASE(edit_lands_exactly_at_its_time) {
  // Off the output grid on purpose: t = 20.005.
  const Scenario s = LoadScenario(kPaper, {"horizon=25", "faults.noise_sigma=0",
                                           "topology_edits=[{t: 20.005, add: [[3, 1]], remove: [[3, 2]]}]"});
  BOOST_TEST_REQUIRE(s.topology_edits.size() == 1u);
  const SimulationResult r = Simulate(s);
  BOOST_TEST_REQUIRE(r.ok(), r.integration.message);
  BOOST_TEST(r.events.piecewise);
  BOOST_TEST_REQUIRE(r.events.pieces.size() == 2u);
  BOOST_TEST(r.events.pieces[0].t1 == 20.005);
  BOOST_TEST(r.events.pieces[0].end == "edit");
  BOOST_TEST(r.events.pieces[1].t0 == 20.005);
  BOOST_TEST(r.events.pieces[1].end == "horizon");
  BOOST_TEST_REQUIRE(r.events.edits.size() == 1u);
  const GraphEditRecord& e = r.events.edits[0];
  BOOST_TEST(e.t == 20.005);
  BOOST_TEST(e.applied == std::vector<std::string>({"remove [3, 2]", "add [3, 1]"}));
  BOOST_TEST(e.spanning_tree);
  const Graph& g = r.events.graph_end;
  BOOST_TEST(g.a(3, 1) == 1.0);
  BOOST_TEST(g.a(3, 2) == 0.0);
  // One grid across the edit, no sample repeated or shifted.
  const Trajectory& tr = r.trajectory;
  BOOST_TEST_REQUIRE(tr.size() == 2501u);
  for (std::size_t k = 0; k < tr.size(); ++k) BOOST_TEST(tr.t[k] == (k + 1 == tr.size() ? 25.0 : k * 0.01));
}

BOOST_AUTO_TEST_CASE(edit_changes_the_dynamics_from_its_time_only) {
  // Before the edit the run is the unedited one (to the tolerance: its last step is shortened to
  // land on the edit); after it, it differs.
  const std::vector<std::string> base = {"horizon=12", "faults.noise_sigma=0"};
  std::vector<std::string> edited = base;
  edited.push_back("topology_edits=[{t: 10, remove: [[2, 1]], add: [[2, 0, 1]]}]");
  const SimulationResult a = Simulate(LoadScenario(kPaper, base));
  const SimulationResult b = Simulate(LoadScenario(kPaper, edited));
  BOOST_TEST_REQUIRE(b.ok());
  BOOST_TEST_REQUIRE(a.trajectory.size() == b.trajectory.size());
  const int vx2 = 4 * 2 + 2;
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    const double d = std::abs(a.trajectory.Y(k, vx2) - b.trajectory.Y(k, vx2));
    if (a.trajectory.t[k] <= 10.0) BOOST_TEST(d < 1e-6, "t " << a.trajectory.t[k]);
  }
  BOOST_TEST(b.events.graph_end.g(2) == 1.0);  // robot 2 now hears the leader
  BOOST_TEST(b.events.graph_end.a(2, 1) == 0.0);
  BOOST_TEST(std::abs(a.trajectory.Y(a.trajectory.size() - 1, vx2) -
                      b.trajectory.Y(b.trajectory.size() - 1, vx2)) > 1e-6);
}

BOOST_AUTO_TEST_CASE(lost_spanning_tree_is_a_result) {
  const SimulationResult r = Simulate(LoadScenario(
      kPaper, {"horizon=5", "faults.noise_sigma=0", "topology_edits=[{t: 2, remove: [[2, 1]]}]"}));
  BOOST_TEST_REQUIRE(r.ok());
  BOOST_TEST_REQUIRE(r.events.edits.size() == 1u);
  BOOST_TEST(!r.events.edits[0].spanning_tree);
  BOOST_TEST(r.events.edits[0].unreachable == std::vector<int>({2, 3, 4, 5}));
  BOOST_TEST(r.events.spanning_tree_lost_at.value_or(-1) == 2.0);
  BOOST_TEST_REQUIRE(r.warnings.size() == 1u);
  BOOST_TEST(r.warnings[0].find("no longer reach the leader") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(edit_touching_a_withdrawn_robot_is_skipped) {
  const SimulationResult r = Simulate(LoadScenario(
      kPaper, {"horizon=33", "faults.noise_sigma=0", "faults.robot_scale.2=10", "isolation.enabled=true",
               "isolation.threshold={all: 100, 2: 1.5}", "topology_edits=[{t: 32.5, add: [[3, 2], [3, 1]]}]"}));
  BOOST_TEST_REQUIRE(r.ok());
  BOOST_TEST_REQUIRE(r.events.isolations.size() == 1u);
  BOOST_TEST_REQUIRE(r.events.edits.size() == 1u);
  BOOST_TEST(r.events.edits[0].skipped.size() == 1u);
  BOOST_TEST(r.events.edits[0].applied == std::vector<std::string>({"add [3, 1]"}));
  BOOST_TEST(r.events.edits[0].spanning_tree);  // 1 -> 3 restores the tree
  BOOST_TEST(r.events.graph_end.a(3, 1) == 1.0);
}

BOOST_AUTO_TEST_CASE(removing_an_edge_that_is_not_there_is_skipped) {
  const SimulationResult r = Simulate(LoadScenario(
      kPaper, {"horizon=2", "faults.noise_sigma=0", "topology_edits=[{t: 1, remove: [[5, 1], [2, 1], [3, 0]]}]"}));
  BOOST_TEST_REQUIRE(r.ok());
  BOOST_TEST_REQUIRE(r.events.edits.size() == 1u);
  BOOST_TEST(r.events.edits[0].applied == std::vector<std::string>({"remove [2, 1]"}));
  BOOST_TEST_REQUIRE(r.events.edits[0].skipped.size() == 2u);
  BOOST_TEST(r.events.edits[0].skipped[0].find("no such edge") != std::string::npos);
}
