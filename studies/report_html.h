// The verification report as one self-contained HTML file: no request to any other host or
// file (plots are inlined SVG), readable without scrolling sideways.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lib/lyapunov.h"
#include "lib/scenario.h"
#include "lib/simulation.h"
#include "studies/conditions.h"

namespace concord {

// Writes report.html into dir, and its plots (with data and .gp scripts) into dir/plots.
void WriteVerifyHtml(const std::filesystem::path& dir, const Scenario& s, const SimulationResult& r,
                     const std::vector<ConditionCheck>& checks, const LyapunovSeries& L, const BoundSeries& B);

}  // namespace concord
