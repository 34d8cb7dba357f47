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

namespace concord {

// Writes report.html into dir, and its plots (with data and .gp scripts) into dir/plots.
void WriteVerifyHtml(const std::filesystem::path& dir, const Scenario& s, const SimulationResult& r,
                     const std::vector<ConditionCheck>& checks, const LyapunovSeries& L, const BoundSeries& B);

}  // namespace concord
