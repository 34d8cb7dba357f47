#include "studies/verify/checks/eq09_lyapunov.h"

#include <utility>

#include <fmt/format.h>

namespace concord {

namespace {

// The output-time intervals where V-dot > 0, the first 8 of them as text.
std::string PositiveIntervals(const LyapunovSeries& L) {
  std::vector<std::pair<double, double>> intervals;
  for (std::size_t k = 0; k < L.t.size(); ++k)
    if (L.Vdot[k] > 0) {
      if (!intervals.empty() && k > 0 && L.Vdot[k - 1] > 0) intervals.back().second = L.t[k];
      else intervals.emplace_back(L.t[k], L.t[k]);
    }
  std::string list;
  for (std::size_t k = 0; k < intervals.size() && k < 8; ++k)
    list += fmt::format("{}[{:.3f}, {:.3f}]", k ? ", " : "", intervals[k].first, intervals[k].second);
  if (intervals.size() > 8) list += fmt::format(" and {} more", intervals.size() - 8);
  return list;
}

void VdotNonpositive(const CheckContext& c, std::vector<ConditionCheck>& out) {
  const Scenario& s = c.scenario;
  const LyapunovSeries& L = c.run->lyapunov;
  const SeriesSummary& sum = c.run->summary;
  const std::size_t positive = sum.vdot_positive;
  const double frac = L.t.empty() ? 0.0 : static_cast<double>(positive) / static_cast<double>(L.t.size());
  const std::string list = PositiveIntervals(L);
  out.push_back(NetworkCheck(
      CheckId::kVdotNonpositive, positive == 0, -sum.vdot_max,
      fmt::format("V-dot > 0 at {:.4g} % of the output times{}{}; max V-dot {:.6g} at t = {:.4g} s "
                  "(law {}, gamma1 {}, gamma2 {}, over 0..{} s)",
                  100.0 * frac, list.empty() ? "" : ", in ", list, sum.vdot_max, sum.vdot_max_t, s.law.name,
                  ToString(s.lyapunov.gamma1), ToString(s.lyapunov.gamma2), c.run->run.integration.t_reached),
      "V of (9), V-dot exact from the right-hand side"));
}

}  // namespace

CheckEntry VdotNonpositiveCheck() {
  return MakeCheck(CheckId::kVdotNonpositive, CheckScope::kNetwork, CheckPhase::kDynamic, CheckLoop::kOnce,
                   "V of (9) with lyapunov.gamma1, gamma2: V-dot <= 0 at every output time (V-dot exact)",
                   VdotNonpositive);
}

}  // namespace concord
