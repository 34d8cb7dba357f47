// concord verify on the paper scenario, report included: wall time (median of runs). Goal: < 5 s
// on one core. Prints the figure; asserts nothing.
//
// bench_verify --scale N [--topology random|knearest] [--horizon T]: verify's checks at scale on
// data/scenarios/platoon.yaml with agents.n = N, from one simulation, in CPU time (the machine is
// shared): the static checks with the attained supremum of (8) against max-qmin (Ipopt) on a
// sample of robots, and (20) + step (14) on every output sample with the loose first estimates
// against every norm to the strict Ritz tolerance (what verify did before).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "lib/theorem1/eq20_bound.h"
#include "solvers/linalg/sparse_spectra.h"
#include "studies/commands/commands.h"
#include "studies/common/load_scenario.h"
#include "studies/verify/checks/eq08_lmi.h"
#include "studies/verify/checks/eq20_bound.h"
#include "studies/verify/conditions.h"

namespace {

double Cpu() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

int Paper() {
  namespace fs = std::filesystem;
  concord::VerifyOptions o;
  o.scenario = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";
  o.out = (fs::temp_directory_path() / "concord_bench_verify").string();
  o.force = true;
  std::vector<double> walls;
  for (int k = 0; k < 5; ++k) {
    std::ostringstream sink;  // the command's table is not the point here
    auto* old = std::cout.rdbuf(sink.rdbuf());
    const auto t0 = std::chrono::steady_clock::now();
    concord::RunVerify(o);
    walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::cout.rdbuf(old);
  }
  std::sort(walls.begin(), walls.end());
  std::printf("concord verify, paper scenario (100 s, noise on), report.json + report.html: median %.3f s "
              "(min %.3f, max %.3f) over %zu runs; goal < 5 s: %s\n",
              walls[walls.size() / 2], walls.front(), walls.back(), walls.size(),
              walls[walls.size() / 2] < 5.0 ? "met" : "NOT met");
  return 0;
}

int Scale(int n, const std::string& topology, const std::string& horizon) {
  using namespace concord;
  const Scenario s = LoadCommandScenario(std::string(CONCORD_SOURCE_DIR) + "/data/scenarios/platoon.yaml",
                                         {"agents.n=" + std::to_string(n), "topology.generator=" + topology,
                                          "horizon=" + horizon});
  double t0 = Cpu();
  const auto checks = StaticConditions(s);
  const double static_cpu = Cpu() - t0;
  const int sample = std::min(n, 20);
  t0 = Cpu();
  for (int i = 1; i <= sample; ++i) Form8SupremumBySolver(s.robots.at(i), i);
  const double ipopt_each = (Cpu() - t0) / sample;
  std::printf("N = %d %s: static checks (%zu rows) %.2f s CPU with the attained supremum; max-qmin (Ipopt) "
              "%.1f ms CPU per robot over %d robots, %.1f s for %d distinct robots\n",
              n, topology.c_str(), checks.size(), static_cpu, 1e3 * ipopt_each, sample, ipopt_each * n, n);
  t0 = Cpu();
  const SimulationResult r = Simulate(s);
  std::printf("  simulation: %.2f s CPU, %ld right-hand sides, %ld steps, %s\n", Cpu() - t0,
              r.integration.stats.rhs_evals, r.integration.stats.steps, r.ok() ? "ok" : "failed");
  const double qbar = ProofQbarMin(s);
  for (double tol : {linalg::kRitzTolerance, kBoundLooseTolerance}) {
    t0 = Cpu();
    const BoundSeries b = BoundAlong(s, r, qbar, kDenseBoundUpTo, tol);
    const double cpu = Cpu() - t0;
    std::printf("  (20) + (14), loose tolerance %.0e: %.2f s CPU over %zu samples (%.1f ms each), %.1f products "
                "a sample; certified %zu + %zu, strict Lanczos %zu + %zu\n",
                tol, cpu, b.t.size(), 1e3 * cpu / std::max<std::size_t>(1, b.t.size()),
                static_cast<double>(b.products) / std::max<std::size_t>(1, b.t.size()), b.r_certified,
                b.step14_certified, b.r_refined, b.step14_refined);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int n = 0;
  std::string topology = "random", horizon = "10";
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string a = argv[k];
    if (a == "--scale") n = std::stoi(argv[k + 1]);
    else if (a == "--topology") topology = argv[k + 1];
    else if (a == "--horizon") horizon = argv[k + 1];
  }
  return n > 0 ? Scale(n, topology, horizon) : Paper();
}
