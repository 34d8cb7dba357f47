// Pieces every command's outputs share: versions, scenario as JSON, integration statistics.
#pragma once

#include <string>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "lib/scenario/scenario.h"
#include "lib/network/simulation.h"
#include "solvers/ode/integrator.h"

namespace concord {

std::string ConcordVersion();
// The folder that holds data/: PREFIX/share/concord for an installed concord (PREFIX/bin/concord,
// cmake/install.cmake), else the source tree concord was built from.
std::string SourceDir();
nlohmann::json VersionsJson();
nlohmann::json YamlToJson(const YAML::Node& node);
nlohmann::json IntegrationJson(const ode::IntegrationResult& r);
nlohmann::json MetricsJson(const Scenario& s, const SimulationResult& r);

}  // namespace concord
