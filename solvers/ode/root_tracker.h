// Location of state events on a backend's steps, for the backends that do not find roots
// themselves: the driver checks the signs at each step end and refines a crossing on the
// backend's state inside the step.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "solvers/ode/integrator.h"

namespace concord::ode::detail {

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
  // state_at(s, y_out) (the backend's state inside its last step). Returns the time just past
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

}  // namespace concord::ode::detail
