// concord against an independent implementation of the same closed loop: bench/peers/
// scipy_network.py (NumPy/SciPy DOP853), on the paper's network and on a three-robot network with
// a weighted edge, both without faults. The peer is also bench_scale's opponent, so this test is
// what makes its figures comparable.
#define BOOST_TEST_MODULE scipy_peer
#include <boost/test/unit_test.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "bench/peers/network_json.h"
#include "lib/network/simulation.h"
#include "lib/scenario/scenario.h"
#include "tests/common/concord_cli.h"

namespace fs = std::filesystem;

namespace {

nlohmann::json RunPeer(const std::string& network) {
  const std::string cmd = "/usr/bin/python3 " + std::string(CONCORD_SOURCE_DIR) +
                          "/bench/peers/scipy_network.py " + network + " --rtol 1e-11 --atol 1e-13";
  std::FILE* pipe = popen(cmd.c_str(), "r");
  BOOST_REQUIRE(pipe);
  std::string text;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) text += buf;
  BOOST_REQUIRE_EQUAL(pclose(pipe), 0);
  return nlohmann::json::parse(text);
}

void Agree(const std::string& scenario, const std::string& gains) {
  const fs::path dir = concord_test::SuiteDir("scipy_peer");
  fs::create_directories(dir);
  const std::vector<std::string> sets = {"faults.enabled=false", "law.name=proposed", "integrator.rtol=1e-11",
                                         "integrator.atol=1e-13", "horizon=40"};
  const concord::Scenario s = concord::LoadScenario(scenario, sets, gains);
  const fs::path network = dir / (fs::path(scenario).stem().string() + ".json");
  concord::bench::WriteNetworkJson(s, network.string());
  const concord::SimulationResult r = concord::Simulate(s);
  BOOST_REQUIRE(r.ok());
  const nlohmann::json peer = RunPeer(network.string());
  BOOST_REQUIRE_EQUAL(peer.at("status"), "ok");
  const auto& ise = peer.at("ise");
  BOOST_REQUIRE_EQUAL(ise.size(), r.robots.size());
  for (std::size_t i = 0; i < r.robots.size(); ++i) {
    BOOST_TEST_CONTEXT(scenario << ", robot " << i + 1) {
      BOOST_TEST(r.robots[i].ise > 0.0);
      BOOST_TEST(ise[i].get<double>() == r.robots[i].ise, boost::test_tools::tolerance(1e-8));
    }
  }
  fs::remove_all(dir);
}

}  // namespace

BOOST_AUTO_TEST_CASE(paper_network_without_faults) {
  Agree(concord_test::kPaper, "");
}

BOOST_AUTO_TEST_CASE(weighted_three_robots) {
  Agree(std::string(CONCORD_SOURCE_DIR) + "/data/scenarios/three_robots.yaml", "");
}
