// The topology registry: a named graph generator for any number of followers (chain, ring,
// random, knearest, tree, grid) or a fixed graph of the paper (fig3, fig14). `topology: NAME` in
// a scenario (`random:SEED` for the seeded dense one), or the generator form
// `topology: {generator: NAME, k, seed, weights}` (docs/generated.md). Built-ins are registered
// when Topologies() is first used.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "lib/model/graph.h"
#include "solvers/common/registry.h"

namespace concord {

// The generator form's parameters (weights are drawn afterwards, lib/model/generators.h).
struct TopologyParams {
  int k = 0;               // 0: the generator's default_k
  std::uint64_t seed = 1;
};

struct TopologyPlugin {
  std::string name;
  std::string summary;
  int followers = 0;    // > 0: a fixed graph of that many followers; 0: any number
  bool seeded = false;  // takes NAME:SEED
  std::function<Graph(int followers, std::uint64_t seed)> make;  // `topology: NAME[:SEED]`
  // `topology: {generator: NAME, ...}`; empty: not a generator. O(N + edges).
  std::function<Graph(int followers, const TopologyParams& params)> generate = {};
  bool takes_k = false;    // the generator form takes k
  int default_k = 0;       // k when none is given (0: it depends on N)
  bool uses_seed = false;  // the generator form draws from seed
  // The edges (and pinnings) the generator draws, at least, for N followers and k (0: its
  // default), counted in 64 bits before any is drawn (lib/scenario/generated.cpp refuses counts
  // beyond an int or memory). Empty: not a generator.
  std::function<std::uint64_t(std::uint64_t followers, std::uint64_t k)> edges = {};
};

Registry<TopologyPlugin>& Topologies();
void RegisterBuiltinTopologies(Registry<TopologyPlugin>& topologies);

}  // namespace concord
