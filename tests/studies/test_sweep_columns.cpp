#define BOOST_TEST_MODULE sweep_columns
#include <boost/test/unit_test.hpp>

#include <cmath>

#include <nlohmann/json.hpp>

#include "studies/sweep/columns.h"

using namespace concord;

namespace {

SweepSpec TwoAxes() {
  SweepSpec spec;
  for (const char* key : {"law.r", "topology"}) {
    SweepAxis a;
    a.key = key;
    spec.axes.push_back(a);
  }
  return spec;
}

SweepPoint Point() {
  SweepPoint p;
  p.index = 7;
  p.law = "lv";
  p.values = {"2.5", "ring"};
  p.sets = {"law.name=lv", "law.r=2.5", "topology=ring"};
  return p;
}

RobotMetrics Robot(int id, double ise) {
  RobotMetrics m;
  m.id = id;
  m.ise = ise;
  m.iae = 2 * ise;
  m.energy = 3 * ise;
  m.peak_u = ise + 1;
  PhaseConvergence first, last;
  first.time = 1.5;
  m.convergence = {first, last};  // the last phase did not converge
  return m;
}

std::string Cell(const std::vector<std::string>& columns, const std::vector<std::string>& cells,
                 const std::string& name) {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return cells.at(k);
  BOOST_FAIL("no column " + name);
  return "";
}

}  // namespace

BOOST_AUTO_TEST_CASE(columns_in_results_csv_order) {
  const std::vector<std::string> expected = {
      "index", "law", "law.r", "topology", "status", "diverged_time", "reason", "t_reached", "steps", "ise_sum",
      "iae_sum", "energy_sum", "peak_u_max", "margin_min", "margin_min_t", "margin_positive_fraction",
      "vdot_nonpositive_fraction", "vdot_max", "step14_inside_fraction", "c_gt_gamma1_margin", "gains_bounded",
      "xi_ultimate_bound", "static_holds", "static_failing", "r_LG_eig_margin", "r_LG_sym_margin", "lmi_proof_min",
      "lmi_form8_min", "spanning_tree", "ise_1", "iae_1", "ise_position_1", "iae_position_1", "energy_1", "peak_u_1",
      "convergence_first_1", "convergence_last_1", "ise_2", "iae_2", "ise_position_2", "iae_position_2", "energy_2",
      "peak_u_2", "convergence_first_2", "convergence_last_2"};
  BOOST_TEST(SweepColumns(TwoAxes(), 2) == expected, boost::test_tools::per_element());
  // every column has its definition (axes as <axis key>, robots as name_<i>), and nothing else has one
  const nlohmann::json d = SweepColumnDefinitions();
  for (const auto& c : SweepColumns(TwoAxes(), 1)) {
    std::string key = c == "law.r" || c == "topology" ? "<axis key>" : c;
    if (key.size() > 2 && key.substr(key.size() - 2) == "_1") key = key.substr(0, key.size() - 2) + "_<i>";
    BOOST_TEST(d.contains(key), key);
  }
  BOOST_TEST(d.size() == SweepColumns(TwoAxes(), 1).size() - 1);  // the two axes share one definition
  BOOST_TEST(d["energy_<i>"] == "integral of ||u_i||^2 (robot i)");
}

BOOST_AUTO_TEST_CASE(a_point_that_failed_before_running) {
  const SweepSpec spec = TwoAxes();
  const SweepPoint p = Point();
  PointOutcome o;
  o.point = &p;
  o.status = PointStatus::kFailed;
  o.reason = "--set law.r: expected a positive number";
  const auto columns = SweepColumns(spec, 2);
  const auto cells = SweepCells(spec, 2, o);
  BOOST_REQUIRE(cells.size() == columns.size());
  BOOST_TEST(Cell(columns, cells, "index") == "7");
  BOOST_TEST(Cell(columns, cells, "topology") == "ring");
  BOOST_TEST(Cell(columns, cells, "status") == "failed");
  BOOST_TEST(Cell(columns, cells, "reason") == o.reason);
  for (std::size_t k = 5; k < cells.size(); ++k)  // diverged_time and after
    if (columns[k] != "reason") BOOST_TEST(cells[k].empty(), columns[k]);
  const nlohmann::json r = SweepRecord(spec, o);
  BOOST_TEST(r.dump() == nlohmann::json({{"index", 7}, {"law", "lv"}, {"params", {{"law.r", 2.5}, {"topology", "ring"}}},
                                         {"sets", p.sets}, {"status", "failed"}, {"diverged_time", nullptr},
                                         {"reason", o.reason}})
                             .dump());
}

