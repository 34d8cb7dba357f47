// The files of one simulation: metrics.json (with metrics_robots.csv beside it for large N),
// the trajectory file (trajectory.csv or trajectory.h5), scenario.resolved.yaml, plots/.
#pragma once

#include <filesystem>
#include <memory>

#include "lib/scenario/scenario.h"
#include "lib/network/simulation.h"
#include "studies/report/plots.h"

namespace concord {

class TrajectoryWriter;
class PlotRecorder;

// One shaded interval per distinct fault window, labelled with its robots (for every plot).
std::vector<PlotSpec::Shade> FaultWindowShades(const Scenario& s);

// Above this many followers the per-robot metrics go to metrics_robots.csv and metrics.json keeps
// their aggregates (docs/outputs.md).
constexpr int kRobotsInMetricsJson = 100;

// Every file of a run simulated in memory (r.trajectory holds the samples).
void WriteSimulationOutputs(const std::filesystem::path& dir, const Scenario& s,
                            const SimulationResult& r, bool plots);

// The files of a run written while it integrates: Options() gives Simulate the sinks (the
// trajectory file, the plotted columns), Finish writes the rest once it is done. Both paths
// write the trajectory through the same TrajectoryWriter, so they give the same files.
class StreamedOutputs {
 public:
  StreamedOutputs(const std::filesystem::path& dir, const Scenario& s, bool plots);
  ~StreamedOutputs();
  SimulationOptions Options();
  void Finish(const SimulationResult& r);

 private:
  std::filesystem::path dir_;
  const Scenario& s_;
  std::unique_ptr<TrajectoryWriter> writer_;
  std::unique_ptr<PlotRecorder> plots_;
};

}  // namespace concord
