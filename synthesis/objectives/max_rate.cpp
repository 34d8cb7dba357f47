// max-rate: the largest η = λ_min(Q) / λ_max(P) (Remark 2) with λ_min(Q) = q >= the floor qmin
// and λ_max(P) <= t. The ratio −q/t itself is the cost: its epigraph form (max η with
// q − η t >= 0) is bilinear and failed on many requests (docs/synthesis.md).
#include <fmt/format.h>

#include "solvers/linalg/certificates.h"
#include "synthesis/objectives/objective.h"

namespace concord::synthesis {

namespace {

class MaxRate final : public ObjectivePiece {
 public:
  Objective id() const override { return Objective::kMaxRate; }
  Scalars Layout(const SynthOptions&) const override {
    Scalars s;
    s.q = true;
    s.t = true;
    return s;
  }
  std::optional<double> QFloor(const SynthOptions& o) const override { return o.qmin; }
  std::shared_ptr<const nlp::CostTerm> SlackCost(const ScalarIndex& x) const override {
    return RatioCost(ToString(id()), x.q, x.t, -1.0);
  }
  double MinorsCost(const nlp::ConstVectorRef& x, const ScalarIndex& at,
                    const std::function<Eigen::MatrixXd()>&) const override {
    return -x(at.q) / x(at.t);
  }
  double EigenvalueCost(const EigenPoint& e) const override { return -e.admitted_qmin() / e.lambda_max(); }
  double Value(const Certificate& c) const override { return c.rate; }
  std::string Unmet(const Certificate& c, const SynthOptions& o, double) const override {
    if (std::string why = UnmetQLevel(c); !why.empty()) return why;
    const double floor = o.Q ? linalg::MinEigSym(*o.Q) : o.qmin;
    if (c.qmin_admitted < floor * (1 - 1e-9))
      return fmt::format("lambda_min(Q) {:.6g} below the floor {:.6g}", c.qmin_admitted, floor);
    return "";
  }
  // No variable holds η: a rate beyond the box counts as reaching it.
  bool BeyondBox(double value, double bound) const override { return value >= 0.99 * bound; }
  // The Riccati start admits far less than the floor for some robots; the backend's own max-qmin
  // answer meets it with room (docs/synthesis.md, "Starting points").
  bool OwnStart(bool gradient, bool minors) const override { return gradient || minors; }
};

}  // namespace

const ObjectivePiece& MaxRateObjective() {
  static const MaxRate piece;
  return piece;
}

}  // namespace concord::synthesis
