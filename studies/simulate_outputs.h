// The files of one simulation: metrics.json, trajectory.csv, scenario.resolved.yaml, plots/.
#pragma once

#include <filesystem>

#include "lib/scenario.h"
#include "lib/simulation.h"

namespace concord {

void WriteSimulationOutputs(const std::filesystem::path& dir, const Scenario& s,
                            const SimulationResult& r, bool plots);

}  // namespace concord
