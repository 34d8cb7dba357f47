// Network algebra at scale: the r (L + G) >= I readings, the norm of step (14) and per-robot
// synthesis (care, proof min-trace, qmin 1) on a k = 3 nearest-predecessor platoon and a random
// digraph (spanning tree from the leader + 3 uniform in-neighbours), N = 1,000 and 10,000 (or the
// sizes given). Prints N, wall times and the peak resident memory; asserts nothing.
//   bench_network_algebra [N ...] [--jobs K]
#include <sys/resource.h>

#include <chrono>
#include <cstring>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lib/model/graph_matrices.h"
#include "lib/theorem1/eq14_step_norm.h"
#include "lib/theorem1/r_lg.h"
#include "synthesis/batch.h"

namespace {

using Clock = std::chrono::steady_clock;
using concord::Graph;
using concord::SparseMatrix;

double Seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double PeakMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

Graph Platoon(int n, int k) {
  Graph g(n);
  g.SetPinning(1, 1.0);
  for (int i = 2; i <= n; ++i)
    for (int j = std::max(1, i - k); j < i; ++j) g.SetEdge(i, j, 1.0);
  return g;
}

Graph RandomDigraph(int n, int k, unsigned seed) {
  std::mt19937_64 gen(seed);
  Graph g(n);
  for (int i = 1; i <= n; ++i) {
    const int parent = std::uniform_int_distribution<int>(0, i - 1)(gen);
    if (parent == 0) g.SetPinning(i, 1.0);
    else g.SetEdge(i, parent, 1.0);
    for (int added = 0; added < k;) {
      const int j = std::uniform_int_distribution<int>(1, n)(gen);
      if (j != i && g.a(i, j) == 0.0) g.SetEdge(i, j, 1.0), ++added;
    }
  }
  return g;
}

void Readings(const std::string& name, const Graph& g) {
  auto t0 = Clock::now();
  const auto e = concord::EigenvalueReading(g);
  const double te = Seconds(t0);
  t0 = Clock::now();
  const auto s = concord::SymmetricPartReading(g);
  const double ts = Seconds(t0);
  const SparseMatrix H = SparseH(g), Ht = H.transpose();
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  Eigen::VectorXd cw(g.size()), cg(g.size()), warm;
  for (int i = 0; i < g.size(); ++i) cw(i) = u(gen), cg(i) = u(gen) - 1.0;
  t0 = Clock::now();
  const auto cold = concord::Step14NormSparse(cw, cg, H, Ht, &warm);
  const double tc = Seconds(t0);
  cw *= 1.001;
  t0 = Clock::now();
  const auto hot = concord::Step14NormSparse(cw, cg, H, Ht, &warm);
  const double tw = Seconds(t0);
  std::cout << fmt::format(
      "{:<9} N {:>6}  eigenvalue reading {:.6g} ({} blocks, largest {}, {}) {:.3f} s | symmetric part {:.6g} ({}, "
      "{} products, {}) {:.3f} s | step (14) norm {:.6g}: {:.3f} s cold ({} products), {:.4f} s warm ({}) | peak {:.0f} MiB\n",
      name, g.size(), e.lambda, e.blocks, e.largest_block, e.certified ? "certified" : "NOT certified", te, s.lambda,
      concord::linalg::ToString(s.at_min.method), s.products, s.certified ? "certified" : "NOT certified", ts,
      cold.value, tc, cold.products, tw, hot.products, PeakMiB());
}

void Synthesis(int n, int jobs) {
  std::mt19937 gen(2);
  std::uniform_real_distribution<double> logm(std::log(0.2), std::log(10.0));
  std::vector<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> agents(n);
  std::vector<concord::synthesis::AgentProblem> problems;
  for (int i = 0; i < n; ++i) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 2);
    A(0, 2) = A(1, 3) = 1.0;
    B(2, 0) = B(3, 1) = 1.0 / std::exp(logm(gen));
    agents[i] = {A, B};
  }
  for (int i = 0; i < n; ++i) problems.push_back({i + 1, &agents[i].first, &agents[i].second});
  concord::synthesis::SynthOptions o;
  o.form = concord::synthesis::Form::kProof;
  o.objective = concord::synthesis::Objective::kMinTrace;
  o.backend = "care";
  for (int k : {1, jobs}) {
    concord::synthesis::BatchStatistics st;
    const auto t0 = Clock::now();
    concord::synthesis::SynthesizeAgents(problems, o, {"care"}, k, &st);
    std::cout << fmt::format("synthesis N {:>6} care proof min-trace, {} distinct agents, --jobs {}: {:.3f} s | peak {:.0f} MiB\n",
                             n, st.distinct, st.jobs, Seconds(t0), PeakMiB());
    if (jobs == 1) break;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes;
  int jobs = 2;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--jobs") == 0 && k + 1 < argc) jobs = std::atoi(argv[++k]);
    else sizes.push_back(std::atoi(argv[k]));
  }
  if (sizes.empty()) sizes = {1000, 10000};
  for (int n : sizes) {
    Readings("platoon3", Platoon(n, 3));
    Readings("random", RandomDigraph(n, 3, 7));
    Synthesis(n, jobs);
  }
  return 0;
}
