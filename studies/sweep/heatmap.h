// One heat map of a sweep: the points of one law over two axes (the other grid axes held at their
// first value), as gnuplot data, cells and script beside the SVG. grid -> cells -> boundary ->
// gnuplot script: on a grid each point gets a cell centred on it reaching halfway to its
// neighbours, so every colour is a point's own value, and the boundary column's level set is
// traced by gnuplot's contour; sampled axes give a scatter plot. A diverged or failed point's
// metrics cover only part of the run: it gets no colour, a cross.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "studies/sweep/point.h"
#include "studies/sweep/spec.h"

namespace concord {

// A results.csv cell as a number; NaN when empty or not a number.
double CellNumber(const std::string& cell);

// The cell edges of a grid axis: halfway between neighbouring values (geometric halfway on a log
// axis), the outer edges as far out as the inner ones.
std::vector<double> CellEdges(const SweepAxis& axis);

struct HeatmapOutcome {
  std::string name;     // file stem in heatmaps/
  std::string caption;
  std::string svg;      // inline SVG; empty when nothing was drawn
  std::string note;     // why something is missing (no boundary, too few values)
};
// Writes heat map k (0-based) of the spec into dir and runs gnuplot on it. results: by index.
HeatmapOutcome WriteHeatmap(const std::filesystem::path& dir, const SweepSpec& spec,
                            const std::vector<std::string>& columns, const std::vector<SweepPointResult>& results,
                            const SweepHeatmap& h, std::size_t k);

}  // namespace concord
