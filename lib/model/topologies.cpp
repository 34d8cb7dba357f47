#include "lib/model/topologies.h"

namespace concord {

void RegisterBuiltinTopologies(Registry<TopologyPlugin>& t) {
  t.Add({"chain", "leader -> 1 -> 2 -> ... -> N", 0, false, [](int N, std::uint64_t) { return ChainTopology(N); }});
  t.Add({"ring", "the chain closed: robot 1 also hears robot N", 0, false,
         [](int N, std::uint64_t) { return RingTopology(N); }});
  t.Add({"random", "seeded (random:SEED): a spanning tree from the leader plus each ordered pair with p = 1/4", 0,
         true, [](int N, std::uint64_t seed) { return RandomTopology(N, seed); }});
  t.Add({"fig3", "the paper's Fig. 3, read as the chain of five followers", 5, false,
         [](int, std::uint64_t) { return Fig3Topology(); }});
  t.Add({"fig14", "the paper's Fig. 14: Fig. 3 plus robot 3 hearing robot 1", 5, false,
         [](int, std::uint64_t) { return Fig14Topology(); }});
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
