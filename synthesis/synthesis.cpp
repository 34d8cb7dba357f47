#include "synthesis/synthesis.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "lib/model/gains.h"
#include "solvers/linalg/certificates.h"
#include "solvers/linalg/riccati.h"
#include "solvers/nlp/solver.h"
#include "synthesis/poly.h"

namespace concord::synthesis {

namespace {

using Clock = std::chrono::steady_clock;

Eigen::MatrixXd Sym(const Eigen::MatrixXd& M) { return 0.5 * (M + M.transpose()); }

// Cholesky factor of the symmetric part of M with its eigenvalues clipped to >= floor: a start
// for a slack S with S Sᵀ ≈ M (exact where M is comfortably positive definite).
Eigen::MatrixXd ClippedCholesky(const Eigen::MatrixXd& M, double floor) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Sym(M));
  const Eigen::VectorXd d = es.eigenvalues().cwiseMax(floor);
  const Eigen::MatrixXd C = es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
  return Eigen::LLT<Eigen::MatrixXd>(Sym(C)).matrixL();
}

void SetLower(Eigen::VectorXd& x, int first, const Eigen::MatrixXd& L) {
  for (int i = 0; i < L.rows(); ++i)
    for (int j = 0; j <= i; ++j) x(first + VechIndex(i, j)) = L(i, j);
}

Eigen::MatrixXd ProofRiccati(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double q,
                             double* residual = nullptr) {
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols());
  const auto r = linalg::care(A, B, q * Eigen::MatrixXd::Identity(n, n), 0.5 * Eigen::MatrixXd::Identity(m, m));
  if (residual) *residual = r.residual_rel;
  if (r.status != linalg::CareStatus::kOk) return Eigen::MatrixXd();
  return r.x;
}

double Objective(const std::string& objective, const Certificate& c) {
  if (objective == "feasible") return c.qmin_admitted;
  if (objective == "max-qmin") return c.qmin_admitted;
  if (objective == "max-rate") return c.rate;
  if (objective == "min-trace") return c.trace;
  return c.cond;  // min-cond
}

class EigenFunction;
class MinorFunction;

struct Formulation {
  nlp::Problem problem;
  int p_first = 0, q_var = -1, t_var = -1, s_var = -1;
  std::shared_ptr<const EigenFunction> eigen;  // derivative-free: its variables map to P
  std::shared_ptr<const MinorFunction> minors;  // derivative-free, blocks of size <= 2
  std::vector<double> initial_step;             // NLopt's first steps (empty: its default)
};

