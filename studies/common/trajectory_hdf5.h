// trajectory.h5: the HDF5 form of a run's trajectory (layout in docs/outputs.md), written with
// libhdf5's C API in blocks of whole chunks while the run goes.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "lib/scenario/scenario.h"

namespace concord {

class TrajectoryWriter;

std::unique_ptr<TrajectoryWriter> MakeHdf5Writer(const std::filesystem::path& file, const Scenario& s);

// A trajectory.h5 read back (tests, tools): x and u row-major, samples x columns.
struct Hdf5Trajectory {
  std::vector<double> t, x, u;
  std::vector<std::string> x_columns, u_columns;
  std::vector<int> robots;
  std::string schema, scenario_json;
};
// Throws std::runtime_error when the file is missing or not laid out as written.
Hdf5Trajectory ReadHdf5Trajectory(const std::filesystem::path& file);

}  // namespace concord
