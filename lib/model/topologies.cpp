#include "lib/model/topologies.h"

#include <algorithm>
#include <cmath>

#include "lib/model/generators.h"

namespace concord {

namespace {

// The grid's default width: the smallest w with w * w >= N.
int SquareWidth(int followers) {
  int w = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(followers))));
  while (w * w < followers) ++w;
  return w;
}

int KOr(const TopologyParams& p, int fallback) { return p.k > 0 ? p.k : fallback; }

std::uint64_t KOr(std::uint64_t k, std::uint64_t fallback) { return k > 0 ? k : fallback; }

// Robot i hears its min(k, i) predecessors, the leader among them for i <= k (counted too).
std::uint64_t KNearestEdges(std::uint64_t n, std::uint64_t k) {
  return k >= n ? n * (n + 1) / 2 : k * (k + 1) / 2 + (n - k) * k;
}

}  // namespace

void RegisterBuiltinTopologies(Registry<TopologyPlugin>& t) {
  t.Add({.name = "chain",
         .summary = "leader -> 1 -> 2 -> ... -> N",
         .make = [](int N, std::uint64_t) { return ChainTopology(N); },
         .generate = [](int N, const TopologyParams&) { return ChainTopology(N); },
         .edges = [](std::uint64_t n, std::uint64_t) { return n ? n - 1 : 0; }});
  t.Add({.name = "ring",
         .summary = "the chain closed: robot 1 also hears robot N",
         .make = [](int N, std::uint64_t) { return RingTopology(N); },
         .generate = [](int N, const TopologyParams&) { return RingTopology(N); },
         .edges = [](std::uint64_t n, std::uint64_t) { return n; }});
  t.Add({.name = "random",
         .summary = "seeded (random:SEED): a spanning tree from the leader plus each ordered pair with p = 1/4; "
                    "as a generator: the tree plus k (default 3) seeded in-neighbours per robot",
         .seeded = true,
         .make = [](int N, std::uint64_t seed) { return RandomTopology(N, seed); },
         .generate = [](int N, const TopologyParams& p) { return SparseRandomTopology(N, KOr(p, 3), p.seed); },
         .takes_k = true,
         .default_k = 3,
         .uses_seed = true,
         // a parent per robot and min(k, N - 2) more
         .edges = [](std::uint64_t n, std::uint64_t k) { return n * (1 + std::min(KOr(k, 3), n >= 2 ? n - 2 : 0)); }});
  t.Add({.name = "knearest",
         .summary = "robot i hears its k (default 3) nearest predecessors i-1..i-k (0: the leader)",
         .make = [](int N, std::uint64_t) { return KNearestTopology(N, 3); },
         .generate = [](int N, const TopologyParams& p) { return KNearestTopology(N, KOr(p, 3)); },
         .takes_k = true,
         .default_k = 3,
         .edges = [](std::uint64_t n, std::uint64_t k) { return KNearestEdges(n, KOr(k, 3)); }});
  t.Add({.name = "tree",
         .summary = "a k-ary tree (default k = 2) rooted at the leader: robot i hears robot (i - 1) / k",
         .make = [](int N, std::uint64_t) { return TreeTopology(N, 2); },
         .generate = [](int N, const TopologyParams& p) { return TreeTopology(N, KOr(p, 2)); },
         .takes_k = true,
         .default_k = 2,
         .edges = [](std::uint64_t n, std::uint64_t) { return n ? n - 1 : 0; }});
  t.Add({.name = "grid",
         .summary = "rows of k robots (default: a square), each hearing its left and upper neighbours; robot 1 pinned",
         .make = [](int N, std::uint64_t) { return GridTopology(N, SquareWidth(N)); },
         .generate = [](int N, const TopologyParams& p) { return GridTopology(N, KOr(p, SquareWidth(N))); },
         .takes_k = true,
         .edges = [](std::uint64_t n, std::uint64_t) { return 2 * n; }});  // a left and an upper neighbour
  t.Add({.name = "fig3",
         .summary = "the paper's Fig. 3, read as the chain of five followers",
         .followers = 5,
         .make = [](int, std::uint64_t) { return Fig3Topology(); }});
  t.Add({.name = "fig14",
         .summary = "the paper's Fig. 14: Fig. 3 plus robot 3 hearing robot 1",
         .followers = 5,
         .make = [](int, std::uint64_t) { return Fig14Topology(); }});
}

Registry<TopologyPlugin>& Topologies() {
  static Registry<TopologyPlugin>& registry = *[] {
    auto* r = new Registry<TopologyPlugin>("topology");  // never destroyed: outlives static teardown
    RegisterBuiltinTopologies(*r);
    return r;
  }();
  return registry;
}

}  // namespace concord
