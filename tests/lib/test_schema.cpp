#define BOOST_TEST_MODULE schema
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "lib/scenario/scenario.h"
#include "lib/scenario/schema.h"
#include "solvers/common/errors.h"

using namespace concord;

namespace {

const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";
const std::string kThree = std::string(CONCORD_SOURCE_DIR) + "/data/scenarios/three_robots.yaml";

// The JSON of a YAML tree as outputs wrote it before the schema wrote JSON itself: booleans,
// integers, finite numbers, the rest as text. An independent reference for ToJson.
nlohmann::json Reference(const YAML::Node& n) {
  if (n.IsSequence()) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& e : n) a.push_back(Reference(e));
    return a;
  }
  if (n.IsMap()) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& kv : n) o[kv.first.Scalar()] = Reference(kv.second);
    return o;
  }
  const std::string& s = n.Scalar();
  if (s == "true") return true;
  if (s == "false") return false;
  if (!s.empty() && s.find_first_not_of("0123456789-") == std::string::npos) return std::stoll(s);
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  return s;
}

YAML::Node Emitted(const Scenario& s) { return YAML::Load(ToYamlString(s)); }

std::vector<Scenario> Variants() {
  return {
      LoadScenario(kPaper),
      LoadScenario(kPaper, {"law.name=lv", "law.phi.3=0.5", "faults.robot_scale.2=10", "isolation.enabled=true",
                            "isolation.signal=u", "topology={pinning: {1: 1, 3: 0.5}, edges: [[2, 1], [3, 2, 0.25], [4, 3], [5, 4]]}",
                            "topology_edits=[{t: 60, add: [[3, 1]], remove: [[3, 2]]}, {t: 30, remove: [[5, 4]], add: [[5, 0, 2]]}]",
                            "faults.signals=[{robot: 2, component: vy, window: [10, .inf], ramp: [0.1, -1], noise: {sigma: 0.2, stream: 7}}]",
                            "integrator.name=cvode-bdf", "integrator.linear_solver=klu", "leader.x0=[1, 2, 0, 0]"}),
      LoadScenario(kThree),
      // Generated networks (docs/generated.md): written back as their specification.
      LoadScenario(kPaper, {"agents={n: 5, seed: 3, mass: {distribution: loguniform, min: 0.2, max: 10}}",
                            "robots={2: {mass: 4}}",
                            "topology={generator: random, k: 2, seed: 3, weights: {distribution: uniform, min: 0.5, max: 2}}",
                            "faults.placement=[{count: 2, seed: 4, type: ramp, window: [30, 50], slope: 0.2}, "
                            "{robots: [5], type: noisy, window: [40, .inf]}]"}),
  };
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_resolved_yaml_loads_back_as_the_same_scenario) {
  for (const Scenario& s : Variants()) {
    const Scenario back = ParseScenario(Emitted(s), s.file);
    BOOST_TEST(ToYamlString(back) == ToYamlString(s));
    BOOST_TEST(back.graph.H().isApprox(s.graph.H()));
    BOOST_TEST(back.topology_edits.size() == s.topology_edits.size());
    BOOST_TEST(back.faults.signals.size() == s.faults.signals.size());
  }
}

BOOST_AUTO_TEST_CASE(the_json_is_the_yaml_s_values) {
  for (const Scenario& s : Variants()) {
    const nlohmann::json expected = Reference(Emitted(s));
    BOOST_TEST(ToJson(s).dump() == expected.dump());
  }
}

BOOST_AUTO_TEST_CASE(edits_are_sorted_and_infinite_windows_written_as_yaml_inf) {
  const Scenario s = Variants()[1];
  BOOST_TEST(s.topology_edits.front().t == 30.0);
  BOOST_TEST(std::isinf(s.faults.signals.at(0).t_off));
  const YAML::Node y = Emitted(s);
  BOOST_TEST(y["faults"]["signals"][0]["window"][1].Scalar() == ".inf");
  BOOST_TEST(ToJson(s)["faults"]["signals"][0]["window"][1] == ".inf");
  BOOST_TEST(y["topology_edits"][0]["add"][0][1].as<int>() == 0);  // the leader sends
}

BOOST_AUTO_TEST_CASE(the_key_list_names_every_law_option_and_section) {
  Scenario s = LoadScenario(kPaper);
  KeyListArchive keys;
  s.Serialize(keys);
  std::vector<std::string> names;
  for (const auto& k : keys.keys()) names.push_back(k.name);
  for (const char* expected : {"horizon", "law.name", "law.r", "law.phi", "law.hu_feedforward", "law.gains_from",
                               "integrator.rtol", "output.dt", "isolation.dwell", "faults.signals", "topology_edits"})
    BOOST_TEST(std::count(names.begin(), names.end(), expected) == 1, expected);
}

BOOST_AUTO_TEST_CASE(checks_run_where_the_value_is_given) {
  try {
    LoadScenario(kPaper, {"isolation.dwell=-1"});
    BOOST_FAIL("a negative dwell was accepted");
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()).find("isolation.dwell") != std::string::npos);
    BOOST_TEST(std::string(e.what()).find("expected a finite time >= 0") != std::string::npos);
  }
  BOOST_CHECK_THROW(LoadScenario(kPaper, {"law.r.3=0"}), InputError);
  BOOST_CHECK_THROW(LoadScenario(kPaper, {"state.vx_index=0"}), InputError);  // equal to px_index
}

// integrator.preconditioner: parsed, written back only when set, refused without an iterative
// linear solver (with the field named).
BOOST_AUTO_TEST_CASE(the_preconditioner_is_an_integrator_key) {
  const Scenario plain = LoadScenario(kPaper);
  BOOST_TEST((plain.integrator.preconditioner == ode::Preconditioner::kNone));
  BOOST_TEST(ToYamlString(plain).find("preconditioner") == std::string::npos);
  const Scenario s = LoadScenario(
      kPaper, {"integrator.name=cvode-bdf", "integrator.linear_solver=spgmr", "integrator.preconditioner=block-jacobi"});
  BOOST_TEST((s.integrator.preconditioner == ode::Preconditioner::kBlockJacobi));
  BOOST_TEST(ToYamlString(s).find("preconditioner: block-jacobi") != std::string::npos);
  const Scenario back = ParseScenario(Emitted(s), s.file);
  BOOST_TEST((back.integrator.preconditioner == ode::Preconditioner::kBlockJacobi));
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"integrator.name=cvode-bdf", "integrator.preconditioner=block-jacobi"},
        std::vector<std::string>{"integrator.preconditioner=block-jacobi"},
        std::vector<std::string>{"integrator.name=cvode-bdf", "integrator.linear_solver=spgmr",
                                 "integrator.preconditioner=ilu"}}) {
    try {
      LoadScenario(kPaper, bad);
      BOOST_FAIL("accepted " << bad.back());
    } catch (const InputError& e) {
      BOOST_TEST(std::string(e.what()).find("integrator.preconditioner") != std::string::npos, e.what());
    }
  }
}
