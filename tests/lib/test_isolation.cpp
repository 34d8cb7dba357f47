// Fault isolation as a state event: when it is found, what the withdrawn robot and its followers
// do after it, and that every backend agrees. The paper scenario, high severity on robot 2, noise
// off, a horizon just past the isolation cascade.
#define BOOST_TEST_MODULE isolation
#include <boost/test/unit_test.hpp>
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "lib/scenario/scenario.h"
#include "lib/network/simulation.h"

using namespace concord;
namespace bdata = boost::unit_test::data;

namespace {

const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";

std::vector<std::string> HighSeverity(std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"horizon=34", "faults.robot_scale.2=10", "faults.noise_sigma=0",
                                "isolation.enabled=true"};
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

const IsolationRecord* Find(const SimulationResult& r, int robot) {
  for (const auto& x : r.events.isolations)
    if (x.robot == robot) return &x;
  return nullptr;
}

}  // namespace

BOOST_AUTO_TEST_CASE(isolation_time_to_the_integrator_tolerance) {
  const SimulationResult r = Simulate(LoadScenario(kPaper, HighSeverity()));
  BOOST_TEST_REQUIRE(r.ok(), r.integration.message);
  BOOST_TEST_REQUIRE(r.events.armed_at.has_value());
  // Armed dwell seconds after the last band entry.
  BOOST_TEST(std::abs(*r.events.armed_at - (*r.events.converged_at + 1.0)) < 1e-12);
  const IsolationRecord* two = Find(r, 2);
  BOOST_TEST_REQUIRE(two != nullptr);
  BOOST_TEST(r.events.isolations.front().robot == 2);  // robot 2 goes first
  // Located on the trajectory to ~1e-12 in t: the signal is at the threshold, just past it.
  BOOST_TEST(two->signal >= two->threshold);
  BOOST_TEST(two->signal - two->threshold < 1e-9);
  // The same run with tolerances 1e-4 tighter: the trajectory's own error bounds the difference.
  const SimulationResult ref = Simulate(LoadScenario(
      kPaper, HighSeverity({"integrator.rtol=1e-12", "integrator.atol=1e-14"})));
  BOOST_TEST_REQUIRE(ref.ok());
  const IsolationRecord* two_ref = Find(ref, 2);
  BOOST_TEST_REQUIRE(two_ref != nullptr);
  BOOST_TEST(std::abs(two->t - two_ref->t) < 1e-6, two->t << " vs " << two_ref->t);
  BOOST_TEST(std::abs(*r.events.converged_at - *ref.events.converged_at) < 1e-5);
  BOOST_TEST(two->t > 30.0);  // after the fault starts
  BOOST_TEST(two->t < 32.0);
}

BOOST_AUTO_TEST_CASE(isolation_time_matches_a_dense_scan_without_isolation) {
  // Independent of the event machinery: the run with isolation off is the same trajectory up to
  // the withdrawal; scan it on a fine grid for |v_x2| = 1.5 after the arming time.
  const SimulationResult r = Simulate(LoadScenario(kPaper, HighSeverity()));
  const IsolationRecord* two = Find(r, 2);
  BOOST_TEST_REQUIRE(two != nullptr);
  const SimulationResult off = Simulate(LoadScenario(
      kPaper, {"horizon=31.3", "faults.robot_scale.2=10", "faults.noise_sigma=0", "output.dt=0.0005",
               "integrator.rtol=1e-12", "integrator.atol=1e-14"}));
  BOOST_TEST_REQUIRE(off.ok());
  const Trajectory& tr = off.trajectory;
  std::optional<double> crossing;
  for (std::size_t k = 1; k < tr.size() && !crossing; ++k) {
    if (tr.t[k] < *r.events.armed_at) continue;
    const double a = std::abs(tr.Y(k - 1, 8 + 2)) - 1.5, b = std::abs(tr.Y(k, 8 + 2)) - 1.5;
    if (a < 0 && b >= 0) crossing = tr.t[k - 1] + (tr.t[k] - tr.t[k - 1]) * a / (a - b);
  }
  BOOST_TEST_REQUIRE(crossing.has_value());
  BOOST_TEST(std::abs(*crossing - two->t) < 1e-6, *crossing << " vs " << two->t);
}

