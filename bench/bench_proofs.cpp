// Proofs at scale (issue 12): every definiteness claim among Theorem 1's static conditions of an
// N-robot network — P_i > 0, (8) below 0 under both forms, lambda_min(Q) > 2 under both, and
// r (L + G) - I >= 0 under the symmetric-part reading — proven as verify proves them, with the
// wall and CPU time. Goal: N = 1,000 in under 10 s. Prints the figures; asserts nothing.
//
// bench_proofs [N] [topology]   (default 1000 knearest; data/scenarios/platoon.yaml)
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <string>

#include "lib/theorem1/exact_conditions.h"
#include "lib/theorem1/r_lg.h"
#include "solvers/common/errors.h"
#include "studies/common/load_scenario.h"

namespace {

int Run(int argc, char** argv) {
  using namespace concord;
  const int n = argc > 1 ? std::stoi(argv[1]) : 1000;
  const std::string topology = argc > 2 ? argv[2] : "knearest";
  const Scenario s = LoadCommandScenario(std::string(CONCORD_SOURCE_DIR) + "/data/scenarios/platoon.yaml",
                                         {"agents.n=" + std::to_string(n), "topology.generator=" + topology});
  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  std::map<std::string, int> counts;  // "method verdict" -> claims
  auto count = [&](const verified::Proof& p) {
    ++counts[std::string(verified::ToString(p.method)) + " " + verified::ToString(p.verdict)];
  };
  for (const auto& [i, a] : s.robots) {
    const Eigen::MatrixXd& P = s.gains.robots.at(i).P;
    const auto A = ExactA(a), B = ExactB(a);
    count(ProvePPositiveDefinite(P));
    for (const Eq8Form f : {Eq8Form::kPrinted, Eq8Form::kProof}) {
      count(ProveConditionBelow(f, A, B, P, {}, 0.0));
      count(ProveConditionBelow(f, A, B, P, {}, 2.0));
    }
  }
  const double robots_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double r = s.law.Robots("r").all;
  const auto net = ProveRLgSymmetricPart(s.graph, r, SymmetricPartReading(s.graph).lambda);
  count(net);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  std::printf("proofs of the static conditions, %d robots (%s): %.3f s wall (%.3f s CPU); robots' 4 x 4 claims "
              "%.3f s, network %d x %d %.3f s\n",
              n, topology.c_str(), wall, cpu, robots_s, s.graph.size(), s.graph.size(), wall - robots_s);
  for (const auto& [k, c] : counts) std::printf("  %-26s %d\n", k.c_str(), c);
  std::printf("  network: %s (%s)\n", verified::ToString(net.verdict), net.why.c_str());
  std::printf("goal (N = 1,000 in under 10 s): %s\n", n >= 1000 && wall < 10.0 ? "met" : (n < 1000 ? "n/a" : "NOT met"));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_proofs: %s\n", e.what());
    return concord::ExitCode(e);
  }
}
