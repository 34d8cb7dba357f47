// The `output` section of a scenario beyond its grid (output.dt lives in the integrator's
// options): which robots and grid points the trajectory file records, and its format.
#pragma once

#include <vector>

namespace concord {

enum class TrajectoryFormat { kAuto, kCsv, kHdf5 };

struct OutputOptions {
  std::vector<int> robots;    // followers recorded, ascending; empty: every robot
  long decimate = 1;          // every k-th point of the output grid (0, k, 2k, ...)
  TrajectoryFormat format = TrajectoryFormat::kAuto;  // auto: by size (kAutoHdf5Values)
  // auto writes HDF5 when the trajectory would hold more values (rows x columns) than this.
  static constexpr double kAutoHdf5Values = 1e7;
};

}  // namespace concord
