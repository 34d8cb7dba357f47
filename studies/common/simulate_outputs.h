// The files of one simulation: metrics.json, trajectory.csv, scenario.resolved.yaml, plots/.
#pragma once

#include <filesystem>

#include "lib/scenario/scenario.h"
#include "lib/network/simulation.h"
#include "studies/report/plots.h"

namespace concord {

// One shaded interval per distinct fault window, labelled with its robots (for every plot).
std::vector<PlotSpec::Shade> FaultWindowShades(const Scenario& s);

void WriteSimulationOutputs(const std::filesystem::path& dir, const Scenario& s,
                            const SimulationResult& r, bool plots);

}  // namespace concord
