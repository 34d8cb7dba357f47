#include "lib/model/generators.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "solvers/common/errors.h"

namespace concord {

namespace {

std::uint64_t Mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A uniform integer in 0..m-1 (m >= 1).
int UniformIndex(std::uint64_t seed, std::uint64_t a, std::uint64_t b, int m) {
  return std::min(m - 1, static_cast<int>(SeededUniform(seed, a, b) * m));
}

// Pinned to the leader, or hearing robot j.
void Hear(Graph& g, int i, int j) {
  if (j == 0) g.SetPinning(i, 1.0);
  else g.SetEdge(i, j, 1.0);
}

void CheckArguments(int followers, int k, const char* what) {
  if (followers < 0 || k < 1)
    throw InputError("topology", "", std::string(what) + ": expected followers >= 0 and k >= 1");
}

}  // namespace

double SeededUniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  // Each word mixed before the next joins, so (a, b) and (b, a) differ.
  const std::uint64_t x = Mix(Mix(Mix(seed) ^ a) ^ (b * 0xC2B2AE3D27D4EB4Full));
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

double Distribution::At(double u) const {
  if (min == max) return min;
  if (kind == Kind::kLogUniform) return std::exp(std::log(min) + (std::log(max) - std::log(min)) * u);
  return min + (max - min) * u;
}

const char* ToString(Distribution::Kind k) { return k == Distribution::Kind::kLogUniform ? "loguniform" : "uniform"; }

std::vector<double> DrawMasses(int n, std::uint64_t seed, const Distribution& dist) {
  std::vector<double> m(std::max(n, 0));
  for (int i = 1; i <= n; ++i) m[i - 1] = dist.At(SeededUniform(seed, i, 0));
  return m;
}

std::vector<int> ChooseRobots(int n, int k, std::uint64_t seed) {
  CONCORD_THROW_UNLESS(k >= 0 && k <= n, "ChooseRobots: k outside 0..n");
  // Floyd: for j = n-k+1..n take a uniform t in 1..j, or j itself when t is taken already.
  std::vector<int> chosen;
  chosen.reserve(k);
  std::vector<char> taken(n + 1, 0);
  for (int j = n - k + 1; j <= n; ++j) {
    const int t = 1 + UniformIndex(seed, j, 1, j);
    const int pick = taken[t] ? j : t;
    taken[pick] = 1;
    chosen.push_back(pick);
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

Graph KNearestTopology(int followers, int k) {
  CheckArguments(followers, k, "knearest");
  Graph g(followers);
  for (int i = 1; i <= followers; ++i)
    for (int j = std::max(0, i - k); j < i; ++j) Hear(g, i, j);
  return g;
}

Graph SparseRandomTopology(int followers, int k, std::uint64_t seed) {
  CheckArguments(followers, k, "random");
  Graph g(followers);
  for (int i = 1; i <= followers; ++i) {
    const int parent = UniformIndex(seed, i, 0, i);  // 0..i-1
    Hear(g, i, parent);
    // The candidates are 1..N without i and the parent; index t of them maps to a robot by
    // stepping over the excluded ids in increasing order.
    const int lo = std::min(i, parent), hi = std::max(i, parent);
    const bool two = parent > 0;
    const int m = followers - 1 - (two ? 1 : 0);
    const int take = std::min(k, m);
    std::vector<int> picked;  // candidate indices 0..m-1, Floyd's sampling
    std::unordered_set<int> seen;  // large k only: for a few, a linear search is cheaper
    auto taken = [&](int t) {
      return take > 32 ? seen.count(t) > 0 : std::find(picked.begin(), picked.end(), t) != picked.end();
    };
    for (int j = m - take; j < m; ++j) {
      const int t = UniformIndex(seed, i, 1 + j, j + 1);
      picked.push_back(taken(t) ? j : t);
      if (take > 32) seen.insert(picked.back());
    }
    for (int t : picked) {
      int r = t + 1;
      if (two && r >= lo) ++r;
      if (r >= (two ? hi : i)) ++r;
      g.SetEdge(i, r, 1.0);
    }
  }
  return g;
}

Graph TreeTopology(int followers, int k) {
  CheckArguments(followers, k, "tree");
  Graph g(followers);
  for (int i = 1; i <= followers; ++i) Hear(g, i, (i - 1) / k);
  return g;
}

Graph GridTopology(int followers, int width) {
  CheckArguments(followers, width, "grid");
  Graph g(followers);
  if (followers >= 1) g.SetPinning(1, 1.0);
  for (int i = 2; i <= followers; ++i) {
    const int col = (i - 1) % width;
    if (col > 0) g.SetEdge(i, i - 1, 1.0);
    if (i > width) g.SetEdge(i, i - width, 1.0);
  }
  return g;
}

void DrawWeights(Graph& g, std::uint64_t seed, const Distribution& dist) {
  for (int i = 1; i <= g.size(); ++i) {
    const std::vector<Graph::Neighbour> in = g.InNeighbours(i);  // a copy: SetEdge rewrites the row
    for (const auto& nb : in) g.SetEdge(i, nb.j, dist.At(SeededUniform(seed, i, nb.j)));
    if (g.g(i) > 0) g.SetPinning(i, dist.At(SeededUniform(seed, i, 0)));
  }
}

}  // namespace concord
