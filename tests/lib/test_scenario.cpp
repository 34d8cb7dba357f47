#define BOOST_TEST_MODULE scenario
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>

#include "solvers/common/errors.h"
#include "lib/scenario/scenario.h"
#include "../common/expect_input_error.h"

using namespace concord;
namespace fs = std::filesystem;

std::string kGains2();

namespace {

const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";
const std::string kGains = std::string(CONCORD_SOURCE_DIR) + "/data/paper/published_gains.yaml";

std::string Write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "concord_test_scenario";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string Minimal(const std::string& extra = "") {
  return "robots:\n  1: {mass: 0.2}\n  2: {mass: 10}\ngains: " + kGains2() + "\n" + extra;
}

// Expect an InputError whose message holds every fragment.
constexpr auto& ExpectError = concord_test::ExpectInputError;

}  // namespace

std::string kGains2() {
  static const std::string p = Write("gains2.yaml",
                                     "robots:\n  1: {P: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}\n"
                                     "  2: {P: [[2,0,0,0],[0,2,0,0],[0,0,2,0],[0,0,0,2]]}\n");
  return p;
}

BOOST_AUTO_TEST_CASE(paper_scenario_defaults) {
  const Scenario s = LoadScenario(kPaper);
  BOOST_TEST(s.horizon == 100.0);
  BOOST_TEST(s.followers() == 5);
  BOOST_TEST(s.robots.at(2).mass == 10.0);
  BOOST_TEST(s.robots.at(3).offset(0) == -60.0);
  BOOST_TEST(s.law.name == "proposed");
  BOOST_TEST(s.law.Robots("r").at(3) == 5.0);
  BOOST_TEST(s.law.Robots("c0").at(1) == 2.0);
  BOOST_TEST(s.faults.signals.size() == 6u);
  BOOST_TEST(s.graph.g(1) == 1.0);
  BOOST_TEST(s.graph.a(3, 2) == 1.0);
  BOOST_TEST(s.graph.a(3, 1) == 0.0);
  BOOST_TEST(s.integrator.name == "dopri5");
  BOOST_TEST(s.warnings.empty());
}

BOOST_AUTO_TEST_CASE(overrides_reach_every_key) {
  const Scenario s = LoadScenario(kPaper, {"horizon=20", "robots.3.mass=4", "law.name=lv",
                                           "law.phi.3=0.5", "faults.robot_scale.2=10",
                                           "faults.noise_sigma=0.2", "topology=fig14",
                                           "lyapunov.gamma2=3", "integrator.name=rk4", "output.dt=0.1"});
  BOOST_TEST(s.horizon == 20.0);
  BOOST_TEST(s.robots.at(3).mass == 4.0);
  BOOST_TEST(s.robots.at(3).A(2, 2) == -0.25);
  BOOST_TEST(s.law.name == "lv");
  BOOST_TEST(s.law.Robots("c0").all == 1.0);  // lv's own default
  BOOST_TEST(s.law.Robots("phi").at(3) == 0.5);
  BOOST_TEST(s.law.Robots("phi").at(1) == 1.0);  // the scalar became {all: 1, 3: 0.5}
  BOOST_TEST(s.faults.robot_scale.at(2) == 10.0);
  BOOST_TEST(s.graph.a(3, 1) == 1.0);
  BOOST_TEST(s.lyapunov.gamma2.at(4) == 3.0);
  BOOST_TEST(s.integrator.name == "rk4");
  BOOST_TEST(s.integrator.output_dt == 0.1);
  const FaultModel f = BuildFaults(s);
  BOOST_TEST(f.signals()[2].severity == 10.0);  // f_x2 ten times: "high" severity
  BOOST_TEST(f.signals()[0].severity == 1.0);
  // law.r is the proposed law's own option (under lv a --set of it is refused as unused).
  const Scenario proposed = LoadScenario(kPaper, {"law.r=2", "law.r.3=0.5"});
  BOOST_TEST(proposed.law.Robots("r").at(1) == 2.0);
  BOOST_TEST(proposed.law.Robots("r").at(3) == 0.5);
}

BOOST_AUTO_TEST_CASE(resolved_scenario_round_trips) {
  const Scenario s = LoadScenario(kPaper, {"law.phi.3=0.5", "faults.robot_scale.2=10"});
  const std::string text = ToYamlString(s);
  const std::string p = Write("resolved.yaml", text);
  const Scenario t = LoadScenario(p);
  BOOST_TEST(ToYamlString(t) == text);
}

BOOST_AUTO_TEST_CASE(inline_topology) {
  const Scenario s = ParseScenario(YAML::Load(Minimal("topology: {pinning: {1: 1}, edges: [[2, 1, 0.5]]}")), "m.yaml");
  BOOST_TEST(s.graph.a(2, 1) == 0.5);
  BOOST_TEST(s.topology == "inline");
}

