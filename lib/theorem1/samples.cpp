#include "lib/theorem1/samples.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace concord {

double FixedNetworkUntil(const SimulationResult& r) {
  double until = std::numeric_limits<double>::infinity();
  for (const auto& iso : r.events.isolations) until = std::min(until, iso.t);
  for (const auto& e : r.events.edits)
    if (!e.applied.empty()) until = std::min(until, e.t);
  return until;
}

ClosedLoopSamples::ClosedLoopSamples(const Scenario& s, const SimulationResult& r)
    : r_(r), platoon_(BuildPlatoon(s)), law_(MakeLaw(s.law, r.n, r.m)),
      layout_(r.n, r.followers, static_cast<int>(law_->AdaptiveStates().size())) {
  sys_ = std::make_unique<PlatoonSystem>(platoon_, *law_);
  coupling_ = law_->AdaptiveIndex(AdaptiveRole::kCouplingGain);
  feedback_ = law_->AdaptiveIndex(AdaptiveRole::kFeedbackGain);
  ydot_.resize(sys_->StateSize());
  const Trajectory& tr = r.trajectory;
  const double until = FixedNetworkUntil(r);
  while (count_ < tr.size() && tr.t[count_] < until) ++count_;
}

void ClosedLoopSamples::At(std::size_t k) {
  const Trajectory& tr = r_.trajectory;
  Set(tr.t[k], tr.y.data() + k * tr.state_size, tr.u.data() + k * tr.inputs);
}

void ClosedLoopSamples::Set(double t, const double* y, const double* u) {
  t_ = t;
  y_ = y;
  u_ = u;
  const double h = 1e-9 * std::max(1.0, std::abs(t_));
  sys_->BeginSegment(t_, t_ + h);  // the piece just after t
  sys_->Rhs(t_, y_, ydot_.data());
}

double ClosedLoopSamples::Xi(int i, int j) const {
  return y_[layout_.Robot(i, j)] - y_[layout_.Leader(j)] - platoon_.followers[i - 1].offset(j);
}

}  // namespace concord
