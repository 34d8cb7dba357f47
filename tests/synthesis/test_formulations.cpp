#define BOOST_TEST_MODULE synthesis_formulations
#include <boost/test/unit_test.hpp>

#include <random>

#include "lib/model/agent.h"
#include "solvers/linalg/certificates.h"
#include "synthesis/formulations/formulation.h"
#include "synthesis/poly.h"
#include "synthesis/symmetric.h"
#include "synthesis/synthesis.h"

// The problems built from the pieces (forms, objectives, formulations) are the ones synthesis.cpp
// built with one branch per form and objective before them (commit 0d87f20): the same variables
// (names, bounds, start), constraints (names, bounds, patterns) and costs, equal to the last bit
// at random points. The reference below is that code, with its string comparisons as enum ones.

using namespace concord;
using namespace concord::synthesis;

namespace {

namespace reference {

Eigen::MatrixXd M(Form form, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& P) {
  if (form == Form::kForm8) return A * P + P * A.transpose() - 2.0 * B * B.transpose();
  return A.transpose() * P + P * A - 2.0 * P * B * B.transpose() * P;
}
double Qa(Form form, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& P) {
  return -linalg::MaxEigSym(M(form, A, B, P));
}

struct Built {
  nlp::Problem problem;
};

Built Build(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const SynthOptions& o, const Eigen::MatrixXd& Qfixed,
            const Eigen::MatrixXd& P0) {
  using O = Objective;
  const int n = static_cast<int>(A.rows());
  const int v = VechSize(n);
  const double bnd = o.bound, eps = o.epsilon;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Built f;
  nlp::Problem& pb = f.problem;
  int q_var = -1, t_var = -1, s_var = -1;
  const bool variable_q = o.objective == O::kMaxQmin || o.objective == O::kMaxRate;
  const bool upper = o.objective == O::kMaxRate || o.objective == O::kMinCond || (o.objective == O::kMaxQmin && o.normalise);
  const int p_first = pb.AddVariables("P", v, -bnd, bnd).offset;
  const int l_first = pb.AddVariables("L", v, -bnd, bnd).offset;
  const int s_first = pb.AddVariables("S", v, -bnd, bnd).offset;
  int w_first = -1;
  if (variable_q) q_var = pb.AddVariables("q", 1, o.objective == O::kMaxRate ? o.qmin : -bnd, bnd).offset;
  if (upper) {
    w_first = pb.AddVariables("W", v, -bnd, bnd).offset;
    if (!(o.objective == O::kMaxQmin)) t_var = pb.AddVariables("t", 1, eps, bnd).offset;
  }
  if (o.objective == O::kMinCond) s_var = pb.AddVariables("s", 1, eps, bnd).offset;
  const PolyMatrix P = SymmetricVariable(n, p_first);
  const PolyMatrix L = LowerTriangularVariable(n, l_first);
  const PolyMatrix S = LowerTriangularVariable(n, s_first);
  PolyMatrix lower_gap = Add(P, Multiply(L, Transpose(L)), -1.0);
  for (int i = 0; i < n; ++i) lower_gap[i][i] += s_var >= 0 ? Poly::Variable(s_var, -1.0) : Poly::Constant(-eps);
  pb.AddConstraint(MakePolyConstraint("P_minus_sI_eq_LLt", Vech(lower_gap), Eigen::VectorXd::Zero(v), Eigen::VectorXd::Zero(v)));
  PolyMatrix Mp;
  if (o.form == Form::kForm8) {
    Mp = Add(Add(MulConstLeft(A, P), MulConstRight(P, A.transpose())), FromConstant(2.0 * B * B.transpose()), -1.0);
  } else {
    Mp = Add(Add(MulConstLeft(A.transpose(), P), MulConstRight(P, A)), Multiply(P, MulConstLeft(2.0 * B * B.transpose(), P)), -1.0);
  }
  PolyMatrix gap = Add(Scale(Mp, -1.0), Multiply(S, Transpose(S)), -1.0);
  for (int i = 0; i < n; ++i) {
    gap[i][i] += Poly::Constant(-eps);
    if (variable_q) gap[i][i] += Poly::Variable(q_var, -1.0);
  }
  if (!variable_q) gap = Add(gap, FromConstant(Qfixed), -1.0);
  pb.AddConstraint(MakePolyConstraint("condition_eq_SSt", Vech(gap), Eigen::VectorXd::Zero(v), Eigen::VectorXd::Zero(v)));
  if (upper) {
    const PolyMatrix W = LowerTriangularVariable(n, w_first);
    PolyMatrix up = Add(Scale(P, -1.0), Multiply(W, Transpose(W)), -1.0);
    for (int i = 0; i < n; ++i) up[i][i] += t_var >= 0 ? Poly::Variable(t_var) : Poly::Constant(1.0);
    pb.AddConstraint(MakePolyConstraint("tI_minus_P_eq_WWt", Vech(up), Eigen::VectorXd::Zero(v), Eigen::VectorXd::Zero(v)));
  }
  Poly cost;
  if (o.objective == O::kMaxQmin) cost = Poly::Variable(q_var, -1.0);
  if (o.objective == O::kMinTrace)
    for (int i = 0; i < n; ++i) cost += Poly::Variable(p_first + VechIndex(i, i));
  if (o.objective == O::kMaxRate || o.objective == O::kMinCond) {
    const bool rate = o.objective == O::kMaxRate;
    const int a = rate ? q_var : t_var, b = rate ? t_var : s_var;
    const double c = rate ? -1.0 : 1.0;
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
    pb.AddCost(nlp::MakeCost(ToString(o.objective), cf));
  } else {
    pb.AddCost(MakePolyCost(ToString(o.objective), cost));
  }
  Eigen::VectorXd x = pb.InitialValues();
  SetLower(x, p_first, P0);
  SetLower(x, l_first, ClippedCholesky(P0 - eps * I, 1e-6));
  const Eigen::MatrixXd M0 = M(o.form, A, B, P0);
  const double lmax = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Sym(P0)).eigenvalues().maxCoeff();
  double q0 = 0.0;
  if (variable_q) {
    q0 = std::max(0.5 * Qa(o.form, A, B, P0), o.objective == O::kMaxRate ? o.qmin : 0.0);
    x(q_var) = q0;
  }
  const Eigen::MatrixXd Q0 = variable_q ? Eigen::MatrixXd(q0 * I) : Qfixed;
  SetLower(x, s_first, ClippedCholesky(-M0 - Q0 - eps * I, 1e-6));
  if (upper) {
    const double t0 = t_var >= 0 ? 1.5 * lmax : 1.0;
    if (t_var >= 0) x(t_var) = t0;
    SetLower(x, w_first, ClippedCholesky(t0 * I - P0, 1e-6));
  }
  if (s_var >= 0) {
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Sym(P0)).eigenvalues().minCoeff();
    x(s_var) = std::max(eps, 0.5 * lmin);
    SetLower(x, l_first, ClippedCholesky(P0 - x(s_var) * I, 1e-6));
  }
  pb.SetInitialValues(x);
  return f;
}