// P (vech), L with P − s I = L Lᵀ, S with −M(P) − Q − εI = S Sᵀ, and per objective q, t, W, s (max-rate: cost −q/t; min-cond: t/s).
Formulation Build(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const SynthOptions& o,
                  const Eigen::MatrixXd& Qfixed, const Eigen::MatrixXd& P0) {
  const int n = static_cast<int>(A.rows());
  const int v = VechSize(n);
  const double bnd = o.bound, eps = o.epsilon;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Formulation f;
  nlp::Problem& pb = f.problem;
  const bool variable_q = o.objective == "max-qmin" || o.objective == "max-rate";
  const bool upper = o.objective == "max-rate" || o.objective == "min-cond" ||
                     (o.objective == "max-qmin" && o.normalise);
  f.p_first = pb.AddVariables("P", v, -bnd, bnd).offset;
  const int l_first = pb.AddVariables("L", v, -bnd, bnd).offset;
  const int s_first = pb.AddVariables("S", v, -bnd, bnd).offset;
  int w_first = -1;
  if (variable_q) f.q_var = pb.AddVariables("q", 1, o.objective == "max-rate" ? o.qmin : -bnd, bnd).offset;
  if (upper) {
    w_first = pb.AddVariables("W", v, -bnd, bnd).offset;
    if (!(o.objective == "max-qmin")) f.t_var = pb.AddVariables("t", 1, eps, bnd).offset;
  }
  if (o.objective == "min-cond") {
    f.s_var = pb.AddVariables("s", 1, eps, bnd).offset;
  }

  const PolyMatrix P = SymmetricVariable(n, f.p_first);
  const PolyMatrix L = LowerTriangularVariable(n, l_first);
  const PolyMatrix S = LowerTriangularVariable(n, s_first);
  // P − s I − L Lᵀ = 0 (s = ε, or the variable s of min-cond): P > 0 with a margin.
  PolyMatrix lower_gap = Add(P, Multiply(L, Transpose(L)), -1.0);
  for (int i = 0; i < n; ++i)
    lower_gap[i][i] += f.s_var >= 0 ? Poly::Variable(f.s_var, -1.0) : Poly::Constant(-eps);
  pb.AddConstraint(MakePolyConstraint("P_minus_sI_eq_LLt", Vech(lower_gap), Eigen::VectorXd::Zero(v),
                                      Eigen::VectorXd::Zero(v)));
  // −M(P) − Q − ε I − S Sᵀ = 0: the condition with margin ε.
  PolyMatrix M;
  if (o.form == "form8") {
    M = Add(Add(MulConstLeft(A, P), MulConstRight(P, A.transpose())), FromConstant(2.0 * B * B.transpose()), -1.0);
  } else {
    M = Add(Add(MulConstLeft(A.transpose(), P), MulConstRight(P, A)),
            Multiply(P, MulConstLeft(2.0 * B * B.transpose(), P)), -1.0);
  }
  PolyMatrix gap = Add(Scale(M, -1.0), Multiply(S, Transpose(S)), -1.0);
  for (int i = 0; i < n; ++i) {
    gap[i][i] += Poly::Constant(-eps);
    if (variable_q) gap[i][i] += Poly::Variable(f.q_var, -1.0);
  }
  if (!variable_q) gap = Add(gap, FromConstant(Qfixed), -1.0);
  pb.AddConstraint(MakePolyConstraint("condition_eq_SSt", Vech(gap), Eigen::VectorXd::Zero(v), Eigen::VectorXd::Zero(v)));
  // t I − P − W Wᵀ = 0 (t = 1 when normalising): λ_max(P) <= t.
  if (upper) {
    const PolyMatrix W = LowerTriangularVariable(n, w_first);
    PolyMatrix up = Add(Scale(P, -1.0), Multiply(W, Transpose(W)), -1.0);
    for (int i = 0; i < n; ++i) up[i][i] += f.t_var >= 0 ? Poly::Variable(f.t_var) : Poly::Constant(1.0);
    pb.AddConstraint(MakePolyConstraint("tI_minus_P_eq_WWt", Vech(up), Eigen::VectorXd::Zero(v), Eigen::VectorXd::Zero(v)));
  }

  Poly cost;
  if (o.objective == "max-qmin") cost = Poly::Variable(f.q_var, -1.0);
  if (o.objective == "min-trace")
    for (int i = 0; i < n; ++i) cost += Poly::Variable(f.p_first + VechIndex(i, i));
  // The ratios themselves as costs: max-rate −q/t, min-cond t/s (t, s >= ε > 0). Their epigraph
  // forms (max η with q − η t >= 0; min κ with κ s − t >= 0) are bilinear: the first failed on 12
  // of 60 form8 requests (masses 0.2-10, floors 10-90% of the supremum; restoration failed or
  // local infeasibility, the paper's m = 0.2 among them), the second on 1 of 36 min-cond requests
  // and took twice the iterations (4966 vs 2311 in all, at most 617 vs 275); with the ratio costs
  // all were solved.
  // Proof min-cond (infimum 1, not attained) is the slowest request: at m = 0.2, 222 iterations,
  // 0.106 s inside Ipopt and 0.004 s in our evaluations. cond(P) reaches 1.0097 in 47 iterations;
  // the other ~175 run at mu = 2.5e-9 with the Hessian regularised in nearly every one (lg(rg)
  // -4 to -8: the Lagrangian's Hessian has the wrong inertia), gaining about 1e-7 in cond each, until the box on S stops P at
  // λ(P) ≈ 1414 (cond 1.00072). Posing it at a fixed scale instead was worse, so it is not used:
  // P = T P̂ with λ_max(P̂) <= 1 and cost −λ_min(P̂) (the condition divided by T² is the proof form
  // of (A / T, B, Q / T²)) took 10-654 iterations for T = 30-1e4 with no pattern (L and W are both
  // singular at P̂ ≈ I); with tr P̂ = n instead of the W slack, 95-3000 and failures at T = 1e4.
  if (o.objective == "max-rate" || o.objective == "min-cond") {
    const bool rate = o.objective == "max-rate";
    const int a = rate ? f.q_var : f.t_var, b = rate ? f.t_var : f.s_var;
    const double c = rate ? -1.0 : 1.0;  // cost c a / b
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
    pb.AddCost(nlp::MakeCost(o.objective, cf));
  } else {
    pb.AddCost(MakePolyCost(o.objective, cost));
  }

  // Start from P0 with every slack consistent where it can be.
  Eigen::VectorXd x = pb.InitialValues();
  SetLower(x, f.p_first, P0);  // vech of a symmetric matrix = its lower triangle
  SetLower(x, l_first, ClippedCholesky(P0 - eps * I, 1e-6));
  const Eigen::MatrixXd M0 = ConditionMatrix(o.form, A, B, P0);
  const double lmax = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Sym(P0)).eigenvalues().maxCoeff();
  double q0 = 0.0;
  if (variable_q) {
    q0 = std::max(0.5 * AdmittedQmin(o.form, A, B, P0), o.objective == "max-rate" ? o.qmin : 0.0);
    x(f.q_var) = q0;
  }
  const Eigen::MatrixXd Q0 = variable_q ? Eigen::MatrixXd(q0 * I) : Qfixed;
  SetLower(x, s_first, ClippedCholesky(-M0 - Q0 - eps * I, 1e-6));
  if (upper) {
    const double t0 = f.t_var >= 0 ? 1.5 * lmax : 1.0;
    if (f.t_var >= 0) x(f.t_var) = t0;
    SetLower(x, w_first, ClippedCholesky(t0 * I - P0, 1e-6));
  }
  if (f.s_var >= 0) {
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Sym(P0)).eigenvalues().minCoeff();
    x(f.s_var) = std::max(eps, 0.5 * lmin);
    SetLower(x, l_first, ClippedCholesky(P0 - x(f.s_var) * I, 1e-6));
  }
  pb.SetInitialValues(x);
  return f;
}

// Derivative-free formulation (COBYLA) for problems that do not reduce to blocks of size <= 2:
// x = vech(Z), P = T (I + Z) Tᵀ (T = I: a neutral start), with the eigenvalue functions themselves
// as constraints and objective. They are not smooth where eigenvalues repeat, and on the paper's
// robots (solved in full, decouple = false) COBYLA stopped short of the optimum by far more than
// 1e-4 or at infeasible points, so its answers here are reported `feasible` at best.
class EigenFunction {
 public:
  EigenFunction(Eigen::MatrixXd A, Eigen::MatrixXd B, SynthOptions o, Eigen::MatrixXd Q, Eigen::MatrixXd T)
      : A_(std::move(A)), B_(std::move(B)), o_(std::move(o)), Q_(std::move(Q)), T_(std::move(T)) {}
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
  // g = [λ_min(P) − ε, condition margin, (λ_max(P) <= 1 when normalising)], all >= 0.
  void Constraints(const nlp::ConstVectorRef& x, nlp::VectorRef g) const {
    const Eigen::MatrixXd P = this->P(x);
    const Eigen::VectorXd ev = linalg::SymmetricPartEigenvalues(P);
    g(0) = ev(0) - o_.epsilon;
    const double qa = AdmittedQmin(o_.form, A_, B_, P);
    if (o_.objective == "max-qmin") {
      g(1) = qa - o_.epsilon;
    } else if (o_.objective == "max-rate") {
      g(1) = qa - o_.qmin;
    } else {
      g(1) = -linalg::MaxEigSym(ConditionMatrix(o_.form, A_, B_, P) + Q_) - o_.epsilon;
    }
    if (g.size() > 2) g(2) = 1.0 - ev(ev.size() - 1);
  }
  double Cost(const nlp::ConstVectorRef& x) const {
    const Eigen::MatrixXd P = this->P(x);
    const Eigen::VectorXd ev = linalg::SymmetricPartEigenvalues(P);
    if (o_.objective == "max-qmin") return -AdmittedQmin(o_.form, A_, B_, P);
    if (o_.objective == "max-rate") return -AdmittedQmin(o_.form, A_, B_, P) / ev(ev.size() - 1);
    if (o_.objective == "min-trace") return P.trace();
    if (o_.objective == "min-cond") return ev(ev.size() - 1) / std::max(ev(0), 1e-300);
    return 0.0;
  }

