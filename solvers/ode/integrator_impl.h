// Private helpers shared by the integrator backends (not part of the public interface).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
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

// The output grid t0 + k*dt (k = 0, 1, ... while below t1 - tolerance), then t1 exactly.
class OutputGrid {
 public:
  OutputGrid(double t0, double t1, double dt);
  bool Done() const { return k_ > regular_; }
  // Time of the pending output point; only when !Done().
  double Next() const { return k_ == regular_ ? t1_ : t0_ + static_cast<double>(k_) * dt_; }
  void Advance() { ++k_; }

 private:
  double t0_, t1_, dt_;
  long k_ = 0;
  long regular_ = 0;  // number of regular points; index regular_ is t1
};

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
