// max-qmin: the largest λ_min(Q) with Q = q I, q a variable; with normalise, under λ_max(P) <= 1
// (without it the proof form's supremum is unbounded: ProofForm::Analytic).
#include <fmt/format.h>

#include "solvers/linalg/certificates.h"
#include "synthesis/objectives/objective.h"
#include "synthesis/poly.h"

namespace concord::synthesis {

namespace {

class MaxQmin final : public ObjectivePiece {
 public:
  Objective id() const override { return Objective::kMaxQmin; }
  Scalars Layout(const SynthOptions& o) const override {
    Scalars s;
    s.q = true;
    s.unit_upper = o.normalise;
    return s;
  }
  std::shared_ptr<const nlp::CostTerm> SlackCost(const ScalarIndex& x) const override {
    return MakePolyCost(ToString(id()), Poly::Variable(x.q, -1.0));
  }
  double MinorsCost(const nlp::ConstVectorRef& x, const ScalarIndex& at,
                    const std::function<Eigen::MatrixXd()>&) const override {
    return -x(at.q);
  }
  double EigenvalueCost(const EigenPoint& e) const override { return -e.admitted_qmin(); }
  double Value(const Certificate& c) const override { return c.qmin_admitted; }
  std::string Unmet(const Certificate& c, const SynthOptions& o, double lambda_max) const override {
    if (std::string why = UnmetQLevel(c); !why.empty()) return why;
    if (o.normalise && lambda_max > 1.0 + 1e-9) return fmt::format("lambda_max(P) = {:.9g} > 1 (normalised)", lambda_max);
    return "";
  }
  std::optional<double> Supremum(double value) const override { return value; }
  double StartingQ(const Eigen::MatrixXd&) const override { return 1.0; }
  // Normalised: start inside λ_max(P) <= 1.
  void AdjustStart(Eigen::MatrixXd& P0, const SynthOptions& o) const override {
    if (!o.normalise) return;
    const double l = linalg::MaxEigSym(P0);
    if (l > 0) P0 /= (1.2 * l);
  }
  bool OwnStart(bool, bool) const override { return false; }  // it is what the others start from
};

}  // namespace

const ObjectivePiece& MaxQminObjective() {
  static const MaxQmin piece;
  return piece;
}

}  // namespace concord::synthesis
