// feasible: any P meeting the condition for the requested Q; the answer is "feasible", never
// "optimal". Its value is the largest λ_min(Q) the P found admits.
#include "synthesis/objectives/objective.h"
#include "synthesis/poly.h"

namespace concord::synthesis {

namespace {

class Feasible final : public ObjectivePiece {
 public:
  Objective id() const override { return Objective::kFeasible; }
  bool ConstantCost() const override { return true; }
  std::shared_ptr<const nlp::CostTerm> SlackCost(const ScalarIndex&) const override {
    return MakePolyCost(ToString(id()), Poly());
  }
  // Never a constant for COBYLA, which would stop at once (NLopt is given min-trace anyway).
  double MinorsCost(const nlp::ConstVectorRef&, const ScalarIndex&,
                    const std::function<Eigen::MatrixXd()>& P) const override {
    return P().trace();
  }
  double EigenvalueCost(const EigenPoint&) const override { return 0.0; }
  double Value(const Certificate& c) const override { return c.qmin_admitted; }
  bool ClaimsOptimum() const override { return false; }
};

}  // namespace

const ObjectivePiece& FeasibleObjective() {
  static const Feasible piece;
  return piece;
}

}  // namespace concord::synthesis
