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
// metrics.json; robots_file set: the per-robot table is in that file (MetricsRobotsCsv) and
// "robots" holds aggregates over the robots instead.
nlohmann::json MetricsJson(const Scenario& s, const SimulationResult& r, const std::string& robots_file = "");
// One row per robot: metrics.json's per-robot fields, the convergence as phase_k_* columns.
std::string MetricsRobotsCsv(const SimulationResult& r);

}  // namespace concord
