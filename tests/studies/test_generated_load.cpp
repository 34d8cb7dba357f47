#define BOOST_TEST_MODULE generated_load
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "lib/scenario/scenario.h"
#include "solvers/common/errors.h"
#include "studies/common/load_scenario.h"
#include "../common/concord_cli.h"
#include "../common/expect_input_error.h"

using namespace concord;
namespace fs = std::filesystem;

namespace {

const std::string kPlatoon = std::string(CONCORD_SOURCE_DIR) + "/data/scenarios/platoon.yaml";

fs::path Scratch(const std::string& name) { return concord_test::Scratch("generated_load", name); }
concord_test::Run Concord(const std::string& args) { return concord_test::Concord("generated_load", args); }

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = Scratch(name);
  std::ofstream(p) << text;
  return p.string();
}

constexpr auto& ExpectError = concord_test::ExpectInputError;

}  // namespace

BOOST_AUTO_TEST_CASE(gains_are_designed_when_loaded) {
  const Scenario s = LoadCommandScenario(kPlatoon, {"agents.n=30"});
  BOOST_TEST(s.followers() == 30);
  BOOST_TEST(s.gains.robots.size() == 30u);
  BOOST_TEST(s.gains_synthesis->resolved);
  for (const auto& [id, g] : s.gains.robots) {
    BOOST_TEST(g.P.rows() == 4);
    BOOST_TEST((g.K + s.robots.at(id).B.transpose() * g.P).norm() <= 1e-12 * g.P.norm());
  }
  // Lib alone records the request and refuses to build the platoon before it is resolved.
  const Scenario raw = LoadScenario(kPlatoon);
  BOOST_TEST(raw.gains.robots.empty());
  BOOST_CHECK_THROW(BuildPlatoon(raw), InputError);
  BOOST_TEST(ToYamlString(raw).find("synthesise") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(identical_agents_are_solved_once) {
  const SynthesisCacheStats before = GainsCacheStats();
  const Scenario s = LoadCommandScenario(kPlatoon, {"agents.n=40", "agents.mass=2.5"});
  const SynthesisCacheStats after = GainsCacheStats();
  BOOST_TEST(after.solves - before.solves == 1);
  BOOST_TEST(after.hits - before.hits == 39);
  BOOST_TEST((s.gains.robots.at(1).P - s.gains.robots.at(40).P).norm() == 0.0);
  // Loaded again: nothing is solved.
  LoadCommandScenario(kPlatoon, {"agents.n=40", "agents.mass=2.5"});
  BOOST_TEST(GainsCacheStats().solves == after.solves);
}

BOOST_AUTO_TEST_CASE(a_bad_request_names_its_key) {
  const std::string p = Write("bad_request.yaml", "agents: {n: 3, mass: 1}\n"
                                                  "gains:\n  synthesise: {form: proof, objective: min-trace, backend: nope}\n");
  ExpectError([&] { LoadCommandScenario(p); }, {p + ":3:", "gains.synthesise.backend", "nope"});
  ExpectError([&] { LoadCommandScenario(p, {"gains.synthesise.backend=care", "gains.synthesise.form=form9"}); },
              {"--set gains.synthesise.form", "form8"});
  ExpectError([&] { LoadCommandScenario(p, {"gains.synthesise.backend=care", "gains.synthesise.objective=min-trac"}); },
              {"--set gains.synthesise.objective", "'min-trac'", "min-trace"});
  ExpectError([&] { LoadCommandScenario(p, {"gains.synthesise.bakend=care"}); },
              {"gains.synthesise.bakend", "did you mean 'gains.synthesise.backend'"});
}

BOOST_AUTO_TEST_CASE(simulate_writes_the_designed_gains) {
  const fs::path out = Scratch("sim");
  const auto r = Concord("simulate " + kPlatoon + " --out " + out.string() + " --set horizon=5 --no-plots");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  BOOST_TEST(fs::exists(out / "gains.yaml"));
  const GainSet g = LoadGains((out / "gains.yaml").string());
  BOOST_TEST(g.robots.size() == 20u);
  const std::string resolved = concord_test::Slurp(out / "scenario.resolved.yaml");
  BOOST_TEST(resolved.find("synthesise:") != std::string::npos);
  BOOST_TEST(resolved.find("agents:") != std::string::npos);
  BOOST_TEST(resolved.find("\n  20:") == std::string::npos);  // the generator, not 20 robots
  const auto m = nlohmann::json::parse(concord_test::Slurp(out / "metrics.json"));
  BOOST_TEST(m["robots"].size() == 20u);
  // The written gains give the same run as the synthesis on load.
  const fs::path again = Scratch("sim_gains");
  const auto r2 = Concord("simulate " + kPlatoon + " --out " + again.string() + " --set horizon=5 --no-plots --gains " +
                          (out / "gains.yaml").string());
  BOOST_REQUIRE_MESSAGE(r2.code == 0, r2.err);
  BOOST_TEST(concord_test::Slurp(again / "trajectory.csv") == concord_test::Slurp(out / "trajectory.csv"));
}

BOOST_AUTO_TEST_CASE(synth_needs_no_gains_file) {
  const std::string p = Write("new.yaml", "horizon: 10\nrobots:\n  1: {mass: 1}\n  2: {mass: 3}\n");
  const fs::path out = Scratch("synth");
  const auto r = Concord("synth " + p + " --out " + out.string() + " --backend care --objective min-trace --qmin 1");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  const GainSet g = LoadGains((out / "gains.yaml").string());
  BOOST_TEST(g.robots.size() == 2u);
  // A gains file named but not written yet: a warning, not an error.
  const std::string q = Write("named.yaml", "horizon: 10\nrobots:\n  1: {mass: 1}\ngains: later.yaml\n");
  const fs::path out2 = Scratch("synth2");
  const auto r2 = Concord("synth " + q + " --out " + out2.string() + " --backend care --objective min-trace");
  BOOST_REQUIRE_MESSAGE(r2.code == 0, r2.err);
  // simulate still needs gains, and says so with the file.
  const auto r3 = Concord("simulate " + p + " --out " + Scratch("nogains").string() + " --no-plots");
  BOOST_TEST(r3.code == 2);
  BOOST_TEST(r3.err.find(p) != std::string::npos, r3.err);
  BOOST_TEST(r3.err.find("gains") != std::string::npos, r3.err);
}
