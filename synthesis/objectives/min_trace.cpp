// min-trace: the least tr P meeting the condition for the requested Q.
#include "synthesis/objectives/objective.h"

namespace concord::synthesis {

namespace {

class MinTrace final : public ObjectivePiece {
 public:
  Objective id() const override { return Objective::kMinTrace; }
  std::shared_ptr<const nlp::CostTerm> SlackCost(const ScalarIndex& x) const override {
    return TraceCost(ToString(id()), x.n, x.p);
  }
  double MinorsCost(const nlp::ConstVectorRef&, const ScalarIndex&,
                    const std::function<Eigen::MatrixXd()>& P) const override {
    return P().trace();
  }
  double EigenvalueCost(const EigenPoint& e) const override { return e.P.trace(); }
  double Value(const Certificate& c) const override { return c.trace; }
};

}  // namespace

const ObjectivePiece& MinTraceObjective() {
  static const MinTrace piece;
  return piece;
}

}  // namespace concord::synthesis
