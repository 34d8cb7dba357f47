#include "lib/network/simulation_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "lib/network/network.h"
#include "solvers/common/errors.h"

namespace concord {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double NormU(const double* u, int i, int m) {
  double uu = 0.0;
  for (int j = 0; j < m; ++j) uu += u[(i - 1) * m + j] * u[(i - 1) * m + j];
  return std::sqrt(uu);
}

}  // namespace

OnlineMetrics::OnlineMetrics(const Scenario& s, const Platoon& platoon, int m, const StateLayout& layout,
                             std::vector<double> phase_starts, std::vector<double> phase_ends,
                             const EventLog& events)
    : s_(s), p_(platoon), events_(events), N_(static_cast<int>(platoon.followers.size())), m_(m),
      layout_(layout), starts_(std::move(phase_starts)), ends_(std::move(phase_ends)),
      e_(N_), signal_(N_), grid_peak_u_(N_, -kInf), t_isolated_(N_, kInf),
      tracks_(static_cast<std::size_t>(N_) * starts_.size()), peak_signal_(N_, 0.0), peak_error_(N_, 0.0) {}

void OnlineMetrics::Sample(double t, const double* y, const double* u, const double* q) {
  if (pending_) Fold();
  const bool by_u = s_.isolation.signal == IsolationSignal::kU;
  for (int i = 1; i <= N_; ++i) {
    const int vx = p_.followers[i - 1].vx_index;
    const double vi = y[layout_.Robot(i, vx)], v0 = y[layout_.Leader(vx)];
    const double nu = NormU(u, i, m_);
    grid_peak_u_[i - 1] = std::max(grid_peak_u_[i - 1], nu);  // the output grid counts as steps too
    e_[i - 1] = vi - v0;
    signal_[i - 1] = by_u ? nu : std::abs(vi);
  }
  last_q_.assign(q, q + kMetricCount * N_);
  t_ = last_t_ = t;
  pending_ = true;
  ++samples_;
}

void OnlineMetrics::Finish() {
  if (pending_) Fold();
  pending_ = false;
}

void OnlineMetrics::UpdateIsolations() {
  for (; isolations_seen_ < events_.isolations.size(); ++isolations_seen_) {
    const IsolationRecord& rec = events_.isolations[isolations_seen_];
    t_isolated_[rec.robot - 1] = rec.t;
  }
}

// The steady state's start as known at the pending sample (all_in: every follower in the band there).
std::optional<double> OnlineMetrics::Candidate(bool all_in) {
  if (candidate_source_) return candidate_source_();
  if (confirmed_) return confirmed_;
  if (!all_in) {
    since_.reset();
    return std::nullopt;
  }
  if (!since_) since_ = t_;
  if (t_ - *since_ >= s_.isolation.dwell) confirmed_ = since_;
  return since_;
}

void OnlineMetrics::Fold() {
  UpdateIsolations();
  const double band = s_.metrics.band;
  bool all_in = true;
  for (int i = 0; i < N_ && all_in; ++i) all_in = std::abs(e_[i]) <= band;
  const std::optional<double> from = Candidate(all_in);
  if (from != acc_from_) {  // a new candidate: the steady state would start there
    std::fill(peak_signal_.begin(), peak_signal_.end(), 0.0);
    std::fill(peak_error_.begin(), peak_error_.end(), 0.0);
    acc_from_ = from;
  }
  const double t = t_;
  const std::size_t P = starts_.size();
  for (int i = 0; i < N_; ++i) {
    const double a = std::abs(e_[i]);
    const double t_last = t_isolated_[i];  // convergence: a withdrawn robot's series ends there
    if (t <= t_last) {
      for (std::size_t p = 0; p < P; ++p) {
        if (t < starts_[p] - 1e-12 || t > ends_[p] + 1e-12) continue;
        PhaseTrack& c = tracks_[i * P + p];
        c.any = true;
        if (!(a <= band)) {
          c.out = true;
          c.t_out = t;
          c.a_out = a;
          c.after = false;
          c.pending = true;
        } else if (c.pending) {
          c.after = true;
          c.t_next = t;
          c.b_next = a;
          c.pending = false;
        }
      }
    }
    const double t_fault = std::isinf(t_last) ? s_.horizon : t_last;
    if (from && t >= *from && t <= t_fault) {
      peak_signal_[i] = std::max(peak_signal_[i], signal_[i]);
      peak_error_[i] = std::max(peak_error_[i], a);
    }
  }
}

