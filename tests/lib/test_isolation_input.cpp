// isolation.* and topology_edits as input: defaults, the resolved scenario, and bad input named by
// file and field.
#define BOOST_TEST_MODULE isolation_input
#include <boost/test/unit_test.hpp>

#include <functional>
#include <string>
#include <vector>

#include "solvers/common/errors.h"
#include "lib/scenario/scenario.h"

using namespace concord;

namespace {

const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";

void ExpectError(const std::vector<std::string>& sets, const std::string& field,
                 const std::vector<std::string>& fragments) {
  try {
    LoadScenario(kPaper, sets);
  } catch (const InputError& e) {
    const std::string w = e.what();
    BOOST_TEST(e.field() == field, "field '" << e.field() << "' (message: " << w << ")");
    for (const auto& f : fragments)
      BOOST_TEST(w.find(f) != std::string::npos, "message '" << w << "' lacks '" << f << "'");
    return;
  }
  BOOST_FAIL("no InputError for " << sets.back());
}

}  // namespace

BOOST_AUTO_TEST_CASE(defaults) {
  const Scenario s = LoadScenario(kPaper);
  BOOST_TEST(!s.isolation.enabled);
  BOOST_TEST(std::string(ToString(s.isolation.signal)) == "vx");
  BOOST_TEST(s.isolation.threshold.at(2) == 1.5);
  BOOST_TEST(std::string(ToString(s.isolation.reading)) == "cut");
  BOOST_TEST(std::string(ToString(s.isolation.braking)) == "instant");
  BOOST_TEST(s.isolation.dwell == 1.0);
  BOOST_TEST(s.topology_edits.empty());
  // The threshold's default follows the signal.
  BOOST_TEST(LoadScenario(kPaper, {"isolation.signal=u"}).isolation.threshold.at(1) == 50.0);
}

BOOST_AUTO_TEST_CASE(resolved_scenario_writes_every_key_and_reloads) {
  const Scenario s = LoadScenario(
      kPaper, {"isolation.enabled=true", "isolation.threshold.2=3", "isolation.reading=stopped_broadcast",
               "isolation.braking=coast", "isolation.dwell=0.5",
               "topology_edits=[{t: 40, add: [[3, 1, 2]], remove: [[2, 1]]}, {t: 10, add: [[4, 0]]}]"});
  BOOST_TEST_REQUIRE(s.topology_edits.size() == 2u);
  BOOST_TEST(s.topology_edits[0].t == 10.0);  // sorted by time
  const YAML::Node y = ToYaml(s);
  for (const char* k : {"enabled", "signal", "threshold", "reading", "braking", "dwell"})
    BOOST_TEST(y["isolation"][k].IsDefined(), k);
  BOOST_TEST(y["topology_edits"].size() == 2u);
  const Scenario back = ParseScenario(YAML::Load(ToYamlString(s)), s.file);
  BOOST_TEST(back.isolation.enabled);
  BOOST_TEST(back.isolation.threshold.at(2) == 3.0);
  BOOST_TEST(back.isolation.threshold.at(1) == 1.5);
  BOOST_TEST(std::string(ToString(back.isolation.reading)) == "stopped_broadcast");
  BOOST_TEST(std::string(ToString(back.isolation.braking)) == "coast");
  BOOST_TEST(back.isolation.dwell == 0.5);
  BOOST_TEST_REQUIRE(back.topology_edits.size() == 2u);
  BOOST_TEST(back.topology_edits[1].t == 40.0);
  BOOST_TEST(back.topology_edits[1].add[0].w == 2.0);
  BOOST_TEST(back.topology_edits[1].remove[0].i == 2);
  BOOST_TEST(back.topology_edits[0].add[0].j == 0);
}

BOOST_AUTO_TEST_CASE(bad_isolation_keys) {
  ExpectError({"isolation.treshold=2"}, "isolation.treshold", {"threshold"});  // nearest key
  ExpectError({"isolation.threshold=-1"}, "isolation.threshold", {"positive"});
  ExpectError({"isolation.threshold.2=0"}, "isolation.threshold.2", {"positive"});
  ExpectError({"isolation.threshold.7=2"}, "isolation.threshold.7", {"robot id 1..5"});
  ExpectError({"isolation.threshold=high"}, "isolation.threshold", {});
  ExpectError({"isolation.enabled=maybe"}, "isolation.enabled", {});
  ExpectError({"isolation.signal=speed"}, "isolation.signal", {"vx", "u"});
  ExpectError({"isolation.reading=silent"}, "isolation.reading", {"cut", "stopped_broadcast"});
  ExpectError({"isolation.braking=hard"}, "isolation.braking", {"instant", "coast"});
  ExpectError({"isolation.dwell=-1"}, "isolation.dwell", {">= 0"});
}

BOOST_AUTO_TEST_CASE(bad_topology_edits) {
  ExpectError({"topology_edits=3"}, "topology_edits", {"list"});
  ExpectError({"topology_edits=[{add: [[3, 1]]}]"}, "topology_edits[1].t", {"required"});
  ExpectError({"topology_edits=[{t: 200, add: [[3, 1]]}]"}, "topology_edits[1].t", {"0 < t < 100"});
  ExpectError({"topology_edits=[{t: 0, add: [[3, 1]]}]"}, "topology_edits[1].t", {"inside the horizon"});
  ExpectError({"topology_edits=[{t: 10, add: [[9, 1]]}]"}, "topology_edits[1].add[1]", {"robot 9 does not exist"});
  ExpectError({"topology_edits=[{t: 10, remove: [[3, 6]]}]"}, "topology_edits[1].remove[1]", {"robot 6 does not exist"});
  ExpectError({"topology_edits=[{t: 10, add: [[3, 3]]}]"}, "topology_edits[1].add[1]", {"itself"});
  ExpectError({"topology_edits=[{t: 10, add: [[3]]}]"}, "topology_edits[1].add[1]", {"[i, j]"});
  ExpectError({"topology_edits=[{t: 10, add: [[3, 1, -1]]}]"}, "topology_edits[1].add[1]", {"> 0"});
  ExpectError({"topology_edits=[{t: 10, remove: [[3, 1, 1]]}]"}, "topology_edits[1].remove[1]", {"[i, j]"});
  ExpectError({"topology_edits=[{t: 10, ad: [[3, 1]]}]"}, "topology_edits[1].ad", {"add"});
  ExpectError({"topology_edits=[{t: 10}]"}, "topology_edits[1].add", {"at least one edge"});
  ExpectError({"topology_edits=[{t: ten, add: [[3, 1]]}]"}, "topology_edits[1].t", {});
}
