// A platoon of N followers built in code, for tests and benchmarks at any size: 4-state agents
// (equation (3); line = true: its 2-state version along one axis, n = 2, m = 1) with seeded
// masses in [0.2, 10], gains from the Riccati equation
// A^T P + P A - 2 P B B^T P + I = 0 (K = -B^T P, Gamma = P B B^T P, the paper's convention),
// formation offsets d_i = [-2 i, 0, 0, 0], no faults, and one of two graphs:
//   kNearest: robot i hears its k nearest predecessors (the leader among them: g_i = 1);
//   kRandom:  a spanning tree rooted at the leader (i hears one of 0..i-1) plus k distinct
//             seeded in-neighbours among the other followers.
#pragma once

#include <algorithm>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "lib/network/network.h"
#include "solvers/linalg/riccati.h"

namespace concord::testing {

enum class GeneratedGraph { kNearest, kRandom };

inline Graph GenerateGraph(GeneratedGraph kind, int N, int k, std::uint64_t seed) {
  Graph g(N);
  std::mt19937_64 rng(seed);
  for (int i = 1; i <= N; ++i) {
    if (kind == GeneratedGraph::kNearest) {
      for (int j = std::max(0, i - k); j < i; ++j) {
        if (j == 0) g.SetPinning(i, 1.0);
        else g.SetEdge(i, j, 1.0);
      }
      continue;
    }
    const int parent = std::uniform_int_distribution<int>(0, i - 1)(rng);
    if (parent == 0) g.SetPinning(i, 1.0);
    else g.SetEdge(i, parent, 1.0);
    const int extra = std::min(k, N - 1);
    std::uniform_int_distribution<int> pick(1, N);
    for (int added = 0; added < extra;) {
      const int j = pick(rng);
      if (j == i || g.a(i, j) > 0.0) continue;
      g.SetEdge(i, j, 0.5 + 0.5 * std::uniform_real_distribution<double>(0.0, 1.0)(rng));
      ++added;
    }
  }
  return g;
}

// p' = v, mass v' = -v + u on a line.
inline Agent LineAgent(int id, double mass) {
  Agent a;
  a.id = id;
  a.mass = mass;
  a.A = Eigen::MatrixXd::Zero(2, 2);
  a.A(0, 1) = 1.0;
  a.A(1, 1) = -1.0 / mass;
  a.B = Eigen::MatrixXd::Zero(2, 1);
  a.B(1, 0) = 1.0 / mass;
  a.x0 = Eigen::VectorXd::Zero(2);
  a.offset = Eigen::VectorXd::Zero(2);
  a.px_index = 0;
  a.vx_index = 1;
  return a;
}

inline Platoon GeneratePlatoon(int N, GeneratedGraph kind, std::uint64_t seed = 1, int k = 3, bool line = false) {
  Platoon p;
  p.leader = line ? LineAgent(0, 0.1) : DoubleIntegratorAgent(0, 0.1);
  p.leader_u = Eigen::VectorXd::Zero(p.leader.m());
  p.leader_u(0) = 1.0;
  p.graph = GenerateGraph(kind, N, k, seed);
  p.gains.source = "generated";
  std::mt19937_64 rng(seed + 1000);
  std::uniform_real_distribution<double> mass(0.2, 10.0);
  const int n = p.leader.n(), m = p.leader.m();
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n), R = 0.5 * Eigen::MatrixXd::Identity(m, m);
  for (int i = 1; i <= N; ++i) {
    Agent a = line ? LineAgent(i, mass(rng)) : DoubleIntegratorAgent(i, mass(rng));
    a.offset = Eigen::VectorXd::Zero(n);
    a.offset(0) = -2.0 * i;
    a.x0 = a.offset;
    const linalg::CareResult care = linalg::care(a.A, a.B, Q, R);
    if (care.status != linalg::CareStatus::kOk) throw std::runtime_error("GeneratePlatoon: CARE failed");
    AgentGains gains;
    gains.P = care.x;
    gains.K = GainK(gains.P, a.B, "paper");
    gains.Gamma = GainGamma(gains.P, a.B, "paper");
    p.gains.robots[i] = gains;
    p.followers.push_back(a);
  }
  return p;
}

}  // namespace concord::testing
