// Sections of the scenario description shared between its files (scenario.cpp, generated.cpp);
// not a public header.
#pragma once

#include <vector>

#include "lib/scenario/scenario.h"
#include "lib/scenario/schema.h"
#include "lib/scenario/yaml_reader.h"

namespace concord {

// A state component by name (px, py, vx, vy) or index 0..n-1; InputError at key otherwise.
int ComponentIndex(Archive& a, const std::string& key, const std::string& value, int n);
// window: [t_on, t_off], t_on <= t_off (t_off may be .inf).
void SerializeWindow(Archive& a, double& t_on, double& t_off);

// The generated-network sections (generated.cpp, docs/generated.md).
// agents.n, read before anything else (it fixes every per-robot key); InputError unless 1..1e7.
int GeneratedFollowers(YamlReader& top);
void SerializeAgentsGenerator(Archive& a, AgentsGenerator& g);
void SerializeTopologyGenerator(Archive& a, TopologyGenerator& g);
Graph BuildGeneratedTopology(const TopologyGenerator& g, int followers);
void SerializePlacement(Archive& a, FaultPlacement& p);
// The signals of placement k (1-based), two per robot: +v(t) on vx and -v(t) on vy.
std::vector<FaultSpec> PlacedSignals(const FaultPlacement& p, int k, int states);
void SerializeGainsSynthesis(Archive& a, GainsSynthesis& g);
// gains.family (gains_family.cpp): read after the robots, which it draws for.
void SerializeGainsFamily(Archive& a, Scenario& s);

}  // namespace concord
