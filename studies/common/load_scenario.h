// Every command loads its scenario here: lib's LoadScenario (the schema, every check), then what
// lib cannot do itself — `gains: {synthesise: {...}}` designed by the synthesis library, one
// solve per distinct agent (A, B), shared by identical agents and cached for the process.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "lib/scenario/scenario.h"

namespace concord {

// gains_override: --gains FILE. gains_optional: no gains are fine (synth designs them); a
// synthesise request is then left unresolved.
Scenario LoadCommandScenario(const std::string& path, const std::vector<std::string>& sets = {},
                             const std::string& gains_override = "", bool gains_optional = false);
// options: LoadScenario's (the gains file, sets shared by several runs).
Scenario LoadCommandScenario(const std::string& path, const std::vector<std::string>& sets,
                             const LoadOptions& options);
Scenario ParseCommandScenario(const YAML::Node& root, const std::string& file,
                              const std::vector<std::string>& sets = {}, const LoadOptions& options = {});

// Designs the gains of a scenario whose gains section says synthesise (a no-op otherwise).
// InputError at the request's key for a bad request, or naming the robot whose synthesis failed.
void SynthesiseScenarioGains(Scenario& s);

// The gains a scenario designed (synthesise) or drew (family) when loaded, as a gains file
// (dir/gains.yaml); nothing otherwise.
void WriteDesignedGains(const std::filesystem::path& dir, const Scenario& s);

// How many synthesis solves the process cache has run and answered (tests, progress).
struct SynthesisCacheStats {
  long solves = 0;
  long hits = 0;
};
SynthesisCacheStats GainsCacheStats();

}  // namespace concord
