// The Cholesky-slack formulation, for the gradient backends: every matrix inequality N > 0 is an
// equality N = S Sᵀ with a lower-triangular slack S, so the problem is smooth with exact
// derivatives (synthesis/poly.h). Each piece adds its variables, its constraint and its start;
// pieces find each other's variables by block name, as ifopt's constraint sets find variable sets.
#include <algorithm>
#include <string>

#include "synthesis/formulations/formulation.h"
#include "synthesis/poly.h"
#include "synthesis/symmetric.h"

namespace concord::synthesis {

namespace {

class SlackProblem {
 public:
  explicit SlackProblem(const FormulationInput& in)
      : in(in), n(static_cast<int>(in.A.rows())), v(VechSize(n)), I(Eigen::MatrixXd::Identity(n, n)) {}

  const FormulationInput& in;
  const int n, v;
  const Eigen::MatrixXd I;
  nlp::Problem nlp;

  void Add(const std::string& name, int size, double lower, double upper) { nlp.AddVariables(name, size, lower, upper); }
  void AddMatrix(const std::string& name) { Add(name, v, -in.options.bound, in.options.bound); }
  // The first index of a variable block; -1 when no piece added it.
  int Var(const std::string& name) const {
    for (const auto& b : nlp.VariableBlocks())
      if (b.name == name) return b.range.offset;
    return -1;
  }
  PolyMatrix P() const { return SymmetricVariable(n, Var("P")); }
  PolyMatrix Lower(const std::string& name) const { return LowerTriangularVariable(n, Var(name)); }
  void AddEquality(const std::string& name, const PolyMatrix& gap) {
    nlp.AddConstraint(MakePolyConstraint(name, Vech(gap), Eigen::VectorXd::Zero(v), Eigen::VectorXd::Zero(v)));
  }
};

// P − s I = L Lᵀ: P > 0 with the margin s (ε, or the objective's variable s).
struct PositiveDefinite {
  static void AddVariables(SlackProblem& p) {
    p.AddMatrix("P");
    p.AddMatrix("L");
  }
  static void AddConstraint(SlackProblem& p) {
    const PolyMatrix L = p.Lower("L");
    PolyMatrix gap = Add(p.P(), Multiply(L, Transpose(L)), -1.0);
    const int s = p.Var("s");
    for (int i = 0; i < p.n; ++i) gap[i][i] += s >= 0 ? Poly::Variable(s, -1.0) : Poly::Constant(-p.in.options.epsilon);
    p.AddEquality("P_minus_sI_eq_LLt", gap);
  }
  static void Start(const SlackProblem& p, Eigen::VectorXd& x, const Eigen::MatrixXd& P0) {
    SetLower(x, p.Var("P"), P0);  // vech of a symmetric matrix = its lower triangle
    const int s = p.Var("s");
    const double margin = s >= 0 ? x(s) : p.in.options.epsilon;
    SetLower(x, p.Var("L"), ClippedCholesky(P0 - margin * p.I, 1e-6));
  }
};

// −M(P) − Q − ε I = S Sᵀ: the form's condition with margin ε, Q = q I (the objective's variable q)
// or the request's Q.
struct Condition {
  static void AddVariables(SlackProblem& p) { p.AddMatrix("S"); }
  static void AddConstraint(SlackProblem& p) {
    const PolyMatrix M = p.in.form.Matrix(p.in.A, p.in.B, p.P());
    const PolyMatrix S = p.Lower("S");
    PolyMatrix gap = Add(Scale(M, -1.0), Multiply(S, Transpose(S)), -1.0);
    const int q = p.Var("q");
    for (int i = 0; i < p.n; ++i) {
      gap[i][i] += Poly::Constant(-p.in.options.epsilon);
      if (q >= 0) gap[i][i] += Poly::Variable(q, -1.0);
    }
    if (q < 0) gap = Add(gap, FromConstant(p.in.Q), -1.0);
    p.AddEquality("condition_eq_SSt", gap);
  }
  static void Start(const SlackProblem& p, Eigen::VectorXd& x, const Eigen::MatrixXd& P0) {
    const Eigen::MatrixXd M0 = p.in.form.Matrix(p.in.A, p.in.B, P0);
    const int q = p.Var("q");
    const Eigen::MatrixXd Q0 = q >= 0 ? Eigen::MatrixXd(x(q) * p.I) : p.in.Q;
    SetLower(x, p.Var("S"), ClippedCholesky(-M0 - Q0 - p.in.options.epsilon * p.I, 1e-6));
  }
};

// q of Q = q I, above the objective's floor; started at half the λ_min(Q) that P0 admits.
struct QLevel {
  static std::optional<double> Floor(const SlackProblem& p) { return p.in.objective.QFloor(p.in.options); }
  static void AddVariables(SlackProblem& p) { p.Add("q", 1, Floor(p).value_or(-p.in.options.bound), p.in.options.bound); }
  static void Start(const SlackProblem& p, Eigen::VectorXd& x, const Eigen::MatrixXd& P0) {
    x(p.Var("q")) = std::max(0.5 * p.in.form.AdmittedQmin(p.in.A, p.in.B, P0), Floor(p).value_or(0.0));
  }
};

// t I − P = W Wᵀ: λ_max(P) <= t, with t the objective's variable or 1 (normalised).
struct LambdaMaxBound {
  static void AddVariables(SlackProblem& p, bool variable_t) {
    p.AddMatrix("W");
    if (variable_t) p.Add("t", 1, p.in.options.epsilon, p.in.options.bound);
  }
  static void AddConstraint(SlackProblem& p) {
    const PolyMatrix W = p.Lower("W");
    PolyMatrix up = Add(Scale(p.P(), -1.0), Multiply(W, Transpose(W)), -1.0);
    const int t = p.Var("t");
    for (int i = 0; i < p.n; ++i) up[i][i] += t >= 0 ? Poly::Variable(t) : Poly::Constant(1.0);
    p.AddEquality("tI_minus_P_eq_WWt", up);
  }
  static void Start(const SlackProblem& p, Eigen::VectorXd& x, const Eigen::MatrixXd& P0) {
    const int t = p.Var("t");
    const double lmax = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Sym(P0)).eigenvalues().maxCoeff();
    const double t0 = t >= 0 ? 1.5 * lmax : 1.0;
    if (t >= 0) x(t) = t0;
    SetLower(x, p.Var("W"), ClippedCholesky(t0 * p.I - P0, 1e-6));
  }
};

// s of λ_min(P) >= s (the margin of PositiveDefinite), started at half λ_min(P0).
struct LambdaMinVariable {
  static void AddVariables(SlackProblem& p) { p.Add("s", 1, p.in.options.epsilon, p.in.options.bound); }
  static void Start(const SlackProblem& p, Eigen::VectorXd& x, const Eigen::MatrixXd& P0) {
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Sym(P0)).eigenvalues().minCoeff();
    x(p.Var("s")) = std::max(p.in.options.epsilon, 0.5 * lmin);
  }
};

}  // namespace

