#define BOOST_TEST_MODULE gains_family
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <unistd.h>

#include "lib/scenario/gains_family.h"
#include "lib/scenario/scenario.h"
#include "solvers/common/errors.h"
#include "../common/expect_input_error.h"

using namespace concord;
namespace fs = std::filesystem;

namespace {

// Three designs (robots 1, 2, 3 of this file, designed for masses 1, 3 and 0.8).
const std::string kFamily = std::string(CONCORD_SOURCE_DIR) + "/data/scenarios/three_robots_gains.yaml";

fs::path Dir() {
  static const fs::path d = [] {
    fs::path p = fs::temp_directory_path() / ("concord_test_gains_family_" + std::to_string(getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = Dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

// A generated platoon whose gains section is `gains` (a YAML flow map).
std::string Platoon(const std::string& gains, int n = 12) {
  return "horizon: 5\nleader: {mass: 0.1, u: [1, 0]}\n"
         "agents: {generator: double_integrator, n: " + std::to_string(n) +
         ", seed: 3, mass: {distribution: loguniform, min: 0.5, max: 5}}\n"
         "topology: {generator: knearest, k: 2}\n"
         "gains: " + gains + "\nlaw: {name: proposed}\nfaults: {enabled: false}\n";
}

Scenario Load(const std::string& gains, const std::vector<std::string>& sets = {}, int n = 12) {
  return LoadScenario(Write("s.yaml", Platoon(gains, n)), sets);
}

constexpr auto& ExpectError = concord_test::ExpectInputError;

const std::string kCycle = "{family: {file: " + kFamily + ", draw: cycle}}";

}  // namespace

BOOST_AUTO_TEST_CASE(cycle_assigns_designs_in_turn_and_completes_from_each_robots_B) {
  const Scenario s = Load(kCycle);
  const GainSet family = LoadGains(kFamily);
  BOOST_TEST(s.gains.robots.size() == 12u);
  for (const auto& [id, g] : s.gains.robots) {
    const int design = (id - 1) % 3 + 1;
    BOOST_TEST(s.gains_family->drawn[id - 1] == design - 1);
    BOOST_TEST((g.P - family.robots.at(design).P).norm() == 0.0);
    // gains_from P: K and Gamma from the drawn P and this robot's own B, and what is written is that.
    const Eigen::MatrixXd& B = s.robots.at(id).B;
    BOOST_TEST((g.K - GainK(g.P, B, "paper")).norm() == 0.0);
    BOOST_TEST((g.Gamma - GainGamma(g.P, B, "paper")).norm() == 0.0);
    BOOST_TEST((g.K_file - g.K).norm() == 0.0);
    BOOST_TEST((g.Gamma_file - g.Gamma).norm() == 0.0);
  }
}

BOOST_AUTO_TEST_CASE(seeded_draw_is_a_function_of_seed_and_robot) {
  const std::string g1 = "{family: {file: " + kFamily + ", draw: seeded, seed: 5}}";
  const Scenario a = Load(g1, {}, 40), b = Load(g1, {}, 40), small = Load(g1, {}, 10);
  BOOST_TEST(a.gains_family->drawn == b.gains_family->drawn);
  for (int i = 0; i < 10; ++i) BOOST_TEST(small.gains_family->drawn[i] == a.gains_family->drawn[i]);  // n-independent
  const Scenario other = Load(g1, {"gains.family.seed=6"}, 40);
  BOOST_TEST(other.gains_family->drawn != a.gains_family->drawn);
  std::vector<int> used(3, 0);
  for (int k : a.gains_family->drawn) ++used.at(k);
  for (int u : used) BOOST_TEST(u > 0);  // 40 robots over 3 designs: each drawn
  // The rule itself: floor(3 u) on the family's own stream.
  for (int i = 1; i <= 40; ++i)
    BOOST_TEST(a.gains_family->drawn[i - 1] == DrawDesign(FamilyDraw::kSeeded, i, 3, 5, 1.0, {}));
}

BOOST_AUTO_TEST_CASE(by_mass_takes_the_nearest_design_in_log_mass) {
  BOOST_TEST(DrawDesign(FamilyDraw::kByMass, 1, 3, 1, 2.0, {1.0, 3.0, 0.8}) == 1);  // ln 2 nearer ln 3 than ln 1
  BOOST_TEST(DrawDesign(FamilyDraw::kByMass, 1, 3, 1, 0.85, {1.0, 3.0, 0.8}) == 2);
  BOOST_TEST(DrawDesign(FamilyDraw::kByMass, 1, 2, 1, 2.0, {1.0, 4.0}) == 0);  // a tie: the lower design
  const Scenario s = Load("{family: {file: " + kFamily + ", draw: by-mass, masses: [1, 3, 0.8]}}", {}, 30);
  const std::vector<double> masses = {1, 3, 0.8};
  for (const auto& [id, a] : s.robots) {
    const int k = s.gains_family->drawn[id - 1];
    for (int j = 0; j < 3; ++j)
      BOOST_TEST(std::abs(std::log(a.mass / masses[k])) <= std::abs(std::log(a.mass / masses[j])));
  }
}

BOOST_AUTO_TEST_CASE(perturbed_K_is_deterministic_and_written_as_simulated) {
  const std::string g = "{family: {file: " + kFamily + ", draw: cycle, perturb: {relative: 0.1, seed: 2}}}";
  const Scenario a = Load(g), b = Load(g), plain = Load(kCycle);
  const Scenario zero = Load(g, {"gains.family.perturb.relative=0"});
  for (const auto& [id, ga] : a.gains.robots) {
    const AgentGains& p = plain.gains.robots.at(id);
    BOOST_TEST((ga.K - b.gains.robots.at(id).K).norm() == 0.0);
    BOOST_TEST((ga.P - p.P).norm() == 0.0);          // P as drawn
    BOOST_TEST((ga.Gamma - p.Gamma).norm() == 0.0);  // Gamma as drawn
    BOOST_TEST((ga.K_file - ga.K).norm() == 0.0);    // written = simulated
    BOOST_TEST((zero.gains.robots.at(id).K - p.K).norm() == 0.0);
    BOOST_TEST((ga.K - p.K).norm() > 0.0);
    for (int r = 0; r < p.K.rows(); ++r)
      for (int c = 0; c < p.K.cols(); ++c) {
        if (p.K(r, c) == 0.0) BOOST_TEST(ga.K(r, c) == 0.0);  // the zero pattern kept
        BOOST_TEST(std::abs(ga.K(r, c) - p.K(r, c)) <= 0.1 * std::abs(p.K(r, c)) + 1e-300);
      }
  }
  const Scenario other = Load(g, {"gains.family.perturb.seed=3"});
  BOOST_TEST((other.gains.robots.at(1).K - a.gains.robots.at(1).K).norm() > 0.0);
}

BOOST_AUTO_TEST_CASE(resolved_yaml_writes_the_family_back) {
  const std::string g = "{family: {file: " + kFamily + ", draw: by-mass, masses: [1, 3, 0.8], perturb: {relative: 0.05}}}";
  const Scenario s = Load(g);
  const std::string y = ToYamlString(s);
  BOOST_TEST(y.find("family:") != std::string::npos);
  BOOST_TEST(y.find("by-mass") != std::string::npos);
  BOOST_TEST(y.find("relative: 0.05") != std::string::npos);
  const Scenario back = LoadScenario(Write("resolved.yaml", y));
  BOOST_TEST(back.gains_family->drawn == s.gains_family->drawn);
  for (const auto& [id, gs] : s.gains.robots) BOOST_TEST((back.gains.robots.at(id).K - gs.K).norm() == 0.0);
  BOOST_TEST(ToYamlString(back) == y);
}

BOOST_AUTO_TEST_CASE(gains_from_file_takes_the_designs_K) {
  const Scenario s = Load(kCycle, {"law.gains_from=file"});
  const GainSet family = LoadGains(kFamily);
  for (const auto& [id, g] : s.gains.robots) BOOST_TEST((g.K - family.robots.at((id - 1) % 3 + 1).K_file).norm() == 0.0);
  // published_gains.yaml prints no Gamma for robots 2..5: refused, naming the design.
  const std::string pub = std::string(CONCORD_SOURCE_DIR) + "/data/paper/published_gains.yaml";
  ExpectError([&] { Load("{family: {file: " + pub + ", draw: cycle}}", {"law.gains_from=file"}); },
              {"gains.family.file", "design 2 (robots.2 of", "has no Gamma"});
}

BOOST_AUTO_TEST_CASE(bad_families_are_refused_at_their_key) {
  const std::string f = "{family: {file: " + kFamily;
  ExpectError([&] { Load(f + ", draw: sideways}}"); }, {"s.yaml:", "gains.family.draw", "sideways", "by-mass"});
  ExpectError([&] { Load(f + ", draw: by-mass}}"); }, {"gains.family.masses", "one mass per design (3 designs)"});
  ExpectError([&] { Load(f + ", draw: by-mass, masses: [1, 2]}}"); }, {"gains.family.masses", "expected one mass per design: 3"});
  ExpectError([&] { Load(f + ", draw: by-mass, masses: [1, -2, 3]}}"); }, {"gains.family.masses", "positive"});
  ExpectError([&] { Load(f + ", perturb: {relative: 2}}}"); }, {"gains.family.perturb.relative", "0..1"});
  ExpectError([&] { Load(f + ", perturb: {seed: 2}}}"); }, {"gains.family.perturb.relative", "required"});
  ExpectError([&] { Load(f + ", drw: cycle}}"); }, {"drw", "draw"});
  ExpectError([&] { Load("{family: {draw: cycle}}"); }, {"gains.family.file", "required"});
  ExpectError([&] { Load("{family: {file: nope.yaml}}"); }, {"gains.family.file", "no such file"});
  ExpectError([&] { Load("{family: {file: " + Write("empty.yaml", "schema: concord.gains/1\nrobots: {}\n") + "}}"); },
              {"gains.family.file", "no designs"});
  const std::string three = Write("three.yaml", "schema: concord.gains/1\nrobots:\n  1: {P: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n");
  ExpectError([&] { Load("{family: {file: " + three + "}}"); },
              {"gains.family.file", "design 1 (robots.1 of", "3x3 P", "4 states"});
  ExpectError([&] { Load("{family: {file: " + kFamily + "}, synthesise: {form: proof}}"); }, {"not both"});
}