// The minor functions: x = [vech(P), q, t, s], rows as MinorFunction wrote them.
struct Minors {
  int q = -1, t = -1, s = -1, size = 0, blocks = 2;
  Minors(int n, const SynthOptions& o) {
    using O = Objective;
    int next = VechSize(n);
    if (o.objective == O::kMaxQmin || o.objective == O::kMaxRate) q = next++;
    if (o.objective == O::kMaxRate || o.objective == O::kMinCond) t = next++;
    if (o.objective == O::kMinCond) s = next++;
    size = next;
    blocks = 2 + (t >= 0 || (o.objective == O::kMaxQmin && o.normalise) ? 1 : 0);
  }
  static void Psd(const Eigen::MatrixXd& N, Eigen::VectorXd& g, int& row) {
    g(row++) = N(0, 0);
    if (N.rows() == 1) return;
    g(row++) = N(1, 1);
    const double det = N(0, 0) * N(1, 1) - N(1, 0) * N(0, 1);
    g(row++) = det / std::max(N.norm(), 1e-300);
  }
  Eigen::VectorXd Constraints(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const SynthOptions& o,
                              const Eigen::MatrixXd& Q, const Eigen::VectorXd& x) const {
    const int n = static_cast<int>(A.rows());
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd P = FromVech(x, 0, n);
    Eigen::VectorXd g(blocks * (n == 1 ? 1 : 3));
    int row = 0;
    Psd(P - (s >= 0 ? x(s) : o.epsilon) * I, g, row);
    const Eigen::MatrixXd Qc = q >= 0 ? Eigen::MatrixXd((x(q) + o.epsilon) * I) : Eigen::MatrixXd(Q + o.epsilon * I);
    Psd(-M(o.form, A, B, P) - Qc, g, row);
    if (t >= 0) Psd(x(t) * I - P, g, row);
    else if (blocks == 3) Psd((1.0 - 1e-8) * I - P, g, row);
    return g;
  }
  double Cost(const SynthOptions& o, const Eigen::VectorXd& x, int n) const {
    using O = Objective;
    if (o.objective == O::kMaxQmin) return -x(q);
    if (o.objective == O::kMaxRate) return -x(q) / x(t);
    if (o.objective == O::kMinCond) return x(t) / x(s);
    return FromVech(x, 0, n).trace();
  }
};