BOOST_AUTO_TEST_CASE(instant_braking_stops_the_robot) {
  const SimulationResult r = Simulate(LoadScenario(kPaper, HighSeverity()));
  BOOST_TEST_REQUIRE(r.ok());
  const IsolationRecord* two = Find(r, 2);
  BOOST_TEST_REQUIRE(two != nullptr);
  const Trajectory& tr = r.trajectory;
  const int off = 4 * 2;
  std::optional<double> p_stop;
  int after = 0;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    if (tr.t[k] <= two->t) continue;
    ++after;
    BOOST_TEST(tr.Y(k, off + 2) == 0.0);  // v_x2
    BOOST_TEST(tr.Y(k, off + 3) == 0.0);  // v_y2
    BOOST_TEST(tr.U(k, 2) == 0.0);        // u_x2: no control
    if (!p_stop) p_stop = tr.Y(k, off);
    BOOST_TEST(tr.Y(k, off) == *p_stop);  // it stays put
  }
  BOOST_TEST(after > 100);
  // Its metrics stop at the withdrawal; the run-long integral includes its error after it.
  const RobotMetrics& m2 = r.robots[1];
  BOOST_TEST_REQUIRE(m2.isolated_at.has_value());
  BOOST_TEST(*m2.isolated_at == two->t);
  BOOST_TEST(m2.ise_horizon > m2.ise + 0.9 * (34.0 - two->t));  // |e| = v_x0 ~ 1 after it
  BOOST_TEST(m2.fault.steady_state == "permanent");
  BOOST_TEST(m2.fault.windows == "intermittent");
  // Sample times stay on the one grid k * dt.
  for (std::size_t k = 0; k < tr.size(); ++k) BOOST_TEST(tr.t[k] == (k + 1 == tr.size() ? 34.0 : k * 0.01));
}

BOOST_AUTO_TEST_CASE(coasting_robot_drifts_without_control) {
  const SimulationResult r = Simulate(LoadScenario(kPaper, HighSeverity({"isolation.braking=coast"})));
  BOOST_TEST_REQUIRE(r.ok());
  const IsolationRecord* two = Find(r, 2);
  BOOST_TEST_REQUIRE(two != nullptr);
  const Trajectory& tr = r.trajectory;
  double v_first = 0.0, v_last = 0.0;
  bool seen = false;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    if (tr.t[k] <= two->t) continue;
    BOOST_TEST(tr.U(k, 2) == 0.0);
    if (!seen) v_first = tr.Y(k, 8 + 2);
    seen = true;
    v_last = tr.Y(k, 8 + 2);
  }
  BOOST_TEST_REQUIRE(seen);
  // m v' = -v + m f with f = t - 30 (high severity): it keeps moving, faster.
  BOOST_TEST(v_first > 1.4);
  BOOST_TEST(v_last > v_first);
}

BOOST_AUTO_TEST_CASE(cut_in_the_chain_leaves_robot_3_alone) {
  const SimulationResult r = Simulate(LoadScenario(kPaper, HighSeverity({"isolation.threshold.3=100",
                                                                          "isolation.threshold.4=100",
                                                                          "isolation.threshold.5=100"})));
  BOOST_TEST_REQUIRE(r.ok());
  BOOST_TEST_REQUIRE(r.events.isolations.size() == 1u);
  const IsolationRecord& two = r.events.isolations[0];
  BOOST_TEST(two.robot == 2);
  BOOST_TEST(!two.spanning_tree);
  BOOST_TEST(two.unreachable == std::vector<int>({3, 4, 5}));
  BOOST_TEST(r.events.spanning_tree_lost_at.value_or(-1) == two.t);
  BOOST_TEST(!r.warnings.empty());
  const Graph& g = r.events.graph_end;
  BOOST_TEST(g.InNeighbours(3).empty());  // robot 3 has no neighbour
  BOOST_TEST(g.g(3) == 0.0);
  BOOST_TEST(g.removed(2));
  BOOST_TEST(g.a(4, 3) == 1.0);
}

BOOST_AUTO_TEST_CASE(stopped_broadcast_keeps_robot_2_heard) {
  const SimulationResult r = Simulate(LoadScenario(
      kPaper, HighSeverity({"isolation.reading=stopped_broadcast", "isolation.threshold.3=100",
                            "isolation.threshold.4=100", "isolation.threshold.5=100"})));
  BOOST_TEST_REQUIRE(r.ok());
  BOOST_TEST_REQUIRE(r.events.isolations.size() == 1u);
  const Graph& g = r.events.graph_end;
  BOOST_TEST(g.a(3, 2) == 1.0);  // robot 3 hears the stopped robot 2
  BOOST_TEST(g.InNeighbours(2).empty());  // robot 2 listens to nobody
  BOOST_TEST(!r.events.isolations[0].spanning_tree);
  BOOST_TEST(r.events.isolations[0].unreachable == std::vector<int>({3, 4, 5}));
}

