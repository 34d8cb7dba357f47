// Private helpers shared by the integrator backends (not part of the public interface).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "solvers/ode/integrator.h"

namespace concord::ode::detail {

// Times closer than this are the same time: breakpoints within it of each other or of t0/t1 are
// merged, and output times within it of a segment end belong to that segment.
double TimeTolerance(double t0, double t1);

// Throws std::invalid_argument when the problem itself is malformed (sizes, times).
void CheckProblem(const OdeSystem& system, double t0, double t1, const std::vector<double>& y0);

// t0 = ends[0] < ends[1] < ... < ends.back() = t1: the system's breakpoints, sorted, de-duplicated,
// with non-finite ones, ones outside (t0, t1) and ones within TimeTolerance of a neighbour dropped.
// When t1 == t0 the result is {t0}.
std::vector<double> SegmentEnds(const OdeSystem& system, double t0, double t1);

// The output grid origin + k*dt on [t0, t1]: the regular points below t1 - tolerance (the one at
// t0 only when at_t0), then t1 exactly when at_t1, or else the grid point at t1 if there is one.
class OutputGrid {
 public:
  OutputGrid(double t0, double t1, double dt) : OutputGrid(t0, t0, t1, dt, true, true) {}
  OutputGrid(double origin, double t0, double t1, double dt, bool at_t0, bool at_t1);
  explicit OutputGrid(const IntegratorOptions& o, double t0, double t1)
      : OutputGrid(std::isnan(o.output_origin) ? t0 : o.output_origin, t0, t1, o.output_dt,
                   o.output_at_t0, o.output_at_t1) {}
  bool Done() const { return k_ >= end_ + (has_final_ ? 1 : 0); }
  // Time of the pending output point; only when !Done().
  double Next() const { return k_ == end_ ? final_ : origin_ + static_cast<double>(k_) * dt_; }
  void Advance() { ++k_; }
  // A run stopped at an event t gives the grid points up to t + this; a run restarted at t with
  // output_at_t0 = false starts above it. One formula for both, so no point is lost or repeated.
  static double BoundaryTolerance(double dt, double t) {
    return std::max(1e-9 * dt, 8.0 * std::numeric_limits<double>::epsilon() * std::fabs(t));
  }

 private:
  double origin_, dt_;
  long k_ = 0;    // pending grid index
  long end_ = 0;  // one past the last regular index; index end_ is the final point
  bool has_final_ = false;
  double final_ = 0.0;
};

// Sign bookkeeping and location of state events, for the backends that find roots themselves.
// Signs are taken against a reference point (the segment start, then each accepted step end); a
// crossing is a change of sign from the reference admitted by the root's direction, a root exactly
// zero at the reference being inactive until it leaves zero.
class RootTracker {
 public:
  explicit RootTracker(OdeSystem& system);
  int count() const { return count_; }
  // Reference signs at (t, y). False: a value not finite.
  bool Reset(double t, const double* y);
  enum class Check { kNone, kCrossed, kNonFinite };
  // Compares g(t, y) with the reference; with kNone, (t, y) becomes the reference.
  Check Step(double t, const double* y);
  // After kCrossed on [ta, tb]: the first crossing, to about 100 epsilons of t, by Illinois on
  // state_at(s, y_out) (the backend's interpolant or a partial step). Returns the time just past
  // it, with the state there in y_out and the directions found in roots. False: not finite.
  template <class StateAt>
  bool Locate(double ta, double tb, StateAt&& state_at, double* y_out, double& t_event,
              std::vector<int>& roots);
  long evaluations() const { return evaluations_; }

