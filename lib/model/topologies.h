// The topology registry: a named graph generator for any number of followers (chain, ring, random)
// or a fixed graph of the paper (fig3, fig14). `topology: NAME` in a scenario, `random:SEED` for a
// seeded one. Built-ins are registered when Topologies() is first used.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "lib/model/graph.h"
#include "solvers/common/registry.h"

namespace concord {

struct TopologyPlugin {
  std::string name;
  std::string summary;
  int followers = 0;    // > 0: a fixed graph of that many followers; 0: any number
  bool seeded = false;  // takes NAME:SEED
  std::function<Graph(int followers, std::uint64_t seed)> make;
};

Registry<TopologyPlugin>& Topologies();
void RegisterBuiltinTopologies(Registry<TopologyPlugin>& topologies);

}  // namespace concord
