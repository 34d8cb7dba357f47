#define BOOST_TEST_MODULE generated
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <algorithm>
#include <functional>

#include "lib/model/generators.h"
#include "lib/model/topologies.h"
#include "lib/scenario/scenario.h"
#include "solvers/common/errors.h"
#include "../common/expect_input_error.h"

using namespace concord;
namespace fs = std::filesystem;

namespace {

const std::string kGains = std::string(CONCORD_SOURCE_DIR) + "/data/paper/published_gains.yaml";

std::string Write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("concord_test_generated_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// A generated scenario of n robots without gains (loaded as synth would load it).
std::string Generated(const std::string& extra = "", int n = 12) {
  return Write("gen.yaml", "horizon: 10\nagents: {n: " + std::to_string(n) +
                               ", seed: 4, mass: {distribution: uniform, min: 0.2, max: 10}}\n"
                               "topology: {generator: knearest, k: 3}\n" + extra);
}

Scenario LoadNoGains(const std::string& path, const std::vector<std::string>& sets = {}) {
  return LoadScenario(path, sets, LoadOptions{"", true});
}

constexpr auto& ExpectError = concord_test::ExpectInputError;

bool SameGraph(const Graph& a, const Graph& b) {
  if (a.size() != b.size()) return false;
  for (int i = 1; i <= a.size(); ++i) {
    if (a.g(i) != b.g(i)) return false;
    const auto& x = a.InNeighbours(i);
    const auto& y = b.InNeighbours(i);
    if (x.size() != y.size()) return false;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (x[k].j != y[k].j || x[k].w != y[k].w) return false;
  }
  return true;
}

Graph Generate(const std::string& name, int N, int k, std::uint64_t seed) {
  return Topologies().Get(name).generate(N, TopologyParams{k, seed});
}

}  // namespace

BOOST_AUTO_TEST_CASE(draws_are_deterministic_in_the_seed) {
  const Distribution d{Distribution::Kind::kLogUniform, 0.2, 10.0};
  const auto a = DrawMasses(500, 7, d), b = DrawMasses(500, 7, d), c = DrawMasses(500, 8, d);
  BOOST_TEST((a == b));
  BOOST_TEST((a != c));
  for (double m : a) BOOST_TEST((m >= 0.2 && m <= 10.0));
  // Robot i's mass does not depend on n.
  const auto shorter = DrawMasses(20, 7, d);
  BOOST_TEST(std::equal(shorter.begin(), shorter.end(), a.begin()));
  // min == max: exactly that mass, under either distribution.
  for (double m : DrawMasses(5, 1, {Distribution::Kind::kLogUniform, 0.3, 0.3})) BOOST_TEST(m == 0.3);
  const auto r = ChooseRobots(1000, 50, 3);
  BOOST_TEST(r.size() == 50u);
  BOOST_TEST(std::is_sorted(r.begin(), r.end()));
  BOOST_TEST((std::adjacent_find(r.begin(), r.end()) == r.end()));
  BOOST_TEST((r.front() >= 1 && r.back() <= 1000));
  BOOST_TEST((r == ChooseRobots(1000, 50, 3)));
  BOOST_TEST((r != ChooseRobots(1000, 50, 4)));
  BOOST_TEST((ChooseRobots(7, 7, 1) == std::vector<int>({1, 2, 3, 4, 5, 6, 7})));
  for (const auto& name : {"random", "knearest", "tree", "grid", "chain", "ring"})
    BOOST_TEST(SameGraph(Generate(name, 300, 0, 5), Generate(name, 300, 0, 5)), name);
  BOOST_TEST(!SameGraph(Generate("random", 300, 3, 5), Generate("random", 300, 3, 6)));
}

BOOST_AUTO_TEST_CASE(every_generator_gives_a_spanning_tree) {
  for (const auto& t : Topologies().Entries()) {
    if (!t.generate) continue;
    for (int N : {1, 2, 3, 7, 64, 200})
      for (int k : {0, 1, 2, 3, 5})
        for (std::uint64_t seed : {1u, 2u, 99u}) {
          if (k > 0 && !t.takes_k) continue;
          const Graph g = t.generate(N, TopologyParams{k, seed});
          BOOST_TEST(g.size() == N);
          BOOST_TEST(g.HasSpanningTreeFromLeader(), t.name << " N " << N << " k " << k << " seed " << seed);
        }
  }
}

BOOST_AUTO_TEST_CASE(edge_counts) {
  const int N = 200;
  BOOST_TEST(Generate("chain", N, 0, 1).EdgeCount() == N - 1);
  BOOST_TEST(Generate("ring", N, 0, 1).EdgeCount() == N);
  // knearest: robot i hears min(k, i - 1) followers; robots 1..k hear the leader.
  for (int k : {1, 3, 5}) {
    const Graph g = Generate("knearest", N, k, 1);
    int expected = 0, pinned = 0;
    for (int i = 1; i <= N; ++i) {
      expected += std::min(k, i - 1);
      pinned += g.g(i) > 0;
      BOOST_TEST(static_cast<int>(g.InNeighbours(i).size()) == std::min(k, i - 1));
    }
    BOOST_TEST(g.EdgeCount() == expected);
    BOOST_TEST(pinned == k);
  }
  BOOST_TEST(SameGraph(Generate("knearest", N, 1, 1), ChainTopology(N)));
  // tree: N - k follower edges, the leader's k children pinned.
  BOOST_TEST(Generate("tree", N, 3, 1).EdgeCount() == N - 3);
  // grid of width w: N - ceil(N / w) left edges and N - w upper edges.
  BOOST_TEST(Generate("grid", N, 15, 1).EdgeCount() == (N - 14) + (N - 15));
  BOOST_TEST(Generate("grid", 196, 0, 1).EdgeCount() == 2 * (196 - 14));  // default: a 14 x 14 square
  // random: a tree edge for each robot not pinned, plus k others each: O(N) edges.
  for (int k : {1, 3}) {
    const Graph g = Generate("random", N, k, 11);
    long expected = 0;
    for (int i = 1; i <= N; ++i) {
      const int tree = g.g(i) > 0 ? 0 : 1;
      expected += tree + k;
      BOOST_TEST(static_cast<int>(g.InNeighbours(i).size()) == tree + k);
    }
    BOOST_TEST(g.EdgeCount() == expected);
  }
  // A large k (the hashed membership test): still k distinct in-neighbours per robot.
  const Graph wide = Generate("random", 300, 40, 3);
  for (int i = 1; i <= 300; ++i) BOOST_TEST(wide.InNeighbours(i).size() == (wide.g(i) > 0 ? 40u : 41u));
  // Fewer candidates than k: every other follower.
  const Graph small = Generate("random", 3, 5, 1);
  for (int i = 1; i <= 3; ++i) BOOST_TEST(small.InNeighbours(i).size() == 2u);
}

BOOST_AUTO_TEST_CASE(drawn_weights) {
  Graph g = Generate("random", 100, 3, 2);
  const int edges = g.EdgeCount();
  DrawWeights(g, 9, {Distribution::Kind::kUniform, 0.5, 2.0});
  BOOST_TEST(g.EdgeCount() == edges);
  for (int i = 1; i <= 100; ++i) {
    for (const auto& nb : g.InNeighbours(i)) BOOST_TEST((nb.w >= 0.5 && nb.w <= 2.0));
    BOOST_TEST((g.g(i) == 0.0 || (g.g(i) >= 0.5 && g.g(i) <= 2.0)));
  }
}

BOOST_AUTO_TEST_CASE(generated_scenario_loads_and_writes_its_specification_back) {
  const std::string p = Generated("robots:\n  3: {mass: 4, offset: [-70, 0, 0, 0]}\n");
  const Scenario s = LoadNoGains(p);
  BOOST_TEST(s.followers() == 12);
  BOOST_TEST(s.robots.at(3).mass == 4.0);
  BOOST_TEST(s.robots.at(3).offset(0) == -70.0);
  BOOST_TEST(s.robots.at(3).x0(0) == -70.0);
  const auto masses = DrawMasses(12, 4, {Distribution::Kind::kUniform, 0.2, 10});
  BOOST_TEST(s.robots.at(5).mass == masses[4]);
  BOOST_TEST(s.robots.at(5).offset(0) == -100.0);
  BOOST_TEST(s.topology == "knearest");
  BOOST_TEST(s.graph.EdgeCount() == 0 + 1 + 2 + 3 * 9);
  const std::string yaml = ToYamlString(s);
  BOOST_TEST(yaml.find("agents:") != std::string::npos);
  BOOST_TEST(yaml.find("generator: knearest") != std::string::npos);
  BOOST_TEST(yaml.find("  5:") == std::string::npos, yaml);  // only the robot the file named
  BOOST_TEST(yaml.find("gains:") == std::string::npos);
  const Scenario back = LoadNoGains(Write("back.yaml", yaml));
  BOOST_TEST(ToYamlString(back) == yaml);
  BOOST_TEST(SameGraph(back.graph, s.graph));
  // The size is one key.
  const Scenario big = LoadNoGains(p, {"agents.n=150", "topology.generator=random"});
  BOOST_TEST(big.followers() == 150);
  BOOST_TEST(big.graph.HasSpanningTreeFromLeader());
  BOOST_TEST(big.robots.at(5).mass == masses[4]);
  // Per-robot keys reach generated robots.
  const Scenario per = LoadNoGains(p, {"lyapunov.gamma1.11=3", "law.phi.12=0.5"});
  BOOST_TEST(per.lyapunov.gamma1.at(11) == 3.0);
}

BOOST_AUTO_TEST_CASE(generated_scenario_errors) {
  const std::string p = Generated();
  ExpectError([&] { LoadNoGains(p, {"agents.n=0"}); }, {"agents.n", "1..10000000", "0"});
  ExpectError([&] { LoadNoGains(p, {"agents.mass.min=20"}); }, {"agents.mass.max", "min <= max"});
  ExpectError([&] { LoadNoGains(p, {"agents.mass.min=-1"}); }, {"agents.mass.min", "positive"});
  ExpectError([&] { LoadNoGains(p, {"agents.mass.distribution=normal"}); }, {"agents.mass.distribution", "loguniform"});
  ExpectError([&] { LoadNoGains(p, {"agents.generatr=x"}); }, {"agents.generatr", "did you mean 'agents.generator'"});
  ExpectError([&] { LoadNoGains(p, {"topology.k=0"}); }, {"topology.k", ">= 1"});
  // An int key beyond int's range is refused, never narrowed (4294967297 would become 1).
  ExpectError([&] { LoadNoGains(p, {"topology.k=4294967297"}); }, {"topology.k", "expected an integer in"});
  ExpectError([&] { LoadNoGains(p, {"topology.generator=fig3"}); }, {"topology.generator", "knearest"});
  ExpectError([&] { LoadNoGains(p, {"topology.generator=chain"}); }, {"topology.k", "takes no k"});
  ExpectError([&] { LoadNoGains(p, {"topology.weights={distribution: uniform, min: 2}"}); },
              {"topology.weights.max", "required"});
  ExpectError([&] { LoadNoGains(p, {"robots.13.mass=1"}); }, {"robots"});
  const std::string q = Write("noagents.yaml", "horizon: 10\n");
  ExpectError([&] { LoadNoGains(q); }, {"robots", "agents"});
  ExpectError([&] { LoadNoGains(q, {"agents={mass: 1}"}); }, {"agents.n", "required"});
  // A file:line:column for a key of the file.
  const std::string r = Write("bad.yaml", "horizon: 10\nagents:\n  n: 5\n  mass: {distribution: uniform, min: 3, max: 1}\n");
  ExpectError([&] { LoadNoGains(r); }, {r + ":4:", "agents.mass.max", "min <= max"});
  // Without gains: refused unless optional.
  ExpectError([&] { LoadScenario(p); }, {p + ":", "gains", "required"});
}

BOOST_AUTO_TEST_CASE(faults_placed_on_chosen_or_seeded_robots) {
  const std::string p = Generated(
      "faults:\n  noise_sigma: 0\n  signals: [{robot: 1, component: vx, window: [1, 2], constant: 1}]\n"
      "  placement:\n    - {count: 3, seed: 5, type: constant, window: [30, 50]}\n"
      "    - {robots: [4, 2], type: ramp, window: [30, 50]}\n"
      "    - {robots: [7], type: noisy, window: [40, 80], magnitude: 1}\n");
  const Scenario s = LoadNoGains(p);
  BOOST_TEST(s.faults.signals.size() == 1u + 2 * (3 + 2 + 1));
  const auto chosen = ChooseRobots(12, 3, 5);
  BOOST_TEST(s.faults.signals[1].robot == chosen[0]);
  BOOST_TEST(*s.faults.signals[1].constant == 2.0);  // the paper's a
  BOOST_TEST(s.faults.signals[2].component_index == 3);
  BOOST_TEST(*s.faults.signals[2].constant == -2.0);  // f_y = -a
  const FaultSpec& ramp = s.faults.signals[7];
  BOOST_TEST(ramp.robot == 2);
  BOOST_TEST(ramp.ramp->first == 0.1);
  BOOST_TEST(ramp.ramp->second == -3.0);  // 0.1 t - 2b
  BOOST_TEST(s.faults.signals[11].noise);
  BOOST_TEST(BuildFaults(s).signals().size() == s.faults.signals.size());
  // Written back as the placement, not its expansion.
  const std::string yaml = ToYamlString(s);
  BOOST_TEST(yaml.find("count: 3") != std::string::npos);
  const Scenario back = LoadNoGains(Write("back_faults.yaml", yaml));
  BOOST_TEST(back.faults.signals.size() == s.faults.signals.size());
  BOOST_TEST(ToYamlString(back) == yaml);
  ExpectError([&] { LoadNoGains(p, {"faults.placement=[{count: 13, type: constant, window: [1, 2]}]"}); },
              {"faults.placement[1].count", "1..12"});
  ExpectError([&] { LoadNoGains(p, {"faults.placement=[{robots: [1], count: 2, type: constant, window: [1, 2]}]"}); },
              {"faults.placement[1].count", "not both"});
  ExpectError([&] { LoadNoGains(p, {"faults.placement=[{robots: [1, 1], type: constant, window: [1, 2]}]"}); },
              {"faults.placement[1].robots", "distinct"});
  ExpectError([&] { LoadNoGains(p, {"faults.placement=[{robots: [1], type: drift, window: [1, 2]}]"}); },
              {"faults.placement[1].type", "noisy"});
  ExpectError([&] { LoadNoGains(p, {"faults.placement=[{robots: [1], type: constant}]"}); },
              {"faults.placement[1].window", "required"});
  ExpectError([&] { LoadNoGains(p, {"faults.placement=[{robots: [1], type: constant, window: [1, 2], slope: 1}]"}); },
              {"faults.placement[1].slope", "ramp"});
}

BOOST_AUTO_TEST_CASE(explicit_robots_keep_today_s_behaviour) {
  const std::string p = Write("plain.yaml", "robots:\n  1: {mass: 0.2}\n  2: {mass: 10}\ngains: " + kGains +
                                                "\ntopology: {generator: ring}\n");
  // The paper's gains file has five robots: two are refused by CompleteGains.
  ExpectError([&] { LoadScenario(p); }, {"gains for robot 3"});
  const Scenario s = LoadNoGains(Write("plain2.yaml", "robots:\n  1: {mass: 0.2}\n  2: {mass: 10}\n"
                                                      "topology: {generator: ring}\n"));
  BOOST_TEST(s.graph.EdgeCount() == 2);
  BOOST_TEST(ToYamlString(s).find("agents") == std::string::npos);
}