Formulation BuildCholeskySlacks(const FormulationInput& in, const Eigen::MatrixXd& P0) {
  SlackProblem p(in);
  const Scalars scalars = in.objective.Layout(in.options);
  PositiveDefinite::AddVariables(p);
  Condition::AddVariables(p);
  if (scalars.q) QLevel::AddVariables(p);
  if (scalars.upper()) LambdaMaxBound::AddVariables(p, scalars.t);
  if (scalars.s) LambdaMinVariable::AddVariables(p);

  PositiveDefinite::AddConstraint(p);
  Condition::AddConstraint(p);
  if (scalars.upper()) LambdaMaxBound::AddConstraint(p);
  p.nlp.AddCost(in.objective.SlackCost({p.n, p.Var("P"), p.Var("q"), p.Var("t"), p.Var("s")}));

  // The scalars first: the slacks of P > 0 and of the condition are started consistent with them.
  Eigen::VectorXd x = p.nlp.InitialValues();
  if (scalars.q) QLevel::Start(p, x, P0);
  if (scalars.upper()) LambdaMaxBound::Start(p, x, P0);
  if (scalars.s) LambdaMinVariable::Start(p, x, P0);
  PositiveDefinite::Start(p, x, P0);
  Condition::Start(p, x, P0);
  p.nlp.SetInitialValues(x);

  Formulation f;
  f.kind = FormulationKind::kCholeskySlacks;
  const int first = p.Var("P"), n = p.n;
  f.P = [first, n](const Eigen::VectorXd& x) { return FromVech(x, first, n); };
  f.problem = std::move(p.nlp);
  return f;
}

}  // namespace concord::synthesis
