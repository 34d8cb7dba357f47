// The trajectory file of a run, written sample by sample while it integrates (a SampleSink) or
// afterwards from an in-memory trajectory — one writer for both, so both give the same file.
// output.robots picks the followers recorded, output.decimate every k-th grid point, and
// output.format the format: trajectory.csv, or trajectory.h5 (layout in docs/outputs.md).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "lib/network/simulation.h"
#include "lib/scenario/scenario.h"

namespace concord {

// What one row holds: the leader's state, then per recorded robot its states, inputs and
// adaptive states (the CSV's order); the HDF5 file splits them into /x and /u.
struct TrajectoryColumns {
  int n = 0, m = 0, na = 0;
  std::vector<int> robots;  // recorded followers, ascending
  std::vector<std::string> adaptive_names;
  std::string StateName(int k) const;
  std::string InputName(int k) const;
  std::vector<std::string> StateColumns() const;  // leader_px, ..., r1_px, ..., r1_c, ... (/x)
  std::vector<std::string> InputColumns() const;  // r1_ux, r1_uy, ... (/u)
  std::string CsvHeader() const;                  // "t,leader_px,...,r1_px,...,r1_ux,...,r1_c,...\n"
  std::size_t Values() const;                     // per row, t included
};

TrajectoryColumns ColumnsOf(const Scenario& s, const SimulationResult& r);

// The file's name and format for a run of s (auto: by size, OutputOptions::kAutoHdf5Values).
TrajectoryFormat ChosenFormat(const Scenario& s, const TrajectoryColumns& c);
std::string TrajectoryFileName(TrajectoryFormat format);

class TrajectoryWriter : public SampleSink {
 public:
  // Writes dir/trajectory.csv or dir/trajectory.h5, the format chosen by ChosenFormat when the
  // run begins. Throws std::runtime_error when the file cannot be written.
  static std::unique_ptr<TrajectoryWriter> Make(const std::filesystem::path& dir, const Scenario& s);
  // Flushes and closes; throws std::runtime_error on a write error. Called by the destructor too
  // (which then swallows errors).
  virtual void Finish() = 0;
  // Writes r's in-memory trajectory (Begin, every sample, Finish).
  void WriteAll(const SimulationResult& r);
};

}  // namespace concord