RobotMetrics OnlineMetrics::Robot(int i, const SimulationResult& r, const std::vector<double>& q_total, double peak_u,
                                  const std::optional<double>& steady_from, double t_end) const {
  RobotMetrics rm;
  rm.id = i;
  const double* q = nullptr;
  if (r.events.piecewise && r.ok()) {
    q = q_total.data() + kMetricCount * (i - 1);
  } else if (samples_ > 0) {
    q = last_q_.data() + kMetricCount * (i - 1);
  }
  if (q) {
    rm.ise_horizon = q[kIseV];
    rm.iae_horizon = q[kIaeV];
  }
  for (const auto& rec : r.events.isolations) {
    if (rec.robot != i) continue;
    rm.isolated_at = rec.t;
    q = rec.metrics.data();  // a withdrawn robot's metrics stop at its withdrawal
  }
  if (q) {
    rm.ise = q[kIseV];
    rm.iae = q[kIaeV];
    rm.ise_p = q[kIseP];
    rm.iae_p = q[kIaeP];
    rm.energy = q[kEnergy];
  }
  const double t_last = rm.isolated_at.value_or(s_.horizon);
  rm.peak_u = std::max(peak_u, grid_peak_u_[i - 1]);
  // Convergence per phase; a withdrawn robot has no phase that starts after its withdrawal.
  const std::size_t P = starts_.size();
  for (std::size_t p = 0; p < P; ++p) {
    if (!(starts_[p] < t_last || !rm.isolated_at)) continue;
    PhaseConvergence c;
    c.start = starts_[p];
    c.end = std::min(ends_[p], t_end);
    if (rm.isolated_at) c.end = std::min(c.end, t_last);
    const PhaseTrack& k = tracks_[(i - 1) * P + p];
    c.covered = k.any;
    if (k.any) {
      if (!k.out) {
        c.time = 0.0;
      } else if (k.after) {
        // |e| crosses the band between the last sample outside it and the next.
        const double a = k.a_out, b = k.b_next;
        const double frac =
            (std::isfinite(a) && a != b) ? std::clamp((a - s_.metrics.band) / (a - b), 0.0, 1.0) : 1.0;
        // A sample within 1e-12 before the phase start counts as at the start (as for the
        // tracks above), so a crossing is never before it: the time is >= 0.
        c.time = std::max(k.t_out + frac * (k.t_next - k.t_out), c.start) - c.start;
      }
    }
    rm.convergence.push_back(c);
  }
  // Section II.C: the fault windows as written, and the steady-state criterion on the run.
  FaultClass& fc = rm.fault;
  double first_on = kInf;
  for (const auto& sig : p_.faults.signals()) {
    if (sig.robot != i || sig.severity == 0.0) continue;
    if (std::isinf(sig.t_off)) fc.windows = "permanent";
    else if (fc.windows == "none") fc.windows = "intermittent";
    first_on = std::min(first_on, sig.t_on);
  }
  fc.from = steady_from;
  // A fault that starts after the run's last sample left no trace to classify: "none" would say
  // the steady state stayed clean of a fault the run never saw.
  if (fc.windows != "none" && !(first_on < t_end)) {
    fc.reason = fmt::format("the robot's first fault starts at t = {} s, not before the run ends (t = {} s)", first_on, t_end);
    return rm;
  }
  if (!steady_from) return rm;
  CONCORD_THROW_UNLESS(acc_from_ == steady_from, "online metrics: the steady state's start changed after the run");
  fc.peak_signal = peak_signal_[i - 1];
  fc.peak_error = peak_error_[i - 1];
  for (const auto& rec : r.events.isolations)
    if (rec.robot == i) fc.peak_signal = std::max(fc.peak_signal, rec.signal);
  if (rm.isolated_at || fc.peak_signal >= s_.isolation.threshold.at(i)) {
    fc.steady_state = "permanent";
  } else if (fc.peak_error > s_.metrics.band) {
    fc.steady_state = "intermittent";
  } else {
    fc.steady_state = "none";
  }
  return rm;
}

}  // namespace concord