 private:
  Eigen::MatrixXd A_, B_;
  SynthOptions o_;
  Eigen::MatrixXd Q_, T_;
};

Formulation BuildDerivativeFree(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const SynthOptions& o,
                                const Eigen::MatrixXd& Qfixed) {
  const int n = static_cast<int>(A.rows());
  const int v = VechSize(n);
  Formulation f;
  // P = I + Z from Z = 0: a neutral start (COBYLA does not start from another backend's answer).
  f.p_first = f.problem.AddVariables("Z", v, -o.bound, o.bound).offset;
  auto fn = std::make_shared<EigenFunction>(A, B, o, Qfixed, Eigen::MatrixXd::Identity(n, n));
  f.eigen = fn;
  const int rows = o.objective == "max-qmin" && o.normalise ? 3 : 2;
  nlp::ConstraintFunctions cf;
  cf.value = [fn](const nlp::ConstVectorRef& x, nlp::VectorRef g) { fn->Constraints(x, g); };
  cf.jacobian = [](const nlp::ConstVectorRef&, double*) {};  // derivative-free: never asked
  f.problem.AddConstraint(nlp::MakeConstraint("eigenvalue_margins", Eigen::VectorXd::Zero(rows),
                                              Eigen::VectorXd::Constant(rows, nlp::kInfinity), cf));
  nlp::CostFunctions cost;
  cost.value = [fn](const nlp::ConstVectorRef& x) { return fn->Cost(x); };
  cost.gradient = [](const nlp::ConstVectorRef&, nlp::VectorRef) {};
  f.problem.AddCost(nlp::MakeCost(o.objective, cost));
  f.problem.SetInitialValues(Eigen::VectorXd::Zero(v));  // Z = 0: P = P0
  return f;
}

// Derivative-free formulation for blocks of size d <= 2 (COBYLA on a decoupled problem): smooth
// in every variable, unlike the eigenvalue functions. A symmetric 2x2 N is >= 0 iff N00 >= 0,
// N11 >= 0 and det N >= 0. The third row is det N / ‖N‖_F: in units of N (about λ_min(N) when
// λ_min << λ_max) and smooth where the eigenvalues coincide, as they do at many optima here.
// On a probe of 180 requests (masses 0.2-10, floors 10-90% of the supremum, against Ipopt) it
// missed 2 (form8 feasible and min-trace at m = 5, 50%: COBYLA stops at an infeasible point,
// reported failed). Worse: det N itself (15 missed: too small near P = 0 to keep COBYLA out of
// an indefinite P), det N / tr N, λ_min(N) in closed form, P = L Lᵀ + εI (25 missed, mostly at
// the evaluation limit). Variables: vech(P), then q
// (max-qmin, max-rate), t (max-rate, min-cond: λ_max(P) <= t), s (min-cond: λ_min(P) >= s). The
// start is P = I, a neutral point (COBYLA does not start from another backend's answer), or `start`.
class MinorFunction {
 public:
  MinorFunction(Eigen::MatrixXd A, Eigen::MatrixXd B, SynthOptions o, Eigen::MatrixXd Q)
      : A_(std::move(A)), B_(std::move(B)), o_(std::move(o)), Q_(std::move(Q)) {
    const int n = static_cast<int>(A_.rows());
    int next = VechSize(n);
    if (o_.objective == "max-qmin" || o_.objective == "max-rate") q_ = next++;
    if (o_.objective == "max-rate" || o_.objective == "min-cond") t_ = next++;
    if (o_.objective == "min-cond") s_ = next++;
    size_ = next;
    blocks_ = 2 + (t_ >= 0 || (o_.objective == "max-qmin" && o_.normalise) ? 1 : 0);
  }
  int Size() const { return size_; }
  int Rows() const { return blocks_ * RowsPerBlock(); }
  int q() const { return q_; }
  int t() const { return t_; }
  int s() const { return s_; }
  Eigen::MatrixXd P(const nlp::ConstVectorRef& x) const {
    const int n = static_cast<int>(A_.rows());
    Eigen::MatrixXd P(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) P(i, j) = P(j, i) = x(VechIndex(i, j));
    return P;
  }
  void Constraints(const nlp::ConstVectorRef& x, nlp::VectorRef g) const {
    const int n = static_cast<int>(A_.rows());
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd P = this->P(x);
    int row = 0;
    Psd(P - (s_ >= 0 ? x(s_) : o_.epsilon) * I, g, row);
    const Eigen::MatrixXd Qc = q_ >= 0 ? Eigen::MatrixXd((x(q_) + o_.epsilon) * I) : Eigen::MatrixXd(Q_ + o_.epsilon * I);
    Psd(-ConditionMatrix(o_.form, A_, B_, P) - Qc, g, row);
    // Normalised: λ_max(P) <= 1 − 1e-8, inside the certificate's 1 + 1e-9 despite COBYLA's slack.
    if (t_ >= 0) Psd(x(t_) * I - P, g, row);
    else if (blocks_ == 3) Psd((1.0 - 1e-8) * I - P, g, row);
  }
  double Cost(const nlp::ConstVectorRef& x) const {
    if (o_.objective == "max-qmin") return -x(q_);
    if (o_.objective == "max-rate") return -x(q_) / x(t_);
    if (o_.objective == "min-cond") return x(t_) / x(s_);
    return P(x).trace();  // min-trace; feasible (a constant cost would stop COBYLA at once)
  }

 private:
  int RowsPerBlock() const { return A_.rows() == 1 ? 1 : 3; }
  void Psd(const Eigen::MatrixXd& N, nlp::VectorRef g, int& row) const {
    g(row++) = N(0, 0);
    if (N.rows() == 1) return;
    g(row++) = N(1, 1);
    const double det = N(0, 0) * N(1, 1) - N(1, 0) * N(0, 1);
    g(row++) = det / std::max(N.norm(), 1e-300);
  }
  Eigen::MatrixXd A_, B_;
  SynthOptions o_;
  Eigen::MatrixXd Q_;
  int q_ = -1, t_ = -1, s_ = -1, size_ = 0, blocks_ = 2;
};

