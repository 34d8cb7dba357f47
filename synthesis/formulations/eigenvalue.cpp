// The eigenvalue formulation, for derivative-free backends on problems that do not reduce to
// blocks of size <= 2: x = vech(Z), P = T (I + Z) Tᵀ (T = I: a neutral start), with the eigenvalue
// functions themselves as constraints and objective. They are not smooth where eigenvalues repeat,
// and COBYLA stopped short of the optimum or at infeasible points on the paper's robots solved in
// full, so its answers here are reported `feasible` at best (the NLP backend says so).
#include <memory>

#include "solvers/linalg/certificates.h"
#include "synthesis/formulations/formulation.h"
#include "synthesis/poly.h"
#include "synthesis/symmetric.h"

namespace concord::synthesis {

namespace {

class EigenFunction {
 public:
  EigenFunction(const FormulationInput& in, Eigen::MatrixXd T)
      : A_(in.A), B_(in.B), Q_(in.Q), T_(std::move(T)), form_(in.form), objective_(in.objective),
        o_(in.options), scalars_(in.objective.Layout(in.options)) {}
  int Rows() const { return scalars_.unit_upper ? 3 : 2; }
  Eigen::MatrixXd P(const nlp::ConstVectorRef& x) const {
    const int n = static_cast<int>(A_.rows());
    Eigen::MatrixXd Z = Eigen::MatrixXd::Identity(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) {
        Z(i, j) += x(VechIndex(i, j));
        if (i != j) Z(j, i) = Z(i, j);
      }
    return Sym(T_ * Z * T_.transpose());
  }
  // g = [λ_min(P) − ε, the condition's margin, (1 − λ_max(P) when normalising)], all >= 0. With a
  // variable Q the margin is the admitted λ_min(Q) above the floor (ε without one).
  void Constraints(const nlp::ConstVectorRef& x, nlp::VectorRef g) const {
    const Eigen::MatrixXd P = this->P(x);
    const Eigen::VectorXd ev = linalg::SymmetricPartEigenvalues(P);
    g(0) = ev(0) - o_.epsilon;
    const double qa = form_.AdmittedQmin(A_, B_, P);
    if (scalars_.q) {
      g(1) = qa - objective_.QFloor(o_).value_or(o_.epsilon);
    } else {
      g(1) = -linalg::MaxEigSym(form_.Matrix(A_, B_, P) + Q_) - o_.epsilon;
    }
    if (g.size() > 2) g(2) = 1.0 - ev(ev.size() - 1);
  }
  double Cost(const nlp::ConstVectorRef& x) const {
    const Eigen::MatrixXd P = this->P(x);
    const Eigen::VectorXd ev = linalg::SymmetricPartEigenvalues(P);
    return objective_.EigenvalueCost({P, ev, [&] { return form_.AdmittedQmin(A_, B_, P); }});
  }

 private:
  Eigen::MatrixXd A_, B_, Q_, T_;
  const ConditionForm& form_;
  const ObjectivePiece& objective_;
  SynthOptions o_;
  Scalars scalars_;
};

}  // namespace

Formulation BuildEigenvalue(const FormulationInput& in) {
  const int n = static_cast<int>(in.A.rows());
  const int v = VechSize(n);
  Formulation f;
  f.kind = FormulationKind::kEigenvalue;
  f.problem.AddVariables("Z", v, -in.options.bound, in.options.bound);
  auto fn = std::make_shared<EigenFunction>(in, Eigen::MatrixXd::Identity(n, n));
  f.P = [fn](const Eigen::VectorXd& x) { return fn->P(x); };
  const int rows = fn->Rows();
  nlp::ConstraintFunctions cf;
  cf.value = [fn](const nlp::ConstVectorRef& x, nlp::VectorRef g) { fn->Constraints(x, g); };
  cf.jacobian = [](const nlp::ConstVectorRef&, double*) {};  // derivative-free: never asked
  f.problem.AddConstraint(nlp::MakeConstraint("eigenvalue_margins", Eigen::VectorXd::Zero(rows),
                                              Eigen::VectorXd::Constant(rows, nlp::kInfinity), cf));
  nlp::CostFunctions cost;
  cost.value = [fn](const nlp::ConstVectorRef& x) { return fn->Cost(x); };
  cost.gradient = [](const nlp::ConstVectorRef&, nlp::VectorRef) {};
  f.problem.AddCost(nlp::MakeCost(ToString(in.objective.id()), cost));
  f.problem.SetInitialValues(Eigen::VectorXd::Zero(v));  // Z = 0: P = I
  return f;
}

}  // namespace concord::synthesis
