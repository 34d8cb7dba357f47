// Promises of the README that no other test held, each checked against a computation of its own:
// `isolation.signal: u` withdraws a robot when ||u_i|| reaches its threshold (read here from the
// trajectory), and a sweep's `gains: resynthesise` runs each point with the gains `concord synth`
// designs for that point (the same point rerun by hand: synth, then simulate --gains).
#define BOOST_TEST_MODULE readme_promises
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "lib/network/simulation.h"
#include "lib/scenario/scenario.h"
#include "../common/concord_cli.h"

using namespace concord;
using concord_test::kPaper;
using concord_test::Run;
using concord_test::Slurp;
namespace fs = std::filesystem;

BOOST_AUTO_TEST_CASE(isolation_on_u_withdraws_when_the_norm_of_u_reaches_the_threshold) {
  // README: isolation.signal u monitors ||u_i||, threshold 50 by default.
  const std::vector<std::string> common = {"horizon=40", "isolation.enabled=true", "faults.robot_scale.2=10"};
  std::vector<std::string> on_u = common;
  on_u.push_back("isolation.signal=u");
  const Scenario s = LoadScenario(kPaper, on_u);
  BOOST_TEST(s.isolation.threshold.at(2) == 50.0);
  const SimulationResult r = Simulate(s);
  BOOST_REQUIRE(r.ok());
  BOOST_REQUIRE(!r.events.isolations.empty());
  const IsolationRecord& iso = r.events.isolations.front();
  BOOST_TEST(iso.robot == 2);
  BOOST_TEST(std::abs(iso.signal - 50.0) <= 1e-6, iso.signal);
  // before the withdrawal ||u_2|| stays below 50 on every output sample after isolation armed;
  // the last sample before it is close to 50 (|u| moves by less than 1 in 0.01 s here)
  const Trajectory& T = r.trajectory;
  BOOST_REQUIRE(r.events.armed_at.has_value());
  double last = 0.0, peak = 0.0;
  for (std::size_t k = 0; k < T.t.size() && T.t[k] < iso.t; ++k) {
    const double u = std::hypot(T.U(k, 2), T.U(k, 3));
    if (T.t[k] >= *r.events.armed_at) peak = std::max(peak, u);
    last = u;
  }
  BOOST_TEST(peak < 50.0, peak);
  BOOST_TEST(last > 49.0, last);
  // on vx the same run withdraws robot 2 at another time (the option is used, not ignored)
  const SimulationResult v = Simulate(LoadScenario(kPaper, common));
  BOOST_REQUIRE(!v.events.isolations.empty());
  BOOST_TEST(std::abs(v.events.isolations.front().t - iso.t) > 0.01);
}

BOOST_AUTO_TEST_CASE(a_resynthesised_sweep_point_is_synth_then_simulate) {
  const fs::path dir = concord_test::FreshSuiteDir("readme_promises");
  auto spec = [&](const std::string& name, const std::string& gains) {
    const fs::path p = dir / (name + ".yaml");
    std::ofstream(p) << "base: " << kPaper << "\nlaws: [proposed]\ngains: " << gains
                     << "\nsynthesis: {form: proof, objective: min-trace, qmin: 1, backend: ipopt}\n"
                        "set: {faults.noise_sigma: 0, horizon: 10}\naxes:\n  - {key: robots.2.mass, values: [20]}\n";
    return p.string();
  };
  auto shell = [&](const std::string& cmd) { return concord_test::Shell("readme_promises", cmd); };
  const std::string c = concord_test::kConcord;
  Run r = shell(c + " sweep " + spec("resynth", "resynthesise") + " --out " + (dir / "resynth").string() + " --no-plots");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  r = shell(c + " sweep " + spec("fixed", "fixed") + " --out " + (dir / "fixed").string() + " --no-plots");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  r = shell(c + " synth " + kPaper + " --out " + (dir / "synth").string() +
            " --form proof --objective min-trace --qmin 1 --backend ipopt --set robots.2.mass=20");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  r = shell(c + " simulate " + kPaper + " --gains " + (dir / "synth/gains.yaml").string() + " --out " +
            (dir / "sim").string() + " --no-plots --set robots.2.mass=20 --set faults.noise_sigma=0 --set horizon=10");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  const auto resynth = concord_test::ReadCsv(dir / "resynth/results.csv"), fixed = concord_test::ReadCsv(dir / "fixed/results.csv");
  BOOST_REQUIRE(resynth.size() == 1u);
  BOOST_REQUIRE(fixed.size() == 1u);
  BOOST_TEST(resynth[0].at("status") == "ok");
  const auto m = nlohmann::json::parse(Slurp(dir / "sim/metrics.json"));
  for (int i = 1; i <= 5; ++i) {
    const double by_hand = m["robots"][i - 1]["ise"].get<double>();
    const double swept = std::stod(resynth[0].at("ise_" + std::to_string(i)));
    BOOST_TEST(std::abs(swept - by_hand) <= 1e-9 * std::abs(by_hand), "robot " << i << ": " << swept << " vs " << by_hand);
  }
  // and the fixed gains give another run (resynthesise is not ignored)
  BOOST_TEST(std::abs(std::stod(fixed[0].at("ise_2")) - std::stod(resynth[0].at("ise_2"))) >
             1e-6 * std::abs(std::stod(resynth[0].at("ise_2"))));
}