BOOST_AUTO_TEST_CASE(missing_file) {
  ExpectError([] { LoadScenario("/nonexistent/s.yaml"); }, {"/nonexistent/s.yaml", "no such file"});
}

BOOST_AUTO_TEST_CASE(invalid_yaml_reports_line_and_column) {
  const std::string p = Write("bad.yaml", "horizon: 10\nrobots:\n  1: {mass: 0.2\n");
  ExpectError([&] { LoadScenario(p); }, {p + ":", "invalid YAML"});
  try {
    LoadScenario(p);
  } catch (const InputError& e) {
    const bool has_line = e.source().find(":3:") != std::string::npos || e.source().find(":4:") != std::string::npos;
    BOOST_TEST(has_line, e.source());
  }
}

BOOST_AUTO_TEST_CASE(unknown_key_is_named_with_a_suggestion) {
  const std::string p = Write("unknown.yaml", Minimal("law:\n  rr: 5\n"));
  ExpectError([&] { LoadScenario(p); }, {p + ":6:", "law.rr", "unknown key", "did you mean 'law.r'"});
  ExpectError([&] { LoadScenario(p, {}, ""); }, {"law.rr"});
  ExpectError([&] { LoadScenario(kPaper, {"horizn=5"}); }, {"--set horizn", "did you mean 'horizon'"});
}

BOOST_AUTO_TEST_CASE(wrong_matrix_size) {
  const std::string p = Write("size.yaml", Minimal("") + "leader: {A: [[0,1],[0,0]], B: [[0],[1]]}\nstate: {px_index: 0, vx_index: 1}\n");
  // the leader has 2 states, the robots' masses give 4
  ExpectError([&] { LoadScenario(p); }, {"robots.1.mass", "4-state"});
  const std::string q = Write("size2.yaml",
                              "robots:\n  1: {A: [[0,1,0],[0,0,1],[0,0,0]], B: [[0,0],[1,0],[0,1],[0,0]]}\n"
                              "gains: " + kGains2() + "\n");
  ExpectError([&] { LoadScenario(q); }, {"robots.1.A", "expected a 4x4 matrix, found 3x3"});
}

BOOST_AUTO_TEST_CASE(non_positive_mass) {
  ExpectError([] { LoadScenario(kPaper, {"robots.2.mass=-1"}); }, {"robots.2.mass", "positive", "-1"});
  ExpectError([] { LoadScenario(kPaper, {"robots.2.mass=0"}); }, {"robots.2.mass", "positive"});
}

