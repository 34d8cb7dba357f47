#include "studies/verify/dynamic_recorder.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "lib/network/state_layout.h"

namespace concord {

namespace {

// As report_html's figures: a curve per robot up to this many, else five summary curves.
constexpr int kCurvePerRobotUpTo = 50;

}  // namespace

DynamicRecorder::DynamicRecorder(const Scenario& s, double qbar_min, long stride, bool curves)
    : s_(s), qbar_min_(qbar_min), stride_(std::max(1L, stride)), curves_(curves) {}

DynamicRecorder::~DynamicRecorder() = default;

void DynamicRecorder::Begin(const SimulationResult& r) {
  run_ = &r;
  at_ = std::make_unique<ClosedLoopSamples>(s_, r);
  bound_ = std::make_unique<BoundStream>(s_, *at_, qbar_min_);
  N_ = r.followers;
  na_ = at_->layout().adaptive_per_robot();
  rec_.ranges.ranges.assign(static_cast<std::size_t>(na_) * N_, AdaptiveRange{});
  window_ = N_ <= kLateWindowKeptUpTo;
  late_from_ = 0.9 * s_.horizon;
  if (!curves_) return;
  if (N_ <= kCurvePerRobotUpTo) {
    per_robot_.assign(1 + na_, std::vector<std::vector<double>>(N_));
    std::vector<std::string> robots;
    for (int i = 1; i <= N_; ++i) robots.push_back(fmt::format("robot {}", i));
    rec_.xi.names = robots;
    rec_.gains.assign(na_, RobotCurves{robots, {}});
    return;
  }
  const std::vector<std::string> names = {fmt::format("min over {} robots", N_), "mean", "max", "robot 1",
                                          fmt::format("robot {}", N_)};
  rec_.xi = RobotCurves{names, std::vector<std::vector<double>>(5)};
  rec_.gains.assign(na_, RobotCurves{names, std::vector<std::vector<double>>(5)});
}

void DynamicRecorder::Sample(double t, const double* y, const double* u, const double*) {
  if (count_++ % stride_ == 0) {
    pending_ = false;
    Analyse(t, y, u);
    return;
  }
  pending_ = true;
  pending_t_ = t;
  pending_y_.assign(y, y + at_->layout().size());
  pending_u_.assign(u, u + static_cast<std::size_t>(at_->inputs()) * N_);
  rec_.stored_peak = std::max(rec_.stored_peak, window_z_.size() + pending_y_.size());
}

void DynamicRecorder::Analyse(double t, const double* y, const double* u) {
  ++rec_.processed;
  rec_.ranges.t_last = t;
  Ranges(t, y);
  if (error_) return;
  // The network of (9) and (20) is the scenario's until its first change (samples.h); the run's
  // events so far are in run_ (the driver records an event before the samples after it).
  const bool analysed = t < FixedNetworkUntil(*run_);
  try {
    if (analysed) {
      at_->Set(t, y, u);
      AppendLyapunov(s_, *at_, rec_.lyapunov);
      bound_->Add(*at_);
    }
    if (curves_) Curves(analysed, y);
  } catch (...) {
    error_ = std::current_exception();
  }
}

void DynamicRecorder::Ranges(double t, const double* y) {
  const StateLayout& layout = at_->layout();
  for (int a = 0; a < na_; ++a)
    for (int i = 1; i <= N_; ++i) {
      const double v = y[layout.Adaptive(i, a)];
      AdaptiveRange& g = rec_.ranges.ranges[static_cast<std::size_t>(a) * N_ + (i - 1)];
      g.lo = std::min(g.lo, v);
      g.hi = std::max(g.hi, v);
      if (!window_ && t >= late_from_) {
        g.late_lo = std::min(g.late_lo, v);
        g.late_hi = std::max(g.late_hi, v);
      }
    }
  if (!window_ || na_ == 0) return;
  // Samples before 0.9 t can never be in the last 10 % of a run that reaches t or later.
  const std::size_t row = static_cast<std::size_t>(na_) * N_;
  while (window_first_ < window_t_.size() && window_t_[window_first_] < 0.9 * t) ++window_first_;
  if (window_first_ > 0 && 2 * window_first_ >= window_t_.size()) {
    window_t_.erase(window_t_.begin(), window_t_.begin() + window_first_);
    window_z_.erase(window_z_.begin(), window_z_.begin() + window_first_ * row);
    window_first_ = 0;
  }
  window_t_.push_back(t);
  for (int a = 0; a < na_; ++a)
    for (int i = 1; i <= N_; ++i) window_z_.push_back(y[layout.Adaptive(i, a)]);
  rec_.stored_peak = std::max(rec_.stored_peak, window_z_.size());
}

void DynamicRecorder::Curves(bool analysed, const double* y) {
  const StateLayout& layout = at_->layout();
  const int n = layout.n();
  auto value = [&](int f, int i) {
    if (f < na_) return y[layout.Adaptive(i, f)];
    double sq = 0.0;
    const Agent& a = s_.robots.at(i);
    for (int j = 0; j < n; ++j) {
      const double e = y[layout.Robot(i, j)] - y[layout.Leader(j)] - a.offset(j);
      sq += e * e;
    }
    return std::sqrt(sq);
  };
  // Figures 0 .. na - 1: the adaptive states on every sample; na: |xi_i| on the analysed ones.
  for (int f = 0; f <= na_; ++f) {
    if (f == na_ && !analysed) continue;
    if (N_ <= kCurvePerRobotUpTo) {
      for (int i = 1; i <= N_; ++i) per_robot_[f][i - 1].push_back(value(f, i));
      continue;
    }
    double lo = INFINITY, hi = -INFINITY, sum = 0.0, first = 0.0, last = 0.0;
    for (int i = 1; i <= N_; ++i) {
      const double v = value(f, i);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      sum += v;
      if (i == 1) first = v;
      last = v;
    }
    auto& y5 = f < na_ ? rec_.gains[f].y : rec_.xi.y;
    y5[0].push_back(lo);
    y5[1].push_back(sum / static_cast<double>(N_));
    y5[2].push_back(hi);
    y5[3].push_back(first);
    y5[4].push_back(last);
  }
}

DynamicRecord DynamicRecorder::Discard() {
  DynamicRecord d;
  d.processed = rec_.processed;
  d.stored_peak = rec_.stored_peak;
  auto names_only = [](const RobotCurves& c) { return RobotCurves{c.names, std::vector<std::vector<double>>(c.names.size())}; };
  d.xi = names_only(rec_.xi);
  for (const auto& g : rec_.gains) d.gains.push_back(names_only(g));
  return d;
}

DynamicRecord DynamicRecorder::Finish(const SimulationResult& r) {
  CONCORD_THROW_UNLESS(at_ != nullptr, "DynamicRecorder::Finish before the run began");
  if (pending_) Analyse(pending_t_, pending_y_.data(), pending_u_.data());
  pending_y_ = {};
  pending_u_ = {};
  if (error_) std::rethrow_exception(error_);
  // An event recorded after a sample at its own time: cut what the live test let through.
  const double until = FixedNetworkUntil(r);
  auto cut = [&](std::vector<double>& t, std::vector<std::vector<double>*> series) {
    std::size_t keep = 0;
    while (keep < t.size() && t[keep] < until) ++keep;
    for (auto* v : series) v->resize(std::min(v->size(), keep));
    t.resize(keep);
  };
  LyapunovSeries& L = rec_.lyapunov;
  cut(L.t, {&L.V, &L.Vdot});
  rec_.bound = std::move(bound_->series());
  BoundSeries& B = rec_.bound;
  cut(B.t, {&B.xi_norm2, &B.q_term, &B.phi_term, &B.R, &B.F, &B.Pi0, &B.margin, &B.step14});
  if (window_) {
    const std::size_t row = static_cast<std::size_t>(na_) * N_;
    for (std::size_t k = window_first_; k < window_t_.size(); ++k) {
      if (!(window_t_[k] >= 0.9 * rec_.ranges.t_last)) continue;
      for (std::size_t v = 0; v < row; ++v) {
        AdaptiveRange& g = rec_.ranges.ranges[v];
        g.late_lo = std::min(g.late_lo, window_z_[k * row + v]);
        g.late_hi = std::max(g.late_hi, window_z_[k * row + v]);
      }
    }
  }
  if (curves_ && N_ <= kCurvePerRobotUpTo) {
    for (int a = 0; a < na_; ++a) rec_.gains[a].y = std::move(per_robot_[a]);
    rec_.xi.y = std::move(per_robot_[na_]);
  }
  for (auto& c : rec_.xi.y) c.resize(std::min(c.size(), L.t.size()));
  return std::move(rec_);
}

}  // namespace concord
