#include "solvers/ode/monotone_quadratures.h"

#include <algorithm>
#include <cmath>

namespace concord::ode::detail {

MonotoneQuadratures::MonotoneQuadratures(int nq, double rtol, double atol, double scale)
    : nq_(nq), rtol_(rtol), atol_(atol), scale_(scale), held_(static_cast<std::size_t>(std::max(nq, 0)), 0.0), start_(held_) {}

void MonotoneQuadratures::Reset() {
  std::fill(held_.begin(), held_.end(), 0.0);
  start_ = held_;
}

double MonotoneQuadratures::Slack(double f) const { return scale_ * (atol_ + rtol_ * std::abs(f)); }

bool MonotoneQuadratures::AtStepEnd(const double* q) {
  for (int k = 0; k < nq_; ++k) {
    const double f = held_[k];
    if (std::isnan(q[k])) continue;  // not finite: the backends' and the driver's checks say so
    if (f - q[k] > Slack(f)) {
      fall_ = {k, f, q[k], Slack(f)};
      return false;
    }
  }
  start_ = held_;
  bool held = false;
  for (int k = 0; k < nq_; ++k) {
    if (q[k] >= held_[k] || std::isnan(q[k])) {
      held_[k] = q[k];
    } else {
      held = true;  // within the slack: keep the larger value accepted before
    }
  }
  if (held) ++held_steps_;
  return true;
}

void MonotoneQuadratures::FloorSample(double* q) const {
  for (int k = 0; k < nq_; ++k)
    if (q[k] < start_[k]) q[k] = start_[k];
}

}  // namespace concord::ode::detail
