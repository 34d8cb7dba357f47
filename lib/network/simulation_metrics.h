// The per-robot metrics of a run that need its output samples — convergence per phase, the
// steady-state fault class, the peak of ||u_i|| on the grid — computed while the run goes, in
// O(N) memory whatever the horizon. What each sample counts for depends on events (a robot's
// withdrawal ends its series, the first convergence starts the steady state), and an event's
// handler runs after the samples up to its time (plus the grid's boundary tolerance) were given;
// so each sample is folded in one sample late, when every event that can concern it is known.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "lib/network/simulation.h"
#include "lib/network/state_layout.h"

namespace concord {

class OnlineMetrics final : public SampleSink {
 public:
  // Phases as in FaultPhases (their ends before clamping to the last sample); events: the run's
  // isolation records as they grow.
  OnlineMetrics(const Scenario& s, const Platoon& platoon, int m, const StateLayout& layout,
                std::vector<double> phase_starts, std::vector<double> phase_ends, const EventLog& events);
  // The run's current steady-state candidate (isolation on: the band entry the arming counts
  // from); without one, the first sample from which every follower stays in the band for the dwell.
  void SetCandidateSource(std::function<std::optional<double>()> source) { candidate_source_ = std::move(source); }

  void Sample(double t, const double* y, const double* u, const double* q) override;
  void Finish();  // folds in the last sample

  std::size_t samples() const { return samples_; }
  double last_t() const { return last_t_; }
  const std::vector<double>& last_q() const { return last_q_; }  // empty without samples
  // The start of the steady state as found (isolation off: from the samples).
  std::optional<double> SampledSteadyFrom() const { return confirmed_; }

  // Robot i's metrics; q_total: the run's quadratures (piecewise runs), peak_u: over its steps;
  // steady_from: the start of the steady state; t_end: the last sample's time.
  RobotMetrics Robot(int i, const SimulationResult& r, const std::vector<double>& q_total, double peak_u,
                     const std::optional<double>& steady_from, double t_end) const;

 private:
  // One robot's error in one phase: the last sample outside the band and the one after it.
  struct PhaseTrack {
    bool any = false, out = false, after = false, pending = false;
    double t_out = 0.0, a_out = 0.0, t_next = 0.0, b_next = 0.0;
  };
  void Fold();  // the pending sample
  void UpdateIsolations();
  std::optional<double> Candidate(bool all_in);

  const Scenario& s_;
  const Platoon& p_;
  const EventLog& events_;
  int N_, m_;
  StateLayout layout_;
  std::vector<double> starts_, ends_;
  std::function<std::optional<double>()> candidate_source_;
  // The pending sample: t, and per robot |e_i|, the monitored signal and e_i.
  bool pending_ = false;
  double t_ = 0.0;
  std::vector<double> e_, signal_;
  std::vector<double> last_q_;
  std::size_t samples_ = 0;
  double last_t_ = 0.0;
  // Per robot.
  std::vector<double> grid_peak_u_;      // ||u_i|| over every sample
  std::vector<double> t_isolated_;       // +inf until it withdrew
  std::size_t isolations_seen_ = 0;
  std::vector<PhaseTrack> tracks_;       // [robot * phases + p]
  std::vector<double> peak_signal_, peak_error_;  // over samples from acc_from_ on
  std::optional<double> acc_from_;
  // Sampled convergence (isolation off): the current streak's first sample, and the one found.
  std::optional<double> since_, confirmed_;
};

}  // namespace concord
