// min-cond: the least condition number of P, as t / s with s I <= P <= t I. The ratio itself is
// the cost (its epigraph form is bilinear and slower, docs/synthesis.md). The proof form's
// infimum 1 is approached only as P grows without bound, so it is not attained.
#include <algorithm>

#include "synthesis/objectives/objective.h"

namespace concord::synthesis {

namespace {

class MinCond final : public ObjectivePiece {
 public:
  Objective id() const override { return Objective::kMinCond; }
  Scalars Layout(const SynthOptions&) const override {
    Scalars s;
    s.t = true;
    s.s = true;
    return s;
  }
  std::shared_ptr<const nlp::CostTerm> SlackCost(const ScalarIndex& x) const override {
    return RatioCost(ToString(id()), x.t, x.s, 1.0);
  }
  double MinorsCost(const nlp::ConstVectorRef& x, const ScalarIndex& at,
                    const std::function<Eigen::MatrixXd()>&) const override {
    return x(at.t) / x(at.s);
  }
  double EigenvalueCost(const EigenPoint& e) const override {
    return e.lambda_max() / std::max(e.lambda_min(), 1e-300);
  }
  double Value(const Certificate& c) const override { return c.cond; }
};

}  // namespace

const ObjectivePiece& MinCondObjective() {
  static const MinCond piece;
  return piece;
}

}  // namespace concord::synthesis