// The eigenvalue functions with P = I + Z.
Eigen::MatrixXd EigenP(const Eigen::VectorXd& x, int n) {
  Eigen::MatrixXd Z = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      Z(i, j) += x(VechIndex(i, j));
      if (i != j) Z(j, i) = Z(i, j);
    }
  const Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n);
  return Sym(T * Z * T.transpose());
}
Eigen::VectorXd EigenConstraints(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const SynthOptions& o,
                                 const Eigen::MatrixXd& Q, const Eigen::VectorXd& x) {
  using O = Objective;
  const Eigen::MatrixXd P = EigenP(x, static_cast<int>(A.rows()));
  const Eigen::VectorXd ev = linalg::SymmetricPartEigenvalues(P);
  Eigen::VectorXd g(o.objective == O::kMaxQmin && o.normalise ? 3 : 2);
  g(0) = ev(0) - o.epsilon;
  const double qa = Qa(o.form, A, B, P);
  if (o.objective == O::kMaxQmin) g(1) = qa - o.epsilon;
  else if (o.objective == O::kMaxRate) g(1) = qa - o.qmin;
  else g(1) = -linalg::MaxEigSym(M(o.form, A, B, P) + Q) - o.epsilon;
  if (g.size() > 2) g(2) = 1.0 - ev(ev.size() - 1);
  return g;
}
double EigenCost(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const SynthOptions& o, const Eigen::VectorXd& x) {
  using O = Objective;
  const Eigen::MatrixXd P = EigenP(x, static_cast<int>(A.rows()));
  const Eigen::VectorXd ev = linalg::SymmetricPartEigenvalues(P);
  if (o.objective == O::kMaxQmin) return -Qa(o.form, A, B, P);
  if (o.objective == O::kMaxRate) return -Qa(o.form, A, B, P) / ev(ev.size() - 1);
  if (o.objective == O::kMinTrace) return P.trace();
  if (o.objective == O::kMinCond) return ev(ev.size() - 1) / std::max(ev(0), 1e-300);
  return 0.0;
}

}  // namespace reference

// Every form x objective, and max-qmin normalised.
std::vector<SynthOptions> Requests() {
  std::vector<SynthOptions> out;
  for (Form form : AllForms())
    for (Objective objective : AllObjectives())
      for (bool normalise : {false, true}) {
        if (normalise && objective != Objective::kMaxQmin) continue;
        SynthOptions o;
        o.form = form;
        o.objective = objective;
        o.normalise = normalise;
        o.qmin = 0.3;
        out.push_back(o);
      }
  return out;
}

// A robot with a Q that is not a multiple of I, so that every entry of the condition matters.
struct Case {
  Eigen::MatrixXd A, B, Q, P0;
};
Case RobotCase(int n) {
  Case c;
  if (n == 4) {
    const Agent ag = DoubleIntegratorAgent(1, 2.0);
    c.A = ag.A;
    c.B = ag.B;
  } else {
    c.A = (Eigen::MatrixXd(2, 2) << 0, 1, 0, -0.5).finished();
    c.B = (Eigen::MatrixXd(2, 1) << 0, 0.5).finished();
  }
  c.Q = 0.3 * Eigen::MatrixXd::Identity(n, n);
  c.Q(0, 1) = c.Q(1, 0) = 0.05;
  c.P0 = FormOf(Form::kProof).StartingP(c.A, c.B, 1.0);
  return c;
}

