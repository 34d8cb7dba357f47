#include "synthesis/objectives/objective.h"

#include <algorithm>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "solvers/linalg/certificates.h"
#include "synthesis/poly.h"

namespace concord::synthesis {

std::string ObjectivePiece::Unmet(const Certificate& c, const SynthOptions& o, double) const {
  if (!(c.condition_max_eig < 0))
    return fmt::format("the {} inequality fails: lambda_max(M(P) + Q) = {:.3e} >= 0", o.form, c.condition_max_eig);
  return "";
}

double ObjectivePiece::StartingQ(const Eigen::MatrixXd& Qreq) const { return linalg::MinEigSym(Qreq); }

std::string UnmetQLevel(const Certificate& c) {
  if (!(c.qmin_admitted > 0))
    return fmt::format("P admits no Q > 0 (largest lambda_min(Q) {:.3e})", c.qmin_admitted);
  return "";
}

const ObjectivePiece& ObjectiveOf(Objective objective) {
  switch (objective) {
    case Objective::kFeasible: return FeasibleObjective();
    case Objective::kMaxQmin: return MaxQminObjective();
    case Objective::kMaxRate: return MaxRateObjective();
    case Objective::kMinTrace: return MinTraceObjective();
    case Objective::kMinCond: return MinCondObjective();
  }
  CONCORD_THROW_UNLESS(false, "unknown Objective");
}

std::shared_ptr<const nlp::CostTerm> RatioCost(const std::string& name, int a, int b, double c) {
  nlp::CostFunctions cf;
  cf.value = [a, b, c](const nlp::ConstVectorRef& x) { return c * x(a) / x(b); };
  cf.gradient = [a, b, c](const nlp::ConstVectorRef& x, nlp::VectorRef g) {
    g(a) = c / x(b);
    g(b) = -c * x(a) / (x(b) * x(b));
  };
  cf.hessian_pattern = {{std::max(a, b), std::min(a, b)}, {b, b}};
  cf.hessian = [a, b, c](const nlp::ConstVectorRef& x, double* h) {
    const double d = x(b);
    h[0] = -c / (d * d);
    h[1] = 2.0 * c * x(a) / (d * d * d);
  };
  return nlp::MakeCost(name, cf);
}

std::shared_ptr<const nlp::CostTerm> TraceCost(const std::string& name, int n, int first) {
  Poly cost;
  for (int i = 0; i < n; ++i) cost += Poly::Variable(first + VechIndex(i, i));
  return MakePolyCost(name, cost);
}

}  // namespace concord::synthesis