 private:
  int Crossing(int k, double g) const;  // +1, -1 or 0 against the reference sign of root k
  bool Eval(double t, const double* y, std::vector<double>& g);
  OdeSystem& system_;
  int count_;
  std::vector<int> dir_, ref_sign_;
  std::vector<double> g_ref_, g_now_, g_lo_, g_hi_, g_mid_;
  long evaluations_ = 0;
};

template <class StateAt>
bool RootTracker::Locate(double ta, double tb, StateAt&& state_at, double* y_out, double& t_event,
                         std::vector<int>& roots) {
  // g_now_ holds g(tb) from Step; the reference is g(ta).
  double tlo = ta, thi = tb;
  g_lo_ = g_ref_;
  g_hi_ = g_now_;
  std::vector<int> lo_sign = ref_sign_;
  const double tol = 100.0 * std::numeric_limits<double>::epsilon() *
                     (std::fabs(tb) + std::fabs(tb - ta));
  int side = 0;  // which end the last iterate replaced: -1 lo, +1 hi (Illinois)
  double scale_lo = 1.0, scale_hi = 1.0;
  bool have_hi_state = false;
  auto crossing = [&](int k, double g) {
    if (lo_sign[k] == 0) return 0;
    const int s = g > 0 ? 1 : (g < 0 ? -1 : 0);
    if (s == lo_sign[k]) return 0;
    const int d = s > lo_sign[k] ? 1 : -1;
    return (dir_[k] == 0 || dir_[k] == d) ? d : 0;
  };
  for (int iter = 0; iter < 200 && thi - tlo > tol; ++iter) {
    // Earliest secant estimate over the roots that cross in [tlo, thi].
    double s = thi;
    for (int k = 0; k < count_; ++k) {
      if (crossing(k, g_hi_[k]) == 0) continue;
      const double a = scale_lo * g_lo_[k], b = scale_hi * g_hi_[k];
      const double est = (b == a) ? 0.5 * (tlo + thi) : thi - b * (thi - tlo) / (b - a);
      s = std::min(s, est);
    }
    const double margin = 0.5 * tol;
    if (!(s > tlo + margin)) s = tlo + margin;
    if (!(s < thi - margin)) s = thi - margin;
    if (!(s > tlo) || !(s < thi)) break;
    state_at(s, y_out);
    if (!Eval(s, y_out, g_mid_)) return false;
    bool crossed = false;
    for (int k = 0; k < count_ && !crossed; ++k) crossed = crossing(k, g_mid_[k]) != 0;
    if (crossed) {
      thi = s;
      g_hi_ = g_mid_;
      have_hi_state = true;
      scale_lo = side == 1 ? 0.5 * scale_lo : 1.0;
      scale_hi = 1.0;
      side = 1;
    } else {
      tlo = s;
      g_lo_ = g_mid_;
      // A wrong-direction change before s moves the reference along (it is not an event).
      for (int k = 0; k < count_; ++k) {
        const int sg = g_mid_[k] > 0 ? 1 : (g_mid_[k] < 0 ? -1 : 0);
        if (sg != 0) lo_sign[k] = sg;
      }
      scale_hi = side == -1 ? 0.5 * scale_hi : 1.0;
      scale_lo = 1.0;
      side = -1;
    }
    have_hi_state = crossed;
  }
  if (!have_hi_state) state_at(thi, y_out);
  roots.assign(count_, 0);
  for (int k = 0; k < count_; ++k) roots[k] = crossing(k, g_hi_[k]);
  t_event = thi;
  return true;
}

inline bool AllFinite(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

// An output time within 1e-12 (relative to the step end or the step length) of a step end takes
// the step's end value instead of an interpolated one.
inline bool Coincide(double t, double t_end, double h) {
  return std::fabs(t - t_end) <= 1e-12 * std::max(std::fabs(t_end), std::fabs(h));
}

// Decides whether a failed right-hand side evaluation during a trial step is worth retrying with a
// smaller step: it is while the failing time is measurably beyond the last accepted time, so that
// adaptive methods close in on the time where the system stops being evaluable (t_reached is then
// that time, not one step before it). A failure at (or next to) the accepted time is final.
class FailureTracker {
 public:
  void Accepted(double t) { t_accepted_ = t; }
  double AcceptedTime() const { return t_accepted_; }
  // True: retry with a smaller step. False: give up (the failure is recorded).
  bool Retry(double t) {
    const double resolution = 1e-9 * std::max(1.0, std::fabs(t));
    if (t - t_accepted_ > resolution && retries_left_ > 0) {
      --retries_left_;
      return true;
    }
    failed_ = true;
    failure_time_ = t;
    return false;
  }
  bool Failed() const { return failed_; }
  double FailureTime() const { return failure_time_; }

 private:
  double t_accepted_ = 0.0;
  long retries_left_ = 1000;  // bounds the work spent closing in over a whole run
  bool failed_ = false;
  double failure_time_ = 0.0;
};

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Shortest round-trip text for a time in messages.
std::string FormatTime(double t);

// The failure messages every backend gives, worded once.
std::string NonFiniteMessage(const std::string& name, double t_fail, double t_reached);
std::string TooMuchWorkMessage(const std::string& name, long max_steps, double t1, double t_stop);

std::unique_ptr<Integrator> MakeCvodesIntegrator(const IntegratorOptions& options);
std::unique_ptr<Integrator> MakeDopri5Integrator(const IntegratorOptions& options);
std::unique_ptr<Integrator> MakeFixedStepIntegrator(const IntegratorOptions& options);

}  // namespace concord::ode::detail