Eigen::VectorXd RandomPoint(std::mt19937& rng, const nlp::Problem& pb) {
  std::uniform_real_distribution<double> u(0.1, 2.0);
  Eigen::VectorXd x(pb.NumVariables());
  for (int i = 0; i < x.size(); ++i) x(i) = u(rng);
  return x;
}

void ExpectSameProblem(const nlp::Problem& a, const nlp::Problem& b) {
  BOOST_REQUIRE_EQUAL(a.VariableBlocks().size(), b.VariableBlocks().size());
  for (std::size_t k = 0; k < a.VariableBlocks().size(); ++k) {
    BOOST_TEST(a.VariableBlocks()[k].name == b.VariableBlocks()[k].name);
    BOOST_TEST(a.VariableBlocks()[k].range.offset == b.VariableBlocks()[k].range.offset);
  }
  BOOST_TEST((a.VariableLower().array() == b.VariableLower().array()).all());
  BOOST_TEST((a.VariableUpper().array() == b.VariableUpper().array()).all());
  BOOST_TEST((a.InitialValues().array() == b.InitialValues().array()).all());
  BOOST_REQUIRE_EQUAL(a.ConstraintBlocks().size(), b.ConstraintBlocks().size());
  for (std::size_t k = 0; k < a.ConstraintBlocks().size(); ++k)
    BOOST_TEST(a.ConstraintBlocks()[k]->Name() == b.ConstraintBlocks()[k]->Name());
  BOOST_TEST((a.ConstraintLower().array() == b.ConstraintLower().array()).all());
  BOOST_TEST((a.ConstraintUpper().array() == b.ConstraintUpper().array()).all());
  BOOST_REQUIRE_EQUAL(a.CostTerms().size(), b.CostTerms().size());
  BOOST_TEST(a.CostTerms()[0]->Name() == b.CostTerms()[0]->Name());
  BOOST_TEST(a.JacobianPattern() == b.JacobianPattern());
  BOOST_TEST(a.HasHessian() == b.HasHessian());
  BOOST_TEST(a.HessianPattern() == b.HessianPattern());
}

}  // namespace

BOOST_AUTO_TEST_CASE(cholesky_slacks_from_pieces_equal_the_branches) {
  std::mt19937 rng(7);
  for (int n : {2, 4})
    for (const SynthOptions& o : Requests()) {
      BOOST_TEST_CONTEXT(o.form << " " << o.objective << (o.normalise ? " normalised" : "") << " n = " << n) {
        const Case c = RobotCase(n);
        const Formulation f = BuildCholeskySlacks({c.A, c.B, c.Q, FormOf(o.form), ObjectiveOf(o.objective), o}, c.P0);
        const reference::Built ref = reference::Build(c.A, c.B, o, c.Q, c.P0);
        BOOST_TEST((f.kind == FormulationKind::kCholeskySlacks));
        ExpectSameProblem(f.problem, ref.problem);
        const int m = f.problem.NumConstraints(), nv = f.problem.NumVariables();
        for (int k = 0; k < 3; ++k) {
          const Eigen::VectorXd x = RandomPoint(rng, f.problem);
          Eigen::VectorXd g1(m), g2(m), d1 = Eigen::VectorXd::Zero(nv), d2 = Eigen::VectorXd::Zero(nv);
          f.problem.Constraints(x, g1);
          ref.problem.Constraints(x, g2);
          BOOST_TEST((g1.array() == g2.array()).all());
          BOOST_TEST(f.problem.Cost(x) == ref.problem.Cost(x));
          f.problem.CostGradient(x, d1);
          ref.problem.CostGradient(x, d2);
          BOOST_TEST((d1.array() == d2.array()).all());
          BOOST_TEST((f.problem.DenseJacobian(x).array() == ref.problem.DenseJacobian(x).array()).all());
          const Eigen::VectorXd lambda = RandomPoint(rng, f.problem).head(m);
          BOOST_TEST((f.problem.DenseLagrangianHessian(x, 0.7, lambda).array() ==
                      ref.problem.DenseLagrangianHessian(x, 0.7, lambda).array()).all());
          BOOST_TEST((f.P(x).array() == FromVech(x, 0, n).array()).all());
        }
      }
    }
}