BOOST_AUTO_TEST_CASE(graph_without_spanning_tree) {
  const std::string p = Write("tree.yaml", Minimal("topology: {pinning: {}, edges: [[2, 1]]}\n"));
  ExpectError([&] { LoadScenario(p); }, {"topology", "spanning tree", "1, 2", "allow_no_spanning_tree"});
  // allowed: a warning instead
  const Scenario s = LoadScenario(p, {"topology.allow_no_spanning_tree=true"});
  BOOST_REQUIRE(s.warnings.size() == 1u);
  BOOST_TEST(s.warnings[0].find("spanning tree") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(nan_and_infinite_values) {
  ExpectError([] { LoadScenario(kPaper, {"horizon=.nan"}); }, {"horizon", "finite"});
  ExpectError([] { LoadScenario(kPaper, {"law.r=.inf"}); }, {"law.r", "finite"});
  ExpectError([] { LoadScenario(kPaper, {"leader.u=[1, .nan]"}); }, {"leader.u", "finite"});
  const std::string p = Write("nan_gain.yaml", "robots:\n  1: {P: [[1,0,0,0],[0,.nan,0,0],[0,0,1,0],[0,0,0,1]]}\n");
  ExpectError([&] { LoadGains(p); }, {p, "robots.1.P[2][2]", "finite"});
}

BOOST_AUTO_TEST_CASE(non_positive_horizon_step_tolerance) {
  ExpectError([] { LoadScenario(kPaper, {"horizon=0"}); }, {"horizon", "positive"});
  ExpectError([] { LoadScenario(kPaper, {"integrator.step=-0.001"}); }, {"integrator.step", "positive"});
  ExpectError([] { LoadScenario(kPaper, {"integrator.rtol=0"}); }, {"integrator.rtol", "positive"});
  ExpectError([] { LoadScenario(kPaper, {"integrator.atol=-1"}); }, {"integrator.atol", "positive"});
  ExpectError([] { LoadScenario(kPaper, {"output.dt=0"}); }, {"output.dt", "positive"});
}

BOOST_AUTO_TEST_CASE(unknown_law_or_integrator) {
  ExpectError([] { LoadScenario(kPaper, {"law.name=propsed"}); },
              {"--set law.name", "law.name", "'propsed' is not one of", "did you mean 'proposed'"});
  ExpectError([] { LoadScenario(kPaper, {"integrator.name=cvode"}); }, {"integrator.name", "cvode-bdf"});
}

BOOST_AUTO_TEST_CASE(bad_override_syntax) {
  ExpectError([] { LoadScenario(kPaper, {"horizon"}); }, {"KEY=VALUE"});
  ExpectError([] { LoadScenario(kPaper, {"robots.1.mass.x=1"}); }, {"robots.1.mass"});
}

BOOST_AUTO_TEST_CASE(missing_gains_file_is_named) {
  ExpectError([] { LoadScenario(kPaper, {}, "/nonexistent/gains.yaml"); }, {"/nonexistent/gains.yaml", "no such file"});
}

BOOST_AUTO_TEST_CASE(fault_signal_errors) {
  ExpectError([] { LoadScenario(kPaper, {"faults.signals=[{robot: 9, window: [0, 1], constant: 1}]"}); },
              {"faults.signals[1].robot", "1..5"});
  ExpectError([] { LoadScenario(kPaper, {"faults.signals=[{robot: 1, window: [5, 1], constant: 1}]"}); },
              {"faults.signals[1].window", "t_on <= t_off"});
  ExpectError([] { LoadScenario(kPaper, {"faults.signals=[{robot: 1, window: [0, 1]}]"}); },
              {"faults.signals[1]", "at least one term"});
  ExpectError([] { LoadScenario(kPaper, {"faults.signals=[{robot: 1, component: vz, window: [0, 1], constant: 1}]"}); },
              {"faults.signals[1].component", "px, py, vx, vy"});
  // a permanent fault is allowed
  const Scenario s = LoadScenario(kPaper, {"faults.signals=[{robot: 1, window: [10, .inf], constant: 1}]"});
  BOOST_TEST(std::isinf(s.faults.signals[0].t_off));
}

BOOST_AUTO_TEST_CASE(state_layout_must_fit_the_state) {
  const std::string p = Write("layout.yaml", Minimal("") + "leader: {A: [[0,1],[0,0]], B: [[0],[1]]}\n");
  // 2 states: the default v_x index 2 does not exist
  ExpectError([&] { LoadScenario(p); }, {"state.vx_index", "2 states"});
}

BOOST_AUTO_TEST_CASE(per_robot_c0_keeps_the_law_default_elsewhere) {
  const Scenario s = LoadScenario(kPaper, {"law.c0.3=5"});
  BOOST_TEST(s.law.Robots("c0").at(3) == 5.0);
  BOOST_TEST(s.law.Robots("c0").at(1) == 2.0);  // proposed: c_i(0) = 2
  const Scenario t = LoadScenario(kPaper, {"law.name=lv", "law.c0.3=5"});
  BOOST_TEST(t.law.Robots("c0").at(1) == 1.0);
}

BOOST_AUTO_TEST_CASE(resolved_scenario_loads_from_anywhere) {
  // written from a relative path, read from another folder: the gains path must still resolve
  const fs::path cwd = fs::current_path();
  fs::current_path(std::string(CONCORD_SOURCE_DIR));
  const Scenario s = LoadScenario("data/paper/scenario.yaml");
  fs::current_path(cwd);
  const std::string p = Write("sub_resolved.yaml", ToYamlString(s));
  const Scenario t = LoadScenario(p);
  BOOST_TEST(t.gains_file == s.gains_file);
  BOOST_TEST(fs::path(t.gains_file).is_absolute());
}

BOOST_AUTO_TEST_CASE(large_seeds_are_exact) {
  const Scenario a = LoadScenario(kPaper, {"faults.seed=18446744073709551615"});
  BOOST_TEST(a.faults.seed == UINT64_MAX);
  const Scenario b = LoadScenario(kPaper, {"faults.seed=9007199254740993"});
  const Scenario c = LoadScenario(kPaper, {"faults.seed=9007199254740992"});
  BOOST_TEST(b.faults.seed != c.faults.seed);
  ExpectError([] { LoadScenario(kPaper, {"faults.seed=1e30"}); }, {"faults.seed", "integer"});
  ExpectError([] { LoadScenario(kPaper, {"faults.seed=-1"}); }, {"faults.seed", "integer"});
}

BOOST_AUTO_TEST_CASE(example_scenarios_load) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(std::string(CONCORD_SOURCE_DIR) + "/data/scenarios")) {
    if (e.path().extension() != ".yaml" || e.path().string().find("_gains") != std::string::npos) continue;
    const Scenario s = LoadScenario(e.path().string());
    BOOST_TEST(s.followers() > 0, e.path());
    BOOST_TEST(s.warnings.empty(), e.path());
    ++count;
  }
  BOOST_TEST(count >= 1);
}
