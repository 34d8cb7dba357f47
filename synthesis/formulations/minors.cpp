// The minor formulation, for derivative-free backends on blocks of size d <= 2 (COBYLA on a
// decoupled problem): smooth in every variable, unlike the eigenvalue functions. A symmetric 2x2
// N is >= 0 iff N00 >= 0, N11 >= 0 and det N >= 0. The third row is det N / ‖N‖_F: in units of N
// (about λ_min(N) when λ_min << λ_max) and smooth where the eigenvalues coincide, as they do at
// many optima here. (The variants tried and their misses: docs/synthesis.md.)
#include <algorithm>
#include <memory>

#include "solvers/linalg/certificates.h"
#include "synthesis/formulations/formulation.h"
#include "synthesis/poly.h"
#include "synthesis/symmetric.h"

namespace concord::synthesis {

namespace {

// x = [vech(P), q, t, s] (the scalars the objective declares); rows >= 0: the minors of
// P − s I (s = ε without the variable), −M(P) − Q − ε I (Q = q I with the variable q), and
// t I − P (or (1 − 1e-8) I − P when normalised).
class MinorFunction {
 public:
  MinorFunction(const FormulationInput& in)
      : A_(in.A), B_(in.B), Q_(in.Q), form_(in.form), objective_(in.objective), o_(in.options),
        scalars_(in.objective.Layout(in.options)) {
    at_.n = static_cast<int>(A_.rows());
    int next = VechSize(at_.n);
    if (scalars_.q) at_.q = next++;
    if (scalars_.t) at_.t = next++;
    if (scalars_.s) at_.s = next++;
    size_ = next;
    blocks_ = 2 + (scalars_.upper() ? 1 : 0);
  }
  int Size() const { return size_; }
  int Rows() const { return blocks_ * (A_.rows() == 1 ? 1 : 3); }
  const ScalarIndex& At() const { return at_; }
  Eigen::MatrixXd P(const nlp::ConstVectorRef& x) const { return FromVech(x, 0, at_.n); }

  void Constraints(const nlp::ConstVectorRef& x, nlp::VectorRef g) const {
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(at_.n, at_.n);
    const Eigen::MatrixXd P = this->P(x);
    int row = 0;
    Psd(P - (at_.s >= 0 ? x(at_.s) : o_.epsilon) * I, g, row);
    const Eigen::MatrixXd Qc =
        at_.q >= 0 ? Eigen::MatrixXd((x(at_.q) + o_.epsilon) * I) : Eigen::MatrixXd(Q_ + o_.epsilon * I);
    Psd(-form_.Matrix(A_, B_, P) - Qc, g, row);
    // Normalised: λ_max(P) <= 1 − 1e-8, inside the certificate's 1 + 1e-9 despite COBYLA's slack.
    if (at_.t >= 0) Psd(x(at_.t) * I - P, g, row);
    else if (blocks_ == 3) Psd((1.0 - 1e-8) * I - P, g, row);
  }
  double Cost(const nlp::ConstVectorRef& x) const {
    return objective_.MinorsCost(x, at_, [&] { return P(x); });
  }

 private:
  static void Psd(const Eigen::MatrixXd& N, nlp::VectorRef g, int& row) {
    g(row++) = N(0, 0);
    if (N.rows() == 1) return;
    g(row++) = N(1, 1);
    const double det = N(0, 0) * N(1, 1) - N(1, 0) * N(0, 1);
    g(row++) = det / std::max(N.norm(), 1e-300);
  }
  Eigen::MatrixXd A_, B_, Q_;
  const ConditionForm& form_;
  const ObjectivePiece& objective_;
  SynthOptions o_;
  Scalars scalars_;
  ScalarIndex at_;
  int size_ = 0, blocks_ = 2;
};

// Bounds and the start: P = I (a neutral point: COBYLA does not start from another backend's
// answer), or start with q, t and s consistent with it.
void Start(const FormulationInput& in, const ScalarIndex& at, const Eigen::MatrixXd* start, Eigen::VectorXd& lo,
           Eigen::VectorXd& x0) {
  const SynthOptions& o = in.options;
  for (int i = 0; i < at.n; ++i) x0(VechIndex(i, i)) = 1.0;  // P = I
  if (at.q >= 0) {
    const std::optional<double> floor = in.objective.QFloor(o);
    if (floor) lo(at.q) = *floor;
    x0(at.q) = floor.value_or(0.0);
  }
  if (at.t >= 0) lo(at.t) = o.epsilon, x0(at.t) = 2.0;
  if (at.s >= 0) lo(at.s) = o.epsilon, x0(at.s) = 0.5;
  if (!start) return;
  SetLower(x0, 0, *start);
  if (at.q >= 0) x0(at.q) = std::max(lo(at.q), in.form.AdmittedQmin(in.A, in.B, *start) - 2 * o.epsilon);
  if (at.t >= 0) x0(at.t) = linalg::MaxEigSym(*start) * (1 + 1e-6);
  if (at.s >= 0) x0(at.s) = std::max(o.epsilon, linalg::MinEigSym(*start) * (1 - 1e-6));
}

}  // namespace

Formulation BuildMinors(const FormulationInput& in, const Eigen::MatrixXd* start) {
  auto fn = std::make_shared<MinorFunction>(in);
  const int size = fn->Size();
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(size, -in.options.bound);
  const Eigen::VectorXd up = Eigen::VectorXd::Constant(size, in.options.bound);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(size);
  Start(in, fn->At(), start, lo, x0);

  Formulation f;
  f.kind = FormulationKind::kMinors;
  f.problem.AddVariables("x", lo, up, x0);
  f.P = [fn](const Eigen::VectorXd& x) { return fn->P(x); };
  f.initial_step.assign(size, 0.5);  // P from I by halves; q, t, s alike
  if (start) {  // a tenth of each variable, as the restarts
    const double scale = std::max(x0.cwiseAbs().maxCoeff(), 1e-12);
    for (int i = 0; i < x0.size(); ++i) f.initial_step[i] = 0.1 * std::max(std::abs(x0(i)), 1e-3 * scale);
  }
  nlp::ConstraintFunctions cf;
  cf.value = [fn](const nlp::ConstVectorRef& x, nlp::VectorRef g) { fn->Constraints(x, g); };
  cf.jacobian = [](const nlp::ConstVectorRef&, double*) {};  // derivative-free: never asked
  f.problem.AddConstraint(nlp::MakeConstraint("psd_minors", Eigen::VectorXd::Zero(fn->Rows()),
                                              Eigen::VectorXd::Constant(fn->Rows(), nlp::kInfinity), cf));
  nlp::CostFunctions cost;
  cost.value = [fn](const nlp::ConstVectorRef& x) { return fn->Cost(x); };
  cost.gradient = [](const nlp::ConstVectorRef&, nlp::VectorRef) {};
  f.problem.AddCost(nlp::MakeCost(ToString(in.objective.id()), cost));
  return f;
}

}  // namespace concord::synthesis
