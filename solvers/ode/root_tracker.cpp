#include "solvers/ode/root_tracker.h"

#include <string>

#include "solvers/common/errors.h"
#include "solvers/ode/backend_support.h"

namespace concord::ode::detail {

RootTracker::RootTracker(OdeSystem& system) : system_(system), count_(system.RootCount()) {
  if (count_ < 0)
    throw InputError(kRunSource, "system.RootCount()", "must be >= 0, got " + std::to_string(count_));
  dir_.resize(count_);
  for (int k = 0; k < count_; ++k) {
    const int d = system.RootDirection(k);
    dir_[k] = d > 0 ? 1 : (d < 0 ? -1 : 0);
  }
  ref_sign_.assign(count_, 0);
  g_ref_.assign(count_, 0.0);
  g_now_ = g_lo_ = g_hi_ = g_mid_ = g_ref_;
}

bool RootTracker::Eval(double t, const double* y, std::vector<double>& g) {
  ++evaluations_;
  return system_.Roots(t, y, g.data()) && AllFinite(g.data(), count_);
}

bool RootTracker::Reset(double t, const double* y) {
  if (count_ == 0) return true;
  if (!Eval(t, y, g_ref_)) return false;
  for (int k = 0; k < count_; ++k) ref_sign_[k] = g_ref_[k] > 0 ? 1 : (g_ref_[k] < 0 ? -1 : 0);
  return true;
}

int RootTracker::Crossing(int k, double g) const {
  if (ref_sign_[k] == 0) return 0;
  const int s = g > 0 ? 1 : (g < 0 ? -1 : 0);
  if (s == ref_sign_[k]) return 0;
  const int d = s > ref_sign_[k] ? 1 : -1;
  return (dir_[k] == 0 || dir_[k] == d) ? d : 0;
}

RootTracker::Check RootTracker::Step(double t, const double* y) {
  if (count_ == 0) return Check::kNone;
  if (!Eval(t, y, g_now_)) return Check::kNonFinite;
  for (int k = 0; k < count_; ++k)
    if (Crossing(k, g_now_[k]) != 0) return Check::kCrossed;
  // No event: this point is the new reference (wrong-direction changes move it along).
  for (int k = 0; k < count_; ++k) {
    const int s = g_now_[k] > 0 ? 1 : (g_now_[k] < 0 ? -1 : 0);
    if (s != 0) ref_sign_[k] = s;
    g_ref_[k] = g_now_[k];
  }
  return Check::kNone;
}

}  // namespace concord::ode::detail