Formulation BuildMinors(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const SynthOptions& o,
                        const Eigen::MatrixXd& Qfixed, const Eigen::MatrixXd* start = nullptr) {
  const int n = static_cast<int>(A.rows());
  auto fn = std::make_shared<MinorFunction>(A, B, o, Qfixed);
  Formulation f;
  const int v = VechSize(n);
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(fn->Size(), -o.bound), up = Eigen::VectorXd::Constant(fn->Size(), o.bound);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(fn->Size());
  for (int i = 0; i < n; ++i) x0(VechIndex(i, i)) = 1.0;  // P = I
  if (fn->q() >= 0) {
    if (o.objective == "max-rate") lo(fn->q()) = o.qmin;
    x0(fn->q()) = o.objective == "max-rate" ? o.qmin : 0.0;
  }
  if (fn->t() >= 0) lo(fn->t()) = o.epsilon, x0(fn->t()) = 2.0;
  if (fn->s() >= 0) lo(fn->s()) = o.epsilon, x0(fn->s()) = 0.5;
  if (start) {  // consistent q and t
    SetLower(x0, 0, *start);
    if (fn->q() >= 0) x0(fn->q()) = std::max(lo(fn->q()), AdmittedQmin(o.form, A, B, *start) - 2 * o.epsilon);
    if (fn->t() >= 0) x0(fn->t()) = linalg::MaxEigSym(*start) * (1 + 1e-6);
    if (fn->s() >= 0) x0(fn->s()) = std::max(o.epsilon, linalg::MinEigSym(*start) * (1 - 1e-6));
  }
  f.p_first = f.problem.AddVariables("x", lo, up, x0).offset;
  f.minors = fn;
  f.initial_step.assign(fn->Size(), 0.5);  // P from I by halves; q, t, s alike
  if (start) {  // a tenth of each variable, as the restarts
    const double scale = std::max(x0.cwiseAbs().maxCoeff(), 1e-12);
    for (int i = 0; i < x0.size(); ++i) f.initial_step[i] = 0.1 * std::max(std::abs(x0(i)), 1e-3 * scale);
  }
  (void)v;
  nlp::ConstraintFunctions cf;
  cf.value = [fn](const nlp::ConstVectorRef& x, nlp::VectorRef g) { fn->Constraints(x, g); };
  cf.jacobian = [](const nlp::ConstVectorRef&, double*) {};  // derivative-free: never asked
  f.problem.AddConstraint(nlp::MakeConstraint("psd_minors", Eigen::VectorXd::Zero(fn->Rows()),
                                              Eigen::VectorXd::Constant(fn->Rows(), nlp::kInfinity), cf));
  nlp::CostFunctions cost;
  cost.value = [fn](const nlp::ConstVectorRef& x) { return fn->Cost(x); };
  cost.gradient = [](const nlp::ConstVectorRef&, nlp::VectorRef) {};
  f.problem.AddCost(nlp::MakeCost(o.objective, cost));
  return f;
}

// A starting P: the proof form's Riccati solution, or its inverse for form8 (which then
// satisfies A Y + Y Aᵀ − 2 B Bᵀ = −Y Q Y < 0).
Eigen::MatrixXd StartingP(const std::string& form, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double q) {
  const Eigen::MatrixXd X = ProofRiccati(A, B, std::max(q, 1e-3));
  if (X.size() == 0) return Eigen::MatrixXd::Identity(A.rows(), A.cols());
  if (form == "form8") return Sym(X.inverse());
  return X;
}

Eigen::MatrixXd ExtractP(const Formulation& f, const Eigen::VectorXd& x, int n) {
  if (f.eigen) return f.eigen->P(x);
  if (f.minors) return f.minors->P(x);
  Eigen::MatrixXd P(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) P(i, j) = P(j, i) = x(f.p_first + VechIndex(i, j));
  return P;
}

}  // namespace

Eigen::MatrixXd ConditionMatrix(const std::string& form, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                const Eigen::MatrixXd& P) {
  if (form == "form8") return A * P + P * A.transpose() - 2.0 * B * B.transpose();
  return A.transpose() * P + P * A - 2.0 * P * B * B.transpose() * P;
}

double AdmittedQmin(const std::string& form, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                    const Eigen::MatrixXd& P) {
  return -linalg::MaxEigSym(ConditionMatrix(form, A, B, P));
}

// Why the reduction is exact. Let U be a k x k signed permutation matrix and T = I_d ⊗ U (U ⊗ I_d in
// the blocked ordering). T is orthogonal and commutes with A, B Bᵀ and Q; both condition matrices
// use B only through B Bᵀ, so M(T P Tᵀ) = T M(P) Tᵀ and T P Tᵀ has the spectra of P and of M(P) + Q,
// hence the same feasibility and objective value. Form (8) is convex in P: its constraints are
// LMIs, qa(P) = −λ_max(M(P)) is concave, the trace linear, and the level sets {sI <= P <= κ s I}
// of the condition number and {qa >= η λ_max(P)} of the rate are convex. The proof form is
// convex in Y = P⁻¹: congruence by Y turns M(P) + Q' <= 0 into A Y + Y Aᵀ − 2 B Bᵀ + Y Q' Y <= 0,
// an LMI by a Schur complement (jointly in (Y, 1/q) when Q' = q I); P >= εI and P <= I are
// Y <= I/ε and Y >= I, tr P = tr Y⁻¹ is convex and cond P = cond Y. So the mean of T P Tᵀ (of
// T Y Tᵀ) over the 2^k k! matrices U is feasible and at least as good. The mean commutes with every
// T, and only multiples of I commute with every signed permutation, so it is P1 ⊗ I_k (k x k
// blocks c I). For such P, M(P) = M1(P1) ⊗ I_k, the spectra are those of P1 and M1(P1) + Q1, and
// tr P = k tr P1: the n x n problem is the d x d one. Nothing holds without the exact structure:
// a Q that is not Q1 ⊗ I_k (e.g. a full Q) breaks the invariance, and the full problem is solved.
namespace {
int AxisIndex(bool interleaved, int k, int d, int j, int a) { return interleaved ? j * k + a : a * d + j; }

bool HasAxisStructure(const Eigen::MatrixXd& M, bool interleaved, int k, int d) {
  for (int j1 = 0; j1 < d; ++j1)
    for (int a1 = 0; a1 < k; ++a1)
      for (int j2 = 0; j2 < d; ++j2)
        for (int a2 = 0; a2 < k; ++a2) {
          const double want = a1 == a2 ? M(AxisIndex(interleaved, k, d, j1, 0), AxisIndex(interleaved, k, d, j2, 0)) : 0.0;
          if (M(AxisIndex(interleaved, k, d, j1, a1), AxisIndex(interleaved, k, d, j2, a2)) != want) return false;
        }
  return true;
}
}  // namespace

