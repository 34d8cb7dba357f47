// Helpers for writing an integrator backend: finiteness, step-end coincidence, closing in on a
// failing evaluation, and the failure messages every backend words the same way.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace concord::ode {

// The source named by the InputErrors of a run given a malformed problem or a system the backend
// cannot take.
inline constexpr const char* kRunSource = "ode::Driver::Run";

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
  long retries_left_ = 1000;  // bounds the work spent closing in over one piece of a run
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

}  // namespace concord::ode