BOOST_AUTO_TEST_CASE(a_diverged_point_has_metrics_and_statics_but_no_lyapunov) {
  const SweepSpec spec = TwoAxes();
  const SweepPoint p = Point();
  PointOutcome o;
  o.point = &p;
  o.status = PointStatus::kDiverged;
  o.diverged_time = 3.25;
  o.reason = "|state 4| = 1e9";
  PointOutcome::Simulation sim;
  sim.integration.t_reached = 3.25;
  sim.integration.stats.steps = 12;
  sim.robots = {Robot(1, 1.0), Robot(2, 0.5)};
  o.simulation = sim;
  PointOutcome::Statics st;
  st.failing = 2;
  st.failing_labels = {"P_symmetric (robot 1)", "r_LG_ge_I (network, symmetric_part)"};
  st.lmi_proof_min = 0.25;
  st.lmi_form8_min = -1;
  st.r_lg_eig_margin = 4.0;
  st.spanning_tree = true;
  o.statics = st;
  const auto columns = SweepColumns(spec, 2);
  const auto cells = SweepCells(spec, 2, o);
  BOOST_TEST(Cell(columns, cells, "diverged_time") == "3.25");
  BOOST_TEST(Cell(columns, cells, "steps") == "12");
  BOOST_TEST(Cell(columns, cells, "ise_sum") == "1.5");
  BOOST_TEST(Cell(columns, cells, "peak_u_max") == "2");
  BOOST_TEST(Cell(columns, cells, "iae_2") == "1");
  BOOST_TEST(Cell(columns, cells, "convergence_first_1") == "1.5");
  BOOST_TEST(Cell(columns, cells, "convergence_last_1") == "");
  BOOST_TEST(Cell(columns, cells, "margin_min") == "");  // no Lyapunov part
  BOOST_TEST(Cell(columns, cells, "static_holds") == "0");
  BOOST_TEST(Cell(columns, cells, "static_failing") == "2");
  BOOST_TEST(Cell(columns, cells, "r_LG_eig_margin") == "4");
  BOOST_TEST(Cell(columns, cells, "r_LG_sym_margin") == "");
  BOOST_TEST(Cell(columns, cells, "spanning_tree") == "1");
  const nlohmann::json r = SweepRecord(spec, o);
  BOOST_TEST(!r.contains("lyapunov"));
  BOOST_TEST(r["diverged_time"] == 3.25);
  BOOST_TEST(r["integrator"]["steps"] == 12);
  BOOST_TEST(r["integrator"]["status"] == "ok");
  BOOST_TEST(r["static"]["failing"] == st.failing_labels);  // results.jsonl lists, results.csv counts
  BOOST_TEST(r["static"]["r_LG_sym_margin"].is_null());
  BOOST_TEST(!r["static"].contains("spanning_tree"));  // results.csv only
  BOOST_REQUIRE(r["metrics"]["robots"].size() == 2u);
  const auto& r2 = r["metrics"]["robots"][1];
  BOOST_TEST(r2["id"] == 2);
  BOOST_TEST(r2["control_energy"] == 1.5);
  BOOST_TEST(r2["convergence"].dump() == "[1.5,null]");
  BOOST_TEST(r["metrics"]["ise_sum"] == 1.5);
}