BOOST_AUTO_TEST_CASE(fig14_robot_3_follows_robot_1) {
  const SimulationResult r = Simulate(LoadScenario(kPaper, HighSeverity({"topology=fig14", "horizon=40"})));
  BOOST_TEST_REQUIRE(r.ok());
  BOOST_TEST_REQUIRE(r.events.isolations.size() == 1u);  // no cascade
  BOOST_TEST(r.events.isolations[0].robot == 2);
  BOOST_TEST(r.events.isolations[0].spanning_tree);
  const Graph& g = r.events.graph_end;
  BOOST_TEST_REQUIRE(g.InNeighbours(3).size() == 1u);
  BOOST_TEST(g.InNeighbours(3)[0].j == 1);
  // Robot 3 tracks the leader again by the end.
  const Trajectory& tr = r.trajectory;
  const std::size_t K = tr.size() - 1;
  BOOST_TEST(std::abs(tr.Y(K, 4 * 3 + 2) - tr.Y(K, 2)) < 0.05);
  for (int i : {3, 4, 5}) BOOST_TEST(!r.robots[i - 1].isolated_at.has_value());
}

BOOST_DATA_TEST_CASE(every_backend_gives_the_same_isolation_time,
                     bdata::make(std::vector<std::string>{"cvode-bdf", "rk4"}), name) {
  const SimulationResult ref = Simulate(LoadScenario(kPaper, HighSeverity()));
  const SimulationResult r = Simulate(LoadScenario(kPaper, HighSeverity({"integrator.name=" + name})));
  BOOST_TEST_REQUIRE(r.ok(), r.integration.message);
  BOOST_TEST_REQUIRE(r.events.isolations.size() == ref.events.isolations.size());
  for (std::size_t k = 0; k < r.events.isolations.size(); ++k) {
    BOOST_TEST(r.events.isolations[k].robot == ref.events.isolations[k].robot);
    BOOST_TEST(std::abs(r.events.isolations[k].t - ref.events.isolations[k].t) < 1e-5,
               name << ": " << r.events.isolations[k].t << " vs " << ref.events.isolations[k].t);
  }
  BOOST_TEST(std::abs(*r.events.converged_at - *ref.events.converged_at) < 1e-5);
}

BOOST_AUTO_TEST_CASE(pieces_record_what_ended_them) {
  const SimulationResult r = Simulate(LoadScenario(kPaper, HighSeverity({"isolation.dwell=0"})));
  BOOST_TEST_REQUIRE(r.ok());
  BOOST_TEST(*r.events.armed_at == *r.events.converged_at);  // no dwell: armed at the entry
  int isolations = 0;
  for (std::size_t k = 0; k < r.events.pieces.size(); ++k) {
    const PieceRecord& p = r.events.pieces[k];
    if (k > 0) BOOST_TEST(p.t0 == r.events.pieces[k - 1].t1);  // contiguous
    if (p.end == "isolation") {
      BOOST_TEST(!p.withdrawn.empty());
      ++isolations;
    }
  }
  BOOST_TEST(isolations >= 1);
  BOOST_TEST(r.events.pieces.back().end == "horizon");
  BOOST_TEST(r.events.pieces.back().t1 == 34.0);
}

BOOST_AUTO_TEST_CASE(low_severity_isolates_nobody) {
  const SimulationResult r = Simulate(LoadScenario(
      kPaper, {"horizon=60", "faults.noise_sigma=0", "isolation.enabled=true"}));
  BOOST_TEST_REQUIRE(r.ok());
  BOOST_TEST(r.events.armed_at.has_value());
  BOOST_TEST(r.events.isolations.empty());
  BOOST_TEST(r.robots[1].fault.steady_state == "intermittent");
}

BOOST_AUTO_TEST_CASE(disabled_isolation_is_one_piece) {
  // Off (the default), the run is the single integration it always was.
  const Scenario s = LoadScenario(kPaper, {"horizon=20", "faults.noise_sigma=0"});
  const SimulationResult r = Simulate(s);
  BOOST_TEST(!r.events.piecewise);
  BOOST_TEST(r.events.pieces.empty());
  BOOST_TEST(r.robots[0].ise == r.robots[0].ise_horizon);
}

BOOST_AUTO_TEST_CASE(a_withdrawn_robot_has_no_phase_after_its_withdrawal) {
  const SimulationResult r = Simulate(LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml",
                                                   {"horizon=60", "faults.noise_sigma=0", "faults.robot_scale.2=10",
                                                    "isolation.enabled=true", "topology=fig14"}));
  BOOST_TEST_REQUIRE(r.ok());
  const RobotMetrics& m2 = r.robots[1];
  BOOST_TEST_REQUIRE(m2.isolated_at.has_value());
  for (const auto& c : m2.convergence) {
    BOOST_TEST(c.start < *m2.isolated_at);
    BOOST_TEST(c.end <= *m2.isolated_at);
    BOOST_TEST(c.start <= c.end);
  }
  BOOST_TEST(r.robots[2].convergence.size() > m2.convergence.size());  // robot 3 goes on
}