Eigen::MatrixXd AxisBlocks::Expand(const Eigen::MatrixXd& P1) const {
  const int d = static_cast<int>(P1.rows()), k = copies;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(d * k, d * k);
  for (int a = 0; a < k; ++a)
    for (int i = 0; i < d; ++i)
      for (int j = 0; j < d; ++j) P(AxisIndex(interleaved, k, d, i, a), AxisIndex(interleaved, k, d, j, a)) = P1(i, j);
  return P;
}

std::optional<AxisBlocks> AxisDecoupling(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n) return std::nullopt;
  const Eigen::MatrixXd G = B * B.transpose();
  for (int k = n; k >= 2; --k) {
    if (n % k) continue;
    const int d = n / k;
    for (bool interleaved : {true, false}) {
      if (!HasAxisStructure(A, interleaved, k, d) || !HasAxisStructure(G, interleaved, k, d) ||
          !HasAxisStructure(Q, interleaved, k, d))
        continue;
      AxisBlocks b;
      b.copies = k;
      b.interleaved = interleaved;
      b.A1.resize(d, d);
      b.Q1.resize(d, d);
      Eigen::MatrixXd G1(d, d);
      for (int i = 0; i < d; ++i)
        for (int j = 0; j < d; ++j) {
          const int r = AxisIndex(interleaved, k, d, i, 0), c = AxisIndex(interleaved, k, d, j, 0);
          b.A1(i, j) = A(r, c);
          G1(i, j) = G(r, c);
          b.Q1(i, j) = Q(r, c);
        }
      // Any B1 with B1 B1ᵀ = G1 gives the same condition matrices.
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Sym(G1));
      b.B1 = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
      return b;
    }
  }
  return std::nullopt;
}

std::optional<double> Form8NullSpaceBound(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A.transpose(), Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  const double tol = std::max(1.0, s.size() ? s(0) : 0.0) * 1e-12 * A.rows();
  int rank = 0;
  for (int k = 0; k < s.size(); ++k) rank += s(k) > tol;
  if (rank == A.rows()) return std::nullopt;
  const Eigen::MatrixXd V = svd.matrixV().rightCols(A.rows() - rank);  // Aᵀ V = 0
  const Eigen::MatrixXd BtV = B.transpose() * V;
  return 2.0 * linalg::MinEigSym(BtV.transpose() * BtV);
}

const std::vector<std::string>& ObjectiveNames() {
  static const std::vector<std::string> v = {"feasible", "max-qmin", "max-rate", "min-trace", "min-cond"};
  return v;
}

const std::vector<std::string>& BackendNames() {
  static const std::vector<std::string> v = {"ipopt", "nlopt", "care"};
  return v;
}

namespace {
// Measured on the paper's five robots (tests/synthesis, backends_agree_on_the_paper_robots).
// COBYLA, on the decoupled 2x2 block with the minor rows (BuildMinors) and restarts, agrees with the
// reference to 1e-4 for every objective but proof min-cond, whose infimum 1 is approached only as
// P grows without bound: COBYLA's trust region never grows, so it stops at the evaluation limit
// with a condition number 2-7% above Ipopt's (1.018-1.071 vs 1.0003-1.005).
bool CobylaSupports(const std::string& form, const std::string& objective) {
  return !(form == "proof" && objective == "min-cond");
}
// SLSQP (Cholesky slacks; form (8) on the decoupled block) misses 1e-6 for proof normalised
// max-qmin (2.5e-6 at m = 10), form8 max-rate (NLopt's "more than iter SQP iterations" at 0.133,
// 0.025, 0.104 instead of 0.806, 0.776, 0.713 for m = 0.2, 10, 2) and min-cond: proof (1.24 vs
// 1.0003 at m = 2, called optimal); form8 meets 1e-6 on the paper's robots with the t/s cost, but
// on other floors (m = 0.2, 10% of the supremum) the full problem was called optimal at 23.07
// against 1.132, so it is not offered. Elsewhere it agrees with the reference to 1e-6.
bool SlsqpSupports(const std::string& form, const std::string& objective) {
  if (objective == "min-cond") return false;
  if (form == "form8") return objective != "max-rate";
  return objective != "max-qmin";  // proof: max-qmin normalised misses 1e-6 (unnormalised is analytic, but
                                   // Supports cannot tell the two apart)
}
}  // namespace

std::string CobylaScope() {
  return " (nlopt/cobyla takes every objective but proof min-cond, whose infimum is approached only as P grows "
         "without bound, which COBYLA's shrinking trust region does not follow to 1e-4; use --backend ipopt)";
}

std::string SlsqpScope() {
  return " (nlopt/slsqp does not reach the certified optimum to 1e-6 for min-cond, form8 max-rate and proof "
         "max-qmin; use --backend ipopt)";
}

bool Supports(const std::string& backend, const std::string& form, const std::string& objective) {
  if (backend == "care") return form == "proof" && (objective == "feasible" || objective == "min-trace" || objective == "max-qmin");
  if (backend == "ipopt") return true;
  if (backend == "nlopt" || backend == "nlopt/slsqp") return SlsqpSupports(form, objective);
  if (backend == "nlopt/cobyla") return CobylaSupports(form, objective);
  return false;  // nlopt/mma (no equality constraints; the eigenvalue forms are not smooth), unknown names
}