BOOST_AUTO_TEST_CASE(an_ok_point_has_its_lyapunov_figures) {
  const SweepSpec spec = TwoAxes();
  const SweepPoint p = Point();
  PointOutcome o;
  o.point = &p;
  o.status = PointStatus::kOk;
  o.simulation = PointOutcome::Simulation{};
  PointOutcome::Lyapunov ly;
  ly.summary.margin_positive = 3;
  ly.summary.vdot_nonpositive = 1;
  ly.bound_samples = 4;
  ly.vdot_samples = 4;
  ly.gains_bounded = false;
  ly.xi_ultimate_bound = 0.125;
  o.lyapunov = ly;  // c_gt_gamma1_min stays +inf: the law has no c
  const auto columns = SweepColumns(spec, 1);
  const auto cells = SweepCells(spec, 1, o);
  BOOST_TEST(Cell(columns, cells, "margin_positive_fraction") == "0.75");
  BOOST_TEST(Cell(columns, cells, "vdot_nonpositive_fraction") == "0.25");
  BOOST_TEST(Cell(columns, cells, "c_gt_gamma1_margin") == "");
  BOOST_TEST(Cell(columns, cells, "gains_bounded") == "0");
  BOOST_TEST(Cell(columns, cells, "margin_min") == "inf");  // an empty series' minimum, as written
  BOOST_TEST(Cell(columns, cells, "ise_1") == "");           // no robot 1 in the run
  const nlohmann::json r = SweepRecord(spec, o);
  BOOST_TEST(r["lyapunov"]["c_gt_gamma1_margin"].is_null());
  BOOST_TEST(r["lyapunov"]["margin_min"].is_null());
  BOOST_TEST(r["lyapunov"]["gains_bounded"] == false);
  BOOST_TEST(r["lyapunov"]["xi_ultimate_bound"] == 0.125);
  BOOST_TEST(r["metrics"]["robots"].dump() == "[]");
  BOOST_TEST(!r.contains("static"));
}

BOOST_AUTO_TEST_CASE(a_phase_the_run_does_not_reach_is_uncovered_not_unconverged) {
  // docs/errors.md: result-sweep-uncovered
  // Robot 1's last phase starts after the run's end (it diverged or failed before then):
  // "uncovered"; robot 2's was reached and did not converge: empty, as before.
  SweepSpec spec = TwoAxes();
  const SweepPoint p = Point();
  PointOutcome o;
  o.point = &p;
  o.status = PointStatus::kOk;
  PointOutcome::Simulation sim;
  sim.robots = {Robot(1, 1.0), Robot(2, 0.5)};
  sim.robots[0].convergence.back().covered = false;
  o.simulation = sim;
  const auto columns = SweepColumns(spec, 2);
  const auto cells = SweepCells(spec, 2, o);
  BOOST_TEST(Cell(columns, cells, "convergence_last_1") == "uncovered");
  BOOST_TEST(Cell(columns, cells, "convergence_last_2") == "");
  BOOST_TEST(Cell(columns, cells, "convergence_first_1") == "1.5");
  const nlohmann::json r = SweepRecord(spec, o);
  BOOST_TEST(r["metrics"]["robots"][0]["convergence"].dump() == "[1.5,\"uncovered\"]");
  BOOST_TEST(r["metrics"]["robots"][1]["convergence"].dump() == "[1.5,null]");

  // With robot files: robot 2 did not converge in a covered phase, so the latest convergence is
  // empty and robot 1 (uncovered) is not counted as not converged.
  spec.per_robot = PerRobotLayout::kFiles;
  const auto fcolumns = SweepColumns(spec, 2);
  auto fcells = SweepCells(spec, 2, o);
  BOOST_TEST(Cell(fcolumns, fcells, "convergence_last_max") == "");
  BOOST_TEST(Cell(fcolumns, fcells, "not_converged") == "1");
  // Robot 2 converged at 2 s: none failed to converge where the run reached, one is uncovered.
  o.simulation->robots[1].convergence.back().time = 2.0;
  fcells = SweepCells(spec, 2, o);
  BOOST_TEST(Cell(fcolumns, fcells, "convergence_last_max") == "uncovered");
  BOOST_TEST(Cell(fcolumns, fcells, "not_converged") == "0");
  BOOST_TEST(SweepRecord(spec, o, true)["metrics"]["convergence_last_max"] == "uncovered");
  // Every phase covered: the latest convergence time, as before.
  o.simulation->robots[0].convergence.back() = o.simulation->robots[1].convergence.back();
  o.simulation->robots[0].convergence.back().time = 3.0;
  BOOST_TEST(Cell(fcolumns, SweepCells(spec, 2, o), "convergence_last_max") == "3");
}
