// The verification report as one self-contained HTML file: no request to any other host or
// file (plots are inlined SVG), readable without scrolling sideways.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lib/theorem1/eq09_lyapunov.h"
#include "lib/theorem1/eq20_bound.h"
#include "lib/scenario/scenario.h"
#include "lib/network/simulation.h"
#include "studies/verify/conditions.h"
#include "studies/verify/dynamic_recorder.h"

namespace concord {

// Writes report.html into dir, and its plots (with data and .gp scripts) into dir/plots: the series
// and curves d recorded along r (a DynamicRecorder with curves).
void WriteVerifyHtml(const std::filesystem::path& dir, const Scenario& s, const SimulationResult& r,
                     const std::vector<ConditionCheck>& checks, const DynamicRecord& d);

}  // namespace concord