Certificate Certify(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& P,
                    const Eigen::MatrixXd& Q, const SynthOptions& o) {
  Certificate c;
  if (!P.allFinite()) {
    c.reason = "P is not finite";
    return c;
  }
  c.p_asymmetry = (P - P.transpose()).norm() / std::max(P.norm(), 1e-300);
  c.p_eigenvalues = linalg::SymmetricPartEigenvalues(P);
  const double lmin = c.p_eigenvalues(0), lmax = c.p_eigenvalues(c.p_eigenvalues.size() - 1);
  const Eigen::MatrixXd M = ConditionMatrix(o.form, A, B, P);
  c.condition_max_eig = linalg::MaxEigSym(M + Q);
  c.qmin_admitted = -linalg::MaxEigSym(M);
  c.rate = lmax > 0 ? c.qmin_admitted / lmax : 0.0;
  c.trace = P.trace();
  c.cond = lmin > 0 ? lmax / lmin : INFINITY;
  if (o.form == "proof") {  // K = −BᵀP with R = I/2: the closed loop A − 2 B Bᵀ P
    const Eigen::MatrixXd Acl = A - 2.0 * B * B.transpose() * P;
    c.closed_loop_abscissa = Eigen::EigenSolver<Eigen::MatrixXd>(Acl, false).eigenvalues().real().maxCoeff();
  }
  const double qreq = o.Q ? linalg::MinEigSym(*o.Q) : o.qmin;
  if (c.p_asymmetry > 1e-12) {
    c.reason = fmt::format("P is not symmetric (relative asymmetry {:.2e})", c.p_asymmetry);
  } else if (!(lmin > 0)) {
    c.reason = fmt::format("P is not positive definite (lambda_min {:.3e})", lmin);
  } else if (o.objective != "max-qmin" && o.objective != "max-rate" && !(c.condition_max_eig < 0)) {
    c.reason = fmt::format("the {} inequality fails: lambda_max(M(P) + Q) = {:.3e} >= 0", o.form, c.condition_max_eig);
  } else if ((o.objective == "max-qmin" || o.objective == "max-rate") && !(c.qmin_admitted > 0)) {
    c.reason = fmt::format("P admits no Q > 0 (largest lambda_min(Q) {:.3e})", c.qmin_admitted);
  } else if (o.objective == "max-rate" && c.qmin_admitted < qreq * (1 - 1e-9)) {
    c.reason = fmt::format("lambda_min(Q) {:.6g} below the floor {:.6g}", c.qmin_admitted, qreq);
  } else if (o.objective == "max-qmin" && o.normalise && lmax > 1.0 + 1e-9) {
    c.reason = fmt::format("lambda_max(P) = {:.9g} > 1 (normalised)", lmax);
  } else {
    c.passed = true;
  }
  return c;
}

