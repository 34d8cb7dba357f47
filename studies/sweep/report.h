// A sweep's heat maps (SVG through gnuplot, .dat and .gp beside) and its self-contained summary
// page (summary.html: inline SVG, no request to any other file or host).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "studies/sweep/point.h"
#include "studies/sweep/spec.h"

namespace concord {

// results: ordered by index. plots false: no heat maps (the page says so).
void WriteSweepReport(const std::filesystem::path& dir, const SweepSpec& spec, const std::vector<std::string>& columns,
                      const std::vector<SweepPointResult>& results, bool plots);

}  // namespace concord
