// Generated networks (docs/generated.md): topologies for any number of followers, seeded draws of
// masses, edge weights and robot subsets. Every draw is a pure function of (seed, robot, ...)
// through a counter-based hash, so a result never depends on call order, and robot i's draw does
// not depend on the number of robots (growing n keeps the first robots as they were).
// Everything here is O(N + edges) in time and memory: no dense N x N matrix.
#pragma once

#include <cstdint>
#include <vector>

#include "lib/model/graph.h"

namespace concord {

// A uniform number in [0, 1) from (seed, a, b): splitmix64's finaliser over the mixed words.
double SeededUniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b);

// A distribution of a positive parameter (masses, edge weights) on [min, max].
struct Distribution {
  enum class Kind { kUniform, kLogUniform };
  Kind kind = Kind::kUniform;
  double min = 1.0, max = 1.0;
  // u in [0, 1): min + (max - min) u, or exp(log min + (log max - log min) u); exactly min when
  // min == max.
  double At(double u) const;
};
const char* ToString(Distribution::Kind k);

// Robot i's mass for i = 1..n: dist.At(SeededUniform(seed, i, 0)).
std::vector<double> DrawMasses(int n, std::uint64_t seed, const Distribution& dist);

// k distinct robots of 1..n, chosen uniformly (Floyd's sampling), increasing; k <= n.
std::vector<int> ChooseRobots(int n, int k, std::uint64_t seed);

// Robot i hears its k nearest predecessors i-1, ..., i-k; predecessor 0 is the leader (pinning
// g_i = 1). k = 1 is the chain. Edges: about N k.
Graph KNearestTopology(int followers, int k);
// A spanning tree rooted at the leader (robot i hears a parent drawn uniformly from 0..i-1,
// 0: pinned), plus k distinct in-neighbours per robot drawn uniformly from the other followers
// (fewer when there are not that many). Edges grow as N (k + 1).
Graph SparseRandomTopology(int followers, int k, std::uint64_t seed);
// A complete k-ary tree rooted at the leader: in the order 0 (leader), 1, ..., N, robot i hears
// robot (i - 1) / k (0: pinned); the leader has k children.
Graph TreeTopology(int followers, int k);
// Robots row by row on a grid of `width` columns: robot i hears its left and upper neighbours;
// robot 1 (the corner) is pinned. A spanning tree from the leader for any N.
Graph GridTopology(int followers, int width);

// Every edge weight a_ij (and pinning g_i > 0) replaced by dist.At(SeededUniform(seed, i, j))
// (j = 0 for the pinning). O(edges).
void DrawWeights(Graph& g, std::uint64_t seed, const Distribution& dist);

}  // namespace concord
