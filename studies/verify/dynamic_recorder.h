// The dynamic checks' inputs, accumulated while a run integrates (a SampleSink): V and V-dot of
// (9), the terms of (20) and the norm of step (14) per analysed sample, the ranges of the adaptive
// states, and (for verify's report) the curves it plots. Nothing of the state is kept beyond the
// sample being analysed, so memory does not grow with the horizon by the state's size: per sample
// a few scalars of each series (and one value per robot and curve up to 50 followers, five curves
// above: the figures' data).
#pragma once

#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "lib/network/simulation.h"
#include "lib/scenario/scenario.h"
#include "lib/theorem1/eq09_lyapunov.h"
#include "lib/theorem1/eq20_bound.h"
#include "lib/theorem1/samples.h"
#include "studies/verify/checks/check.h"

namespace concord {

// Up to this many followers the adaptive states of the run's last 10 % are kept (a window that
// trails the newest sample), so the late ranges are exact whenever the run ends; above, the late
// window is the last 10 % of the planned horizon (the same samples when the run reaches it, the
// run's failure otherwise: gains_bounded then reads an empty window, "not settled").
inline constexpr int kLateWindowKeptUpTo = 200;

// One figure's curves on the analysed samples: per robot up to 50 followers, else the minimum,
// mean and maximum over robots and the first and last robot (report_html.h).
struct RobotCurves {
  std::vector<std::string> names;
  std::vector<std::vector<double>> y;
};

struct DynamicRecord {
  LyapunovSeries lyapunov;
  BoundSeries bound;
  StreamedRanges ranges;
  std::size_t processed = 0;     // samples analysed (the output grid, or every k-th and the last)
  std::size_t stored_peak = 0;   // the most state values held at once (late window, pending sample)
  RobotCurves xi;                // |xi_i| on the samples before the network changes (curves only)
  std::vector<RobotCurves> gains;  // each adaptive state on every analysed sample (curves only)
};

class DynamicRecorder final : public SampleSink {
 public:
  // stride k: every k-th output sample and the last (the sweep's analysis grid); curves: keep the
  // report's figures. The scenario must outlive the recorder.
  DynamicRecorder(const Scenario& s, double qbar_min, long stride = 1, bool curves = false);
  ~DynamicRecorder() override;
  void Begin(const SimulationResult& r) override;
  void Sample(double t, const double* y, const double* u, const double* q) override;
  // After the run (r: its result, with its events): the last sample if it fell between the
  // stride's, the series cut at FixedNetworkUntil(r). Rethrows an analysis' failure.
  DynamicRecord Finish(const SimulationResult& r);
  // After a run that failed before its horizon (its last states may not be finite): no series
  // and empty curves (their names kept), so nothing is judged or drawn from such states; an
  // analysis' failure is dropped with them.
  DynamicRecord Discard();

 private:
  void Analyse(double t, const double* y, const double* u);
  void Ranges(double t, const double* y);
  void Curves(bool analysed, const double* y);

  const Scenario& s_;
  double qbar_min_;
  long stride_;
  bool curves_;
  const SimulationResult* run_ = nullptr;
  std::unique_ptr<ClosedLoopSamples> at_;
  std::unique_ptr<BoundStream> bound_;
  DynamicRecord rec_;
  long count_ = 0;
  // The newest sample that fell between the stride's (analysed at Finish if it is the last).
  bool pending_ = false;
  double pending_t_ = 0.0;
  std::vector<double> pending_y_, pending_u_;
  // The trailing late window: times and adaptive states of the samples with t >= 0.9 t_newest.
  bool window_ = false;
  std::vector<double> window_t_, window_z_;
  std::size_t window_first_ = 0;
  double late_from_ = 0.0;  // above kLateWindowKeptUpTo: 0.9 * horizon
  int na_ = 0, N_ = 0;
  std::vector<std::vector<std::vector<double>>> per_robot_;  // curves up to 50 followers: [figure][robot][k]
  std::exception_ptr error_;
};

}  // namespace concord
