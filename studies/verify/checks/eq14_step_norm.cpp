#include "studies/verify/checks/eq14_step_norm.h"

#include <algorithm>

#include <fmt/format.h>

#include "studies/verify/checks/eq20_bound.h"

namespace concord {

namespace {

void Step14Norm(const CheckContext& c, std::vector<ConditionCheck>& out) {
  const SeriesSummary& sum = c.run->summary;
  const std::size_t samples = c.run->bound.t.size();
  const double K = std::max<double>(1.0, static_cast<double>(samples));
  out.push_back(NetworkCheck(CheckId::kStep14Norm, sum.step14_inside == samples,
                             std::min(sum.step14_min, 1.0 - sum.step14_max),
                             fmt::format("||(c + w)(L + G) + (c - gamma1)(L + G)^2|| in [{:.6g}, {:.6g}]; inside (0, 1) at "
                                         "{:.4g} % of the output times{}",
                                         sum.step14_min, sum.step14_max, 100.0 * sum.step14_inside / K,
                                         IterativeNote(c.run->bound, "the norm", c.run->bound.step14_certified,
                                                       c.run->bound.step14_refined, "inside (0, 1)")),
                             "spectral norm of the N x N matrix"));
}

}  // namespace

CheckEntry Step14NormCheck() {
  return MakeCheck(CheckId::kStep14Norm, CheckScope::kNetwork, CheckPhase::kDynamic, CheckLoop::kOnce,
                   "the step before (14): |(c + w)(L + G) + (c - gamma1)(L + G)^2| inside (0, 1) at every output time",
                   Step14Norm);
}

}  // namespace concord