AgentResult SynthesizeAgent(int robot, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const SynthOptions& o) {
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols());
  if (A.cols() != n || B.rows() != n) throw std::invalid_argument(fmt::format("robot {}: A must be n x n and B n x m", robot));
  if (o.form != "form8" && o.form != "proof") throw std::invalid_argument("form must be form8 or proof, not '" + o.form + "'");
  bool known = false;
  for (const auto& obj : ObjectiveNames()) known |= obj == o.objective;
  if (!known) throw std::invalid_argument("unknown objective '" + o.objective + "'");
  if (!(o.epsilon > 0)) throw std::invalid_argument("epsilon must be > 0");
  if (!(o.qmin > 0) && o.objective != "max-qmin") throw std::invalid_argument("qmin must be > 0");
  if (o.Q && (o.Q->rows() != n || o.Q->cols() != n)) throw std::invalid_argument(fmt::format("Q must be {}x{}", n, n));
  if (o.Q && !(linalg::MinEigSym(*o.Q) > 0)) throw std::invalid_argument("Q must be positive definite");
  if (o.backend == "nlopt" && o.algorithm == "mma")
    throw std::invalid_argument("nlopt/mma cannot solve these matrix inequalities: it takes no equality constraints "
                                "(the Cholesky-slack form) and the eigenvalue form is not smooth; use nlopt/slsqp, "
                                "nlopt/cobyla or ipopt");
  if (!Supports(o.backend == "nlopt" ? "nlopt/" + o.algorithm : o.backend, o.form, o.objective))
    throw std::invalid_argument(fmt::format("backend {} cannot solve objective {} of form {}", o.backend, o.objective, o.form));

  const auto t0 = Clock::now();
  AgentResult r;
  r.robot = robot;
  r.options = o;
  r.backend = o.backend == "nlopt" ? "nlopt/" + o.algorithm : o.backend;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Qreq = o.Q ? *o.Q : Eigen::MatrixXd(o.qmin * I);
  auto finish = [&](AgentResult& res) {
    res.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (res.P.size()) {
      res.K = GainK(res.P, B, o.gain_convention);
      res.Gamma = GainGamma(res.P, B, o.gain_convention);
    }
    return res;
  };

  // The proof form's supremum of λ_min(Q) is unbounded: its Riccati equation has a stabilising
  // solution for every Q (for stabilisable (A, B)). Show it rather than let a solver diverge.
  if (o.form == "proof" && o.objective == "max-qmin" && !o.normalise) {
    std::string shown;
    for (double q : {1e2, 1e4, 1e6}) {
      double res = 0;
      const Eigen::MatrixXd X = ProofRiccati(A, B, q, &res);
      if (X.size()) shown += fmt::format("{}q = {:g}: residual {:.1e}", shown.empty() ? "" : "; ", q, res);
    }
    r.status = "unbounded";
    r.supremum = INFINITY;
    r.objective = INFINITY;
    r.evidence = "A^T P + P A - 2 P B B^T P + q I = 0 has a stabilising solution for every q > 0 (" + shown +
                 "); pass --normalise for the problem with lambda_max(P) <= 1";
    return finish(r);
  }

  // Proof max-rate is unbounded too: along the Riccati family X(q) (solution for Q = q I),
  // λ_min(Q) = q while λ_max(X(q)) grows like √q (the quadratic term 2 X B Bᵀ X balances q I),
  // so η = q / λ_max(X(q)) grows like √q. Show the family rather than let a solver run to the box.
  if (o.form == "proof" && o.objective == "max-rate") {
    std::string shown;
    for (double q : {std::max(o.qmin, 1.0), 1e2 * std::max(o.qmin, 1.0), 1e4 * std::max(o.qmin, 1.0)}) {
      const Eigen::MatrixXd X = ProofRiccati(A, B, q);
      if (!X.size()) continue;
      shown += fmt::format("{}q = {:g}: eta = {:.6g}", shown.empty() ? "" : "; ", q,
                           q / linalg::MaxEigSym(X));
    }
    r.status = "unbounded";
    r.objective = INFINITY;
    r.evidence = "eta = lambda_min(Q) / lambda_max(P) grows like sqrt(q) along the stabilising solutions of "
                 "A^T P + P A - 2 P B B^T P + q I = 0 (" + shown + ")";
    return finish(r);
  }

  if (o.backend == "care") {
    // Riccati route: P solves A^T P + P A − 2 P B B^T P + Q' = 0 with Q' = Q + ε I (the strict
    // inequality with margin). min-trace: the stabilising solution is the least P of the
    // inequality, so it is also the minimum-trace answer.
    auto solve = [&](const Eigen::MatrixXd& Q) {
      const auto c = linalg::care(A, B, Sym(Q), 0.5 * Eigen::MatrixXd::Identity(m, m));
      return c;
    };
    if (o.objective == "max-qmin") {  // normalised: bisection on q, λ_max(X(q)) increases with q
      double lo = 0.0, hi = 1.0;
      auto lmax_at = [&](double q) {
        const auto c = solve(q * I);
        return c.status == linalg::CareStatus::kOk ? c.x_max_eigenvalue : INFINITY;
      };
      while (lmax_at(hi) <= 1.0 && hi < o.bound) hi *= 2;
      for (int k = 0; k < 200 && hi - lo > 1e-13 * hi; ++k) (lmax_at(0.5 * (lo + hi)) <= 1.0 ? lo : hi) = 0.5 * (lo + hi);
      const auto c = solve(lo * I);
      r.P = c.x;
      r.iterations = 200;
      r.solver_status = ToString(c.status);
      r.certificate = Certify(A, B, r.P, lo * I, o);
      r.certificate.riccati_residual = c.residual_rel;
      r.Q = r.certificate.qmin_admitted * I;
    } else {
      const auto c = solve(Qreq + o.epsilon * I);
      r.solver_status = ToString(c.status);
      if (c.status != linalg::CareStatus::kOk) {
        r.status = "failed";
        r.message = c.message;
        return finish(r);
      }
      r.P = c.x;
      r.certificate = Certify(A, B, r.P, Qreq, o);
      r.certificate.riccati_residual = c.residual_rel;
      r.Q = Qreq;
    }
    r.objective = Objective(o.objective, r.certificate);
    r.status = r.certificate.passed ? (o.objective == "feasible" ? "feasible" : "optimal") : "failed";
    if (!r.certificate.passed) r.message = "certificate: " + r.certificate.reason;
    if (o.objective == "max-qmin") r.supremum = r.objective;
    return finish(r);
  }

  // NLP backends, on the per-axis block when the problem decouples exactly (AxisDecoupling). The
  // gradient backends use it for form (8) only: the proof form is not convex in P, and from the
  // block's Riccati start Ipopt stopped at a spurious stationary point (normalised max-qmin at
  // m = 0.2: q = 2e-12, against 0.684) that the full problem does not show.
  const bool derivative_free = o.backend == "nlopt" && o.algorithm == "cobyla";
  const std::optional<AxisBlocks> axes =
      o.decouple && (derivative_free || o.form == "form8") ? AxisDecoupling(A, B, Qreq) : std::nullopt;
  const Eigen::MatrixXd As = axes ? axes->A1 : A, Bs = axes ? axes->B1 : B, Qs = axes ? axes->Q1 : Qreq;
  const int ns = static_cast<int>(As.rows());
  r.axis_copies = axes ? axes->copies : 1;
  const double q_start = o.objective == "max-qmin" ? 1.0 : linalg::MinEigSym(Qreq);
  Eigen::MatrixXd P0 = StartingP(o.form, As, Bs, q_start);
  if (o.objective == "max-qmin" && o.normalise) {
    const double l = linalg::MaxEigSym(P0);
    if (l > 0) P0 /= (1.2 * l);
  }
  const bool minors = derivative_free && ns <= 2;
  // form8 max-rate starts from this backend's own max-qmin answer on the same block: it meets the
  // floor with room (q0 below its λ_min(Q)), unlike the Riccati start, which admits far less than
  // the floor at m = 0.2 (without it, even with the −q/t cost, Ipopt stopped short on 8 of 60
  // floors, e.g. m = 10: 0.0063 for 0.776, and took 30% more iterations). COBYLA starts every form8
  // objective so (its max-qmin, from P = I, is reliable: q may drop until P = I is feasible); from
  // P = I itself it ended at infeasible points on 13 more of the 180 requests of the probe at
  // MinorFunction (form8 feasible, min-trace, min-cond). At m = 0.2 the two Ipopt solves take 44
  // and 48 iterations. Tried for the second and not kept: mu_init 1e-2 to 1e-6 (48 -> 48-65
  // iterations at m = 0.2, 45 -> 52-112 at m = 10, 27 -> 32-68 at m = 2; only m = 0.5 with 1e-2
  // gained, 26 -> 22); the max-qmin start solved only to tol
  // 1e-2 (48 -> 27 at m = 0.2, but 27 -> 62 at m = 2). The max-qmin pre-solve at m = 0.2 has the
  // optimum (1.9230759) at iteration 6; when mu falls from 1.8e-6 to 2.5e-9 the next step raises
  // the primal infeasibility to 2.9e-6, the line search fails (22 trials), restoration follows
  // and a step of norm 2e9 sends q to the box and back: 44 iterations. Without the box on the
  // slacks L, S, W (P, q, t keep theirs) m = 0.2 took 15 + 24 iterations instead of 44 + 48, but
  // m = 10 45 -> 54, m = 2 27 -> 32, and m = 0.5's max-qmin ran to the 3000-iteration limit.
  bool own_start = false;
  const bool fixed_q = !(o.objective == "max-qmin" || o.objective == "max-rate");
  if (o.form == "form8" && ((o.objective == "max-rate" && !derivative_free) || (minors && o.objective != "max-qmin"))) {
    SynthOptions pre = o;
    pre.objective = "max-qmin";
    pre.normalise = false;
    pre.decouple = false;
    pre.Q.reset();
    const AgentResult sup = SynthesizeAgent(robot, As, Bs, pre);
    const double need = fixed_q ? linalg::MaxEigSym(Qs) + 2 * o.epsilon : o.qmin;
    if (sup.certificate.passed && sup.P.size() && sup.objective > need) {
      P0 = sup.P;
      own_start = true;
    }
  }
  // SLSQP on a constant cost stops at its first iterate (ftol_rel is met at once), before the
  // equalities are satisfied: give it the min-trace cost; any certified point answers "feasible".
  SynthOptions built = o;
  if (o.backend == "nlopt" && o.objective == "feasible") built.objective = "min-trace";
  Formulation f = minors            ? BuildMinors(As, Bs, built, Qs, own_start ? &P0 : nullptr)
                  : derivative_free ? BuildDerivativeFree(As, Bs, built, Qs)
                                    : Build(As, Bs, built, Qs, P0);
  nlp::SolverOptions so;
  so.tolerance = o.tolerance;
  so.constraint_tolerance = 1e-8;
  so.max_iterations = derivative_free ? std::max(o.max_iterations, 20000) : o.max_iterations;
  so.algorithm = o.algorithm;
  so.initial_step = f.initial_step;
  const auto solver = nlp::MakeSolver(o.backend);
  nlp::SolveResult s = solver->Solve(f.problem, so);
  if (minors) {
    // COBYLA's trust region only shrinks: restart from its own answer with steps of a tenth of
    // each variable until the cost settles.
    int evaluations = s.iterations;
    for (int k = 0; k < 10 && s.x.allFinite(); ++k) {
      nlp::Problem again = f.problem;
      again.SetInitialValues(s.x.cwiseMax(again.VariableLower()).cwiseMin(again.VariableUpper()));
      const double scale = std::max(s.x.cwiseAbs().maxCoeff(), 1e-12);
      so.initial_step.assign(s.x.size(), 0.0);
      for (int i = 0; i < s.x.size(); ++i) so.initial_step[i] = 0.1 * std::max(std::abs(s.x(i)), 1e-3 * scale);
      nlp::SolveResult next = solver->Solve(again, so);
      evaluations += next.iterations;
      if (!(next.constraint_violation <= so.constraint_tolerance) || !(next.objective <= s.objective + 1e-12 * std::abs(s.objective))) break;
      const double change = std::abs(next.objective - s.objective) / std::max(std::abs(s.objective), 1e-300);
      s = std::move(next);
      if (change < 1e-12) break;
    }
    s.iterations = evaluations;
  }
  r.iterations = s.iterations;
  r.solver_status = s.solver_status;
  r.P = axes ? axes->Expand(ExtractP(f, s.x, ns)) : ExtractP(f, s.x, n);
  const double qa = AdmittedQmin(o.form, A, B, r.P);
  r.Q = (o.objective == "max-qmin" || o.objective == "max-rate") ? Eigen::MatrixXd(std::max(qa, 0.0) * I) : Qreq;
  r.certificate = Certify(A, B, r.P, r.Q, o);
  r.objective = Objective(o.objective, r.certificate);
  // On the box: the objective runs away.
  double top = 0.0;
  for (int k = 0; k < s.x.size(); ++k) top = std::max(top, std::abs(s.x(k)));
  // max-rate has no η variable (cost −q/t): an η beyond the box counts as reaching it.
  const bool on_box = s.x.size() && (top >= 0.99 * o.bound || r.P.cwiseAbs().maxCoeff() >= 0.99 * o.bound ||
                                     (o.objective == "max-rate" && r.objective >= 0.99 * o.bound));
  if (r.certificate.passed && on_box && (o.objective == "max-rate" || o.objective == "max-qmin")) {
    r.status = "unbounded";
    r.evidence = fmt::format("the optimum reached the variable bound {:g} with objective {:.6g} and growing", o.bound, r.objective);
    r.supremum = o.objective == "max-qmin" ? std::optional<double>(INFINITY) : std::nullopt;
    return finish(r);
  }
  if (r.certificate.passed && on_box) {  // min-trace / min-cond / feasible on the box
    r.status = "feasible";
    r.evidence = fmt::format("not attained: the solution reached the variable bound {:g}; the {} value {:.6g} is "
                             "approached as P grows, so it is a limit, not an optimum", o.bound, o.objective, r.objective);
    return finish(r);
  }
  if (r.certificate.passed && s.feasible()) {
    r.status = s.optimal() ? (o.objective == "feasible" ? "feasible" : "optimal") : "feasible";
    if (!s.optimal()) r.message = s.message;
    if (derivative_free && !minors && r.status == "optimal") {
      r.status = "feasible";
      r.message = fmt::format("nlopt/cobyla on a {}x{} block (no exact decoupling into blocks of size <= 2): the "
                              "eigenvalue formulation does not reach the optimum reliably, so this certified P is "
                              "not claimed optimal", ns, ns);
    }
    if (o.objective == "max-qmin") r.supremum = r.objective;
    return finish(r);
  }
  if (r.certificate.passed) {  // the solver stopped short, but the point is certified
    r.status = "feasible";
    r.message = "solver: " + s.message + "; the returned P passes the certificate";
    return finish(r);
  }
  // Not certified. Is the request reachable at all? Compare with the supremum of λ_min(Q).
  r.message = "solver: " + ToString(s.status) + (s.message.empty() ? "" : " (" + s.message + ")") +
              "; certificate: " + r.certificate.reason;
  if (o.objective != "max-qmin" && o.objective != "max-rate") {
    const double qreq = linalg::MinEigSym(Qreq);
    std::optional<double> bound = o.form == "form8" ? Form8NullSpaceBound(A, B) : std::nullopt;
    SynthOptions sup = o;
    sup.objective = "max-qmin";
    if (!Supports(r.backend, o.form, "max-qmin")) sup.backend = "ipopt";  // evidence only
    const AgentResult best = SynthesizeAgent(robot, A, B, sup);
    if (best.supremum) r.supremum = *best.supremum;
    if (bound && qreq >= *bound) {
      r.status = "infeasible";
      r.supremum = r.supremum ? std::min(*r.supremum, *bound) : *bound;
      r.evidence = fmt::format(
          "for every P, v^T M(P) v = -2 v^T B B^T v on the left null space of A (A^T v = 0), so "
          "lambda_min(Q) <= {:.9g} < {:.9g} requested", *bound, qreq);
      return finish(r);
    }
    if (best.supremum && std::isfinite(*best.supremum) && qreq > *best.supremum * (1 + 1e-6)) {
      r.status = "infeasible";
      r.evidence = fmt::format("max-qmin reaches lambda_min(Q) = {:.9g} < {:.9g} requested", *best.supremum, qreq);
      return finish(r);
    }
  }
  r.status = "failed";
  return finish(r);
}

}  // namespace concord::synthesis