BOOST_AUTO_TEST_CASE(minors_from_pieces_equal_the_branches) {
  std::mt19937 rng(11);
  for (int n : {1, 2})
    for (const SynthOptions& o : Requests()) {
      BOOST_TEST_CONTEXT(o.form << " " << o.objective << (o.normalise ? " normalised" : "") << " n = " << n) {
        Case c = RobotCase(2);
        if (n == 1) c = {Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::MatrixXd::Constant(1, 1, 1.0),
                         Eigen::MatrixXd::Constant(1, 1, 0.3), Eigen::MatrixXd::Constant(1, 1, 2.0)};
        for (const Eigen::MatrixXd* start : std::vector<const Eigen::MatrixXd*>{nullptr, &c.P0}) {
          const Formulation f = BuildMinors({c.A, c.B, c.Q, FormOf(o.form), ObjectiveOf(o.objective), o}, start);
          const reference::Minors ref(n, o);
          BOOST_TEST((f.kind == FormulationKind::kMinors));
          BOOST_REQUIRE_EQUAL(f.problem.NumVariables(), ref.size);
          BOOST_REQUIRE_EQUAL(f.problem.NumConstraints(), ref.blocks * (n == 1 ? 1 : 3));
          BOOST_REQUIRE_EQUAL(f.initial_step.size(), static_cast<std::size_t>(ref.size));
          // The start: P = I or the given P, with q, t, s as BuildMinors set them.
          const Eigen::VectorXd x0 = f.problem.InitialValues();
          BOOST_TEST((FromVech(x0, 0, n).array() == (start ? *start : Eigen::MatrixXd::Identity(n, n)).array()).all());
          if (ref.q >= 0 && !start) BOOST_TEST(x0(ref.q) == (o.objective == Objective::kMaxRate ? o.qmin : 0.0));
          if (ref.q >= 0) BOOST_TEST(f.problem.VariableLower()(ref.q) == (o.objective == Objective::kMaxRate ? o.qmin : -o.bound));
          if (ref.t >= 0 && !start) BOOST_TEST(x0(ref.t) == 2.0);
          if (ref.s >= 0 && !start) BOOST_TEST(x0(ref.s) == 0.5);
          for (int k = 0; k < 3; ++k) {
            const Eigen::VectorXd x = RandomPoint(rng, f.problem);
            Eigen::VectorXd g(f.problem.NumConstraints());
            f.problem.Constraints(x, g);
            BOOST_TEST((g.array() == ref.Constraints(c.A, c.B, o, c.Q, x).array()).all());
            BOOST_TEST(f.problem.Cost(x) == ref.Cost(o, x, n));
          }
        }
      }
    }
}

BOOST_AUTO_TEST_CASE(eigenvalue_formulation_from_pieces_equals_the_branches) {
  std::mt19937 rng(13);
  for (const SynthOptions& o : Requests()) {
    BOOST_TEST_CONTEXT(o.form << " " << o.objective << (o.normalise ? " normalised" : "")) {
      const Case c = RobotCase(4);
      const Formulation f = BuildEigenvalue({c.A, c.B, c.Q, FormOf(o.form), ObjectiveOf(o.objective), o});
      BOOST_TEST((f.kind == FormulationKind::kEigenvalue));
      BOOST_TEST(f.problem.NumVariables() == VechSize(4));
      BOOST_TEST(f.problem.InitialValues().isZero(0.0));
      for (int k = 0; k < 3; ++k) {
        const Eigen::VectorXd x = RandomPoint(rng, f.problem) * 0.1;
        Eigen::VectorXd g(f.problem.NumConstraints());
        f.problem.Constraints(x, g);
        const Eigen::VectorXd want = reference::EigenConstraints(c.A, c.B, o, c.Q, x);
        BOOST_REQUIRE_EQUAL(g.size(), want.size());
        BOOST_TEST((g.array() == want.array()).all());
        BOOST_TEST(f.problem.Cost(x) == reference::EigenCost(c.A, c.B, o, x));
        BOOST_TEST((f.P(x).array() == reference::EigenP(x, 4).array()).all());
      }
    }
  }
}
