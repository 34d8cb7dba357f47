#define BOOST_TEST_MODULE nlp
#include <boost/test/unit_test.hpp>
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "solvers/common/errors.h"
#include "solvers/nlp/nlp.h"
#include "solvers/nlp/solver.h"

namespace bdata = boost::unit_test::data;
using namespace concord::nlp;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

const std::vector<std::string> kAllBackends = {"ipopt", "nlopt/slsqp", "nlopt/mma",
                                               "nlopt/cobyla"};
// MMA takes no equality constraints.
const std::vector<std::string> kEqualityBackends = {"ipopt", "nlopt/slsqp", "nlopt/cobyla"};

// "ipopt" or "nlopt/<algorithm>", with the settings each backend is tested at. The defaults for
// Ipopt and SLSQP. MMA at tolerance 1e-9 accepts a point 1.6e-8 outside the two-sided test
// constraint (its inner iterations allow that once feasible; the independent check then says
// kFailed), so it is tested at 1e-8, and both MMA and COBYLA converge slowly (more evaluations).
SolverOptions OptionsFor(const std::string& spec) {
  SolverOptions o;
  const auto slash = spec.find('/');
  if (slash == std::string::npos) return o;
  o.algorithm = spec.substr(slash + 1);
  if (o.algorithm == "mma") {
    o.tolerance = 1e-8;
    o.max_iterations = 20000;
  } else if (o.algorithm == "cobyla") {
    o.tolerance = 1e-8;
    o.max_iterations = 50000;
  }
  return o;
}

SolveResult SolveWith(const std::string& spec, const Problem& problem, SolverOptions options) {
  const SolveResult r = MakeSolver(spec.substr(0, spec.find('/')))->Solve(problem, options);
  // Invariants of every result: a feasible status means the independent check passed.
  if (r.feasible()) BOOST_TEST(r.constraint_violation <= r.options.constraint_tolerance);
  BOOST_TEST(r.options.algorithm == options.algorithm);
  return r;
}
SolveResult SolveWith(const std::string& spec, const Problem& problem) {
  return SolveWith(spec, problem, OptionsFor(spec));
}

// COBYLA does not always meet its own stopping test (on HS071 it never does below tolerance
// 1e-6, while its best point is exact to 1e-9): an evaluation limit at a feasible point counts.
bool Converged(const std::string& spec, const SolveResult& r) {
  if (spec == "nlopt/cobyla" && r.status == SolveStatus::kIterationLimit) {
    return r.constraint_violation <= r.options.constraint_tolerance;
  }
  return r.optimal();
}

// Relative accuracy expected of each backend on smooth, well-posed test problems (MMA stops on
// its ftol test with x correct to about 1e-5).
double AccuracyOf(const std::string& spec) {
  if (spec == "nlopt/cobyla") return 1e-4;
  if (spec == "nlopt/mma") return 1e-5;
  return 1e-6;
}

std::string Describe(const SolveResult& r) {
  return r.solver + ": " + ToString(r.status) + " (" + r.solver_status + ") " + r.message +
         " f=" + std::to_string(r.objective) + " viol=" + std::to_string(r.constraint_violation) +
         " it=" + std::to_string(r.iterations);
}

VectorXd Vec(std::initializer_list<double> v) {
  VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) out[i++] = d;
  return out;
}

// ---- Test problems (derivatives written out by hand; each is checked by CheckDerivatives) ----

// Hock-Schittkowski 71: min x0 x3 (x0 + x1 + x2) + x2, x0 x1 x2 x3 >= 25, |x|^2 = 40, 1 <= x <= 5.
// The objective is split into two terms and the constraints into two blocks, to exercise the
// summing and stacking.
constexpr double kHs071Optimum = 17.0140173;

Problem Hs071() {
  Problem p;
  const VariableRange v = p.AddVariables("x", Vec({1, 1, 1, 1}), Vec({5, 5, 5, 5}), Vec({1, 5, 5, 1}));
  const int o = v.offset;

  CostFunctions cubic;
  cubic.value = [o](const ConstVectorRef& x) {
    return x[o] * x[o + 3] * (x[o] + x[o + 1] + x[o + 2]);
  };
  cubic.gradient = [o](const ConstVectorRef& x, VectorRef g) {
    const double s = x[o] + x[o + 1] + x[o + 2];
    g[o] = x[o + 3] * (s + x[o]);
    g[o + 1] = x[o] * x[o + 3];
    g[o + 2] = x[o] * x[o + 3];
    g[o + 3] = x[o] * s;
  };
  // Nonzeros of the lower triangle: (0,0) (1,0) (2,0) (3,0) (3,1) (3,2).
  cubic.hessian_pattern = {{o, o}, {o + 1, o}, {o + 2, o}, {o + 3, o}, {o + 3, o + 1}, {o + 3, o + 2}};
  cubic.hessian = [o](const ConstVectorRef& x, double* h) {
    h[0] = 2 * x[o + 3];
    h[1] = x[o + 3];
    h[2] = x[o + 3];
    h[3] = 2 * x[o] + x[o + 1] + x[o + 2];
    h[4] = x[o];
    h[5] = x[o];
  };
  p.AddCost(MakeCost("cubic", cubic));
  Eigen::SparseMatrix<double> zero(4, 4);
  p.AddCost(MakeQuadraticCost("linear", zero, Vec({0, 0, 1, 0})));

  ConstraintFunctions product;
  product.value = [o](const ConstVectorRef& x, VectorRef g) {
    g[0] = x[o] * x[o + 1] * x[o + 2] * x[o + 3];
  };
  product.jacobian_pattern = DensePattern(1, o, 4);
  product.jacobian = [o](const ConstVectorRef& x, double* j) {
    j[0] = x[o + 1] * x[o + 2] * x[o + 3];
    j[1] = x[o] * x[o + 2] * x[o + 3];
    j[2] = x[o] * x[o + 1] * x[o + 3];
    j[3] = x[o] * x[o + 1] * x[o + 2];
  };
  // Upper-triangle entries on purpose: the problem folds them into the lower triangle.
  product.hessian_pattern = {{o, o + 1}, {o, o + 2}, {o, o + 3}, {o + 1, o + 2}, {o + 1, o + 3}, {o + 2, o + 3}};
  product.hessian = [o](const ConstVectorRef& x, const ConstVectorRef& l, double* h) {
    h[0] = l[0] * x[o + 2] * x[o + 3];
    h[1] = l[0] * x[o + 1] * x[o + 3];
    h[2] = l[0] * x[o + 1] * x[o + 2];
    h[3] = l[0] * x[o] * x[o + 3];
    h[4] = l[0] * x[o] * x[o + 2];
    h[5] = l[0] * x[o] * x[o + 1];
  };
  p.AddConstraint(MakeConstraint("product", Vec({25}), Vec({kInfinity}), product));

  ConstraintFunctions sphere;
  sphere.value = [o](const ConstVectorRef& x, VectorRef g) { g[0] = x.segment(o, 4).squaredNorm(); };
  sphere.jacobian_pattern = DensePattern(1, o, 4);
  sphere.jacobian = [o](const ConstVectorRef& x, double* j) {
    for (int i = 0; i < 4; ++i) j[i] = 2 * x[o + i];
  };
  sphere.hessian_pattern = {{o, o}, {o + 1, o + 1}, {o + 2, o + 2}, {o + 3, o + 3}};
  sphere.hessian = [](const ConstVectorRef&, const ConstVectorRef& l, double* h) {
    for (int i = 0; i < 4; ++i) h[i] = 2 * l[0];
  };
  p.AddConstraint(MakeConstraint("sphere", Vec({40}), Vec({40}), sphere));
  return p;
}

// Strictly convex QP with equalities: min ½ xᵀQx + cᵀx, A x = b. Solution from the KKT system.
struct Qp {
  MatrixXd q, a;
  VectorXd c, b;
};
Qp QpData() {
  Qp d;
  d.q = MatrixXd(4, 4);
  d.q << 4, 1, 0, 0.5,  //
      1, 3, 0.2, 0,     //
      0, 0.2, 2, 0.3,   //
      0.5, 0, 0.3, 5;
  d.c = Vec({-1, 2, -3, 0.5});
  d.a = MatrixXd(2, 4);
  d.a << 1, 1, 1, 1,  //
      1, -1, 2, 0;
  d.b = Vec({1, 0.5});
  return d;
}
Problem ConvexQp() {
  const Qp d = QpData();
  Problem p;
  p.AddVariables("x", 4, -kInfinity, kInfinity, 0.0);
  p.AddCost(MakeQuadraticCost("quadratic", d.q.sparseView(), d.c));
  p.AddConstraint(MakeLinearConstraint("affine", d.a.sparseView(), d.b, d.b));
  return p;
}
VectorXd ConvexQpSolution() {
  const Qp d = QpData();
  MatrixXd kkt = MatrixXd::Zero(6, 6);
  kkt.topLeftCorner(4, 4) = d.q;
  kkt.topRightCorner(4, 2) = d.a.transpose();
  kkt.bottomLeftCorner(2, 4) = d.a;
  VectorXd rhs(6);
  rhs << -d.c, d.b;
  return kkt.fullPivLu().solve(rhs).head(4);
}

// (1 - x)^2 + 100 (y - x^2)^2, optionally with x <= x_max (then the optimum is (x_max, x_max^2)).
Problem Rosenbrock(double x_max = kInfinity) {
  Problem p;
  p.AddVariables("x", Vec({-kInfinity, -kInfinity}), Vec({x_max, kInfinity}), Vec({-1.2, 1.0}));
  CostFunctions f;
  f.value = [](const ConstVectorRef& x) {
    return std::pow(1 - x[0], 2) + 100 * std::pow(x[1] - x[0] * x[0], 2);
  };
  f.gradient = [](const ConstVectorRef& x, VectorRef g) {
    const double r = x[1] - x[0] * x[0];
    g[0] = -2 * (1 - x[0]) - 400 * x[0] * r;
    g[1] = 200 * r;
  };
  f.hessian_pattern = LowerTrianglePattern(0, 2);  // (0,0) (1,0) (1,1)
  f.hessian = [](const ConstVectorRef& x, double* h) {
    h[0] = 2 - 400 * (x[1] - x[0] * x[0]) + 800 * x[0] * x[0];
    h[1] = -400 * x[0];
    h[2] = 200;
  };
  p.AddCost(MakeCost("rosenbrock", f));
  return p;
}

// min x + y on the circle x^2 + y^2 = 2: (-1, -1).
Problem Circle() {
  Problem p;
  p.AddVariables("x", Vec({-kInfinity, -kInfinity}), Vec({kInfinity, kInfinity}), Vec({0.3, -1.2}));
  p.AddCost(MakeQuadraticCost("sum", Eigen::SparseMatrix<double>(2, 2), Vec({1, 1})));
  ConstraintFunctions c;
  c.value = [](const ConstVectorRef& x, VectorRef g) { g[0] = x.squaredNorm(); };
  c.jacobian_pattern = DensePattern(1, 0, 2);
  c.jacobian = [](const ConstVectorRef& x, double* j) {
    j[0] = 2 * x[0];
    j[1] = 2 * x[1];
  };
  c.hessian_pattern = {{0, 0}, {1, 1}};
  c.hessian = [](const ConstVectorRef&, const ConstVectorRef& l, double* h) {
    h[0] = h[1] = 2 * l[0];
  };
  p.AddConstraint(MakeConstraint("circle", Vec({2}), Vec({2}), c));
  return p;
}

// Two-sided rows: 1 <= x0^2 + x1^2 <= 4 (upper side active) and -1 <= x2 + x3 <= 1 (lower side
// active), objective (x0-3)^2 + (x1-1)^2 + (x2+2)^2 + (x3+2)^2.
Problem TwoSided() {
  Problem p;
  p.AddVariables("x", 4, -10, 10, 0.5);
  Eigen::SparseMatrix<double> q(4, 4);
  for (int i = 0; i < 4; ++i) q.insert(i, i) = 2.0;
  p.AddCost(MakeQuadraticCost("distance", q, Vec({-6, -2, 4, 4}), 9 + 1 + 4 + 4));
  ConstraintFunctions c;
  c.value = [](const ConstVectorRef& x, VectorRef g) {
    g[0] = x[0] * x[0] + x[1] * x[1];
    g[1] = x[2] + x[3];
  };
  c.jacobian_pattern = {{0, 0}, {0, 1}, {1, 2}, {1, 3}};
  c.jacobian = [](const ConstVectorRef& x, double* j) {
    j[0] = 2 * x[0];
    j[1] = 2 * x[1];
    j[2] = 1;
    j[3] = 1;
  };
  c.hessian_pattern = {{0, 0}, {1, 1}};
  c.hessian = [](const ConstVectorRef&, const ConstVectorRef& l, double* h) {
    h[0] = h[1] = 2 * l[0];
  };
  p.AddConstraint(MakeConstraint("rings", Vec({1, -1}), Vec({4, 1}), c));
  return p;
}
VectorXd TwoSidedSolution() {
  const double s = 2 / std::sqrt(10.0);
  return Vec({3 * s, 1 * s, -0.5, -0.5});
}

// x >= 1 and x <= 0, as two constraint blocks (the bounds on x are free).
Problem Infeasible() {
  Problem p;
  p.AddVariables("x", 1, -kInfinity, kInfinity, 0.5);
  CostFunctions f;
  f.value = [](const ConstVectorRef& x) { return x[0] * x[0]; };
  f.gradient = [](const ConstVectorRef& x, VectorRef g) { g[0] = 2 * x[0]; };
  f.hessian_pattern = {{0, 0}};
  f.hessian = [](const ConstVectorRef&, double* h) { h[0] = 2; };
  p.AddCost(MakeCost("square", f));
  Eigen::SparseMatrix<double> one(1, 1);
  one.insert(0, 0) = 1.0;
  p.AddConstraint(MakeLinearConstraint("at_least_one", one, Vec({1}), Vec({kInfinity})));
  p.AddConstraint(MakeLinearConstraint("at_most_zero", one, Vec({-kInfinity}), Vec({0})));
  return p;
}

// min x, x free.
Problem Unbounded() {
  Problem p;
  p.AddVariables("x", 1, -kInfinity, kInfinity, 0.0);
  p.AddCost(MakeQuadraticCost("x", Eigen::SparseMatrix<double>(1, 1), Vec({1})));
  return p;
}

}  // namespace

// ---- Problem building and the derivative checker ----

BOOST_AUTO_TEST_CASE(problem_stacks_blocks_and_merges_patterns) {
  const Problem p = Hs071();
  BOOST_TEST(p.NumVariables() == 4);
  BOOST_TEST(p.NumConstraints() == 2);
  BOOST_TEST(p.ConstraintOffset("sphere") == 1);
  BOOST_TEST(p.DescribeVariable(2) == "x[2]");
  BOOST_TEST(p.DescribeConstraint(1) == "sphere");
  BOOST_TEST(p.JacobianPattern().size() == 8u);
  BOOST_TEST(p.HasHessian());
  // Cost (6 entries), product (6, folded to the lower triangle; 3 shared with the cost) and
  // sphere (4 diagonal, 1 shared): 10 unique lower-triangle entries of a dense 4 x 4.
  BOOST_TEST(p.HessianPattern().size() == 10u);
  for (const Entry& e : p.HessianPattern()) BOOST_TEST(e.row >= e.col);

  const VectorXd x = Vec({1.5, 2.5, 3.5, 4.5});
  const VectorXd l = Vec({0.7, -1.3});
  const MatrixXd h = p.DenseLagrangianHessian(x, 2.0, l);
  MatrixXd expected = MatrixXd::Zero(4, 4);
  const double s = x[0] + x[1] + x[2];
  MatrixXd hf(4, 4);
  hf << 2 * x[3], x[3], x[3], s + x[0],  //
      x[3], 0, 0, x[0],                   //
      x[3], 0, 0, x[0],                   //
      s + x[0], x[0], x[0], 0;
  MatrixXd hp(4, 4);
  hp << 0, x[2] * x[3], x[1] * x[3], x[1] * x[2],  //
      x[2] * x[3], 0, x[0] * x[3], x[0] * x[2],    //
      x[1] * x[3], x[0] * x[3], 0, x[0] * x[1],    //
      x[1] * x[2], x[0] * x[2], x[0] * x[1], 0;
  expected = 2.0 * hf + l[0] * hp + l[1] * 2.0 * MatrixXd::Identity(4, 4);
  BOOST_TEST((h - expected).cwiseAbs().maxCoeff() < 1e-12);

  const Problem::Violation v = p.MaxViolation(Vec({1, 5, 5, 1}));  // product 25 ok, |x|^2 = 52
  BOOST_TEST(v.value == 12.0);
  BOOST_TEST(v.where == "sphere");
  BOOST_TEST(p.MaxViolation(Vec({0.5, 5, 5, 1})).where == "product");  // 12.5 < 25 beats 0.5
  BOOST_TEST(p.MaxViolation(Vec({NAN, 5, 5, 1})).value == kInfinity);
}

BOOST_AUTO_TEST_CASE(problem_refuses_bad_pieces) {
  Problem p;
  p.AddVariables("x", 2, -1, 1, 0);
  BOOST_CHECK_THROW(p.AddVariables("x", 1), concord::InputError);                 // twice
  BOOST_CHECK_THROW(p.AddVariables("y", 1, 2.0, 1.0), concord::InputError);       // lower > upper
  BOOST_CHECK_THROW(p.AddVariables("y", 1, NAN, 1.0), concord::InputError);
  BOOST_CHECK_THROW(p.AddVariables("y", 1, kInfinity, kInfinity), concord::InputError);
  BOOST_CHECK_THROW(p.AddVariables("y", 0), concord::InputError);
  BOOST_CHECK_THROW(p.Variables("nope"), concord::InputError);
  BOOST_CHECK_THROW(p.SetInitialValues("x", Vec({1})), concord::InputError);

  ConstraintFunctions c;
  c.value = [](const ConstVectorRef& x, VectorRef g) { g[0] = x[0]; };
  c.jacobian_pattern = {{0, 2}};  // column 2 does not exist
  c.jacobian = [](const ConstVectorRef&, double* j) { j[0] = 1; };
  BOOST_CHECK_THROW(p.AddConstraint(MakeConstraint("c", Vec({0}), Vec({1}), c)),
                    concord::InputError);
  c.jacobian_pattern = {{1, 0}};  // row 1 of a 1-row block
  BOOST_CHECK_THROW(p.AddConstraint(MakeConstraint("c", Vec({0}), Vec({1}), c)),
                    concord::InputError);
  c.jacobian_pattern = {{0, 0}};
  BOOST_CHECK_THROW(p.AddConstraint(MakeConstraint("c", Vec({2}), Vec({1}), c)),
                    concord::InputError);
  BOOST_CHECK_THROW(MakeConstraint("c", Vec({0, 0}), Vec({1}), c), concord::InputError);
  p.AddConstraint(MakeConstraint("c", Vec({0}), Vec({1}), c));
  BOOST_CHECK_THROW(p.AddConstraint(MakeConstraint("c", Vec({0}), Vec({1}), c)),
                    concord::InputError);
  BOOST_TEST(!p.HasHessian());  // c has none
  try {
    c.jacobian_pattern = {{0, 7}};
    p.AddConstraint(MakeConstraint("named", Vec({0}), Vec({1}), c));
    BOOST_FAIL("expected an exception");
  } catch (const concord::InputError& e) {
    BOOST_TEST(std::string(e.what()).find("'named'") != std::string::npos, e.what());
  }
  // Sizes are dimension errors naming the piece, the vector and the size expected.
  try {
    p.SetInitialValues("x", Vec({1}));
    BOOST_FAIL("expected a DimensionError");
  } catch (const concord::DimensionError& e) {
    BOOST_TEST(std::string(e.what()) == "nlp::Problem: variable block 'x': initial is 1 x 1, expected 2 x 1");
  }
  BOOST_CHECK_THROW(MakeConstraint("c", Vec({0, 0}), Vec({1}), c), concord::DimensionError);
  BOOST_CHECK_THROW(p.SetInitialValues(Vec({1, 2, 3})), concord::DimensionError);
  BOOST_CHECK_THROW(MakeQuadraticCost("q", Eigen::SparseMatrix<double>(2, 3), Vec({0, 0})),
                    concord::DimensionError);
  Eigen::SparseMatrix<double> a(2, 2);
  a.insert(0, 0) = 1.0;
  try {
    MakeLinearConstraint("lin", a, Vec({0}), Vec({1}));
    BOOST_FAIL("expected a DimensionError");
  } catch (const concord::DimensionError& e) {
    BOOST_TEST(std::string(e.what()) == "nlp::Problem: linear constraint 'lin': A is 2 x 2, expected 1 x any");
  }
  // A Hessian asked of a problem without one is the caller's mistake.
  std::vector<double> values(8);
  BOOST_CHECK_THROW(p.LagrangianHessian(Vec({0, 0}), 1.0, Vec({0}), values.data()), concord::InputError);
  BOOST_CHECK_THROW(CheckDerivatives(p, Vec({0})), concord::DimensionError);
  BOOST_CHECK_THROW(CheckDerivatives(p, Vec({0, 0}), -1.0), concord::InputError);
}

BOOST_AUTO_TEST_CASE(derivatives_of_every_test_problem) {
  struct Case {
    std::string name;
    Problem problem;
    std::vector<VectorXd> points;
  };
  const std::vector<Case> cases = {
      {"hs071", Hs071(), {Vec({1, 5, 5, 1}), Vec({1.3, 4.2, 3.1, 1.7})}},
      {"qp", ConvexQp(), {Vec({0, 0, 0, 0}), Vec({0.3, -1.2, 2.5, 0.1})}},
      {"rosenbrock", Rosenbrock(), {Vec({-1.2, 1}), Vec({0.7, 0.3})}},
      {"rosenbrock_bounded", Rosenbrock(0.5), {Vec({0.4, 0.2})}},
      {"circle", Circle(), {Vec({0.3, -1.2}), Vec({-1, -1})}},
      {"two_sided", TwoSided(), {Vec({0.5, 0.5, 0.5, 0.5}), Vec({1.7, -0.4, -0.2, 0.9})}},
      {"infeasible", Infeasible(), {Vec({0.5})}},
      {"unbounded", Unbounded(), {Vec({-3})}},
  };
  for (const auto& c : cases) {
    BOOST_TEST_CONTEXT(c.name) {
      BOOST_TEST(c.problem.HasHessian());
      for (const auto& x : c.points) {
        const DerivativeErrors e = CheckDerivatives(c.problem, x, 1e-6);
        BOOST_TEST(e.hessian_checked);
        BOOST_TEST(e.Max() < 1e-6, "max error " << e.Max() << " at " << e.worst);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(derivative_check_catches_wrong_and_missing_entries) {
  // A wrong Jacobian value.
  {
    Problem p;
    p.AddVariables("x", 2, -kInfinity, kInfinity, 0.0);
    ConstraintFunctions c;
    c.value = [](const ConstVectorRef& x, VectorRef g) { g[0] = x[0] * x[1]; };
    c.jacobian_pattern = DensePattern(1, 0, 2);
    c.jacobian = [](const ConstVectorRef& x, double* j) {
      j[0] = x[1];
      j[1] = 1.1 * x[0];  // should be x[0]
    };
    c.hessian_pattern = {{1, 0}};
    c.hessian = [](const ConstVectorRef&, const ConstVectorRef& l, double* h) { h[0] = l[0]; };
    p.AddConstraint(MakeConstraint("bilinear", Vec({0}), Vec({0}), c));
    const DerivativeErrors e = CheckDerivatives(p, Vec({2.0, 3.0}));
    BOOST_TEST(e.jacobian > 0.1);
    BOOST_TEST(e.worst.find("bilinear") != std::string::npos, e.worst);
  }
  // A Hessian entry missing from the pattern, and a wrong gradient.
  {
    Problem p;
    p.AddVariables("x", 2, -kInfinity, kInfinity, 0.0);
    CostFunctions f;
    f.value = [](const ConstVectorRef& x) { return x[0] * x[0] * x[1]; };
    f.gradient = [](const ConstVectorRef& x, VectorRef g) {
      g[0] = 2 * x[0] * x[1];
      g[1] = x[0] * x[0] + 0.01;
    };
    f.hessian_pattern = {{0, 0}};  // (1, 0) = 2 x0 is missing
    f.hessian = [](const ConstVectorRef& x, double* h) { h[0] = 2 * x[1]; };
    p.AddCost(MakeCost("cubic", f));
    const DerivativeErrors e = CheckDerivatives(p, Vec({1.5, -0.5}));
    BOOST_TEST(e.gradient > 1e-3);
    BOOST_TEST(e.hessian > 0.5);  // a missing entry counts |fd| / max(1, |fd|)
  }
}

// ---- Registry ----

BOOST_AUTO_TEST_CASE(registry) {
  const std::vector<std::string> names = SolverNames();  // the built-ins first, in this order
  BOOST_TEST_REQUIRE(names.size() >= 2u);
  BOOST_TEST((std::vector<std::string>(names.begin(), names.begin() + 2) == std::vector<std::string>{"ipopt", "nlopt"}));
  for (const auto& name : SolverNames()) {
    const auto solver = MakeSolver(name);
    BOOST_TEST(solver->Name() == name);
    BOOST_TEST(solver->available());
    BOOST_TEST(solver->enabled());
    BOOST_TEST(!Solvers().Get(name).summary.empty());
  }
  BOOST_TEST(Solvers().Get("ipopt").capabilities.exact_hessian);
  BOOST_TEST(Solvers().Get("ipopt").capabilities.detects_infeasibility);
  BOOST_TEST(!Solvers().Get("nlopt").capabilities.detects_infeasibility);
  BOOST_TEST(NloptAlgorithmNames() == (std::vector<std::string>{"slsqp", "mma", "cobyla"}));
  // An unknown name is refused with the list, never served by another backend.
  try {
    MakeSolver("ipopf");
    BOOST_FAIL("an unknown solver was accepted");
  } catch (const concord::InputError& e) {
    const std::string m = e.what();
    BOOST_TEST(m.find("unknown nlp solver 'ipopf'") != std::string::npos, m);
    BOOST_TEST(m.find("ipopt, nlopt") != std::string::npos, m);
    BOOST_TEST(m.find("did you mean 'ipopt'") != std::string::npos, m);
  }
  SolverOptions bad;
  bad.algorithm = "bfgs";
  try {
    MakeSolver("nlopt")->Solve(Circle(), bad);
    BOOST_FAIL("an unknown algorithm was accepted");
  } catch (const concord::InputError& e) {
    BOOST_TEST(e.field() == "algorithm");
    BOOST_TEST(std::string(e.what()).find("slsqp, mma, cobyla") != std::string::npos, e.what());
  }
  bad = {};
  bad.tolerance = -1;
  try {
    MakeSolver("ipopt")->Solve(Circle(), bad);
    BOOST_FAIL("a negative tolerance was accepted");
  } catch (const concord::InputError& e) {
    BOOST_TEST(std::string(e.what()) == "nlp::SolverOptions: tolerance: must be a finite number > 0, got -1");
  }
  bad = {};
  bad.max_iterations = 0;
  BOOST_CHECK_THROW(MakeSolver("nlopt")->Solve(Circle(), bad), concord::InputError);
  BOOST_CHECK_THROW(MakeSolver("ipopt")->Solve(Problem(), SolverOptions()), concord::InputError);
}

// A backend a user registers is reachable by name like the built-ins.
BOOST_AUTO_TEST_CASE(a_user_backend_is_reachable_by_name) {
  struct Stub final : Solver {
    std::string Name() const override { return "stub"; }
    bool available() const override { return true; }
    bool enabled() const override { return true; }
    SolveResult Solve(const Problem& problem, const SolverOptions& options) const override {
      SolveResult r;
      r.solver = Name();
      r.x = problem.InitialValues();
      return r;
    }
  };
  Solvers().Add({"stub", "a test backend", {}, [] { return std::make_unique<Stub>(); }});
  BOOST_TEST(MakeSolver("stub")->Name() == "stub");
  const auto names = SolverNames();
  BOOST_TEST(names.back() == "stub");
  BOOST_CHECK_THROW(Solvers().Add({"stub", "", {}, [] { return std::make_unique<Stub>(); }}),
                    concord::InternalError);
}

// NLopt's first steps: one finite positive step per variable, or a clear refusal. COBYLA runs
// on its trust radius alone (no ftol_rel, which can end a run at an infeasible iterate).
BOOST_AUTO_TEST_CASE(nlopt_initial_step) {
  const Problem p = Circle();
  SolverOptions o = OptionsFor("nlopt/cobyla");
  o.initial_step.assign(p.NumVariables() + 1, 0.1);
  BOOST_CHECK_THROW(MakeSolver("nlopt")->Solve(p, o), concord::DimensionError);
  o.initial_step.assign(p.NumVariables(), -1.0);
  BOOST_CHECK_THROW(MakeSolver("nlopt")->Solve(p, o), concord::InputError);
  o.initial_step.assign(p.NumVariables(), 0.1);
  const SolveResult r = SolveWith("nlopt/cobyla", p, o);
  BOOST_TEST(Converged("nlopt/cobyla", r), Describe(r));
  bool step = false, ftol = false;
  for (const auto& [name, value] : r.backend_options) {
    step |= name == "initial_step";
    ftol |= name == "ftol_rel";
  }
  BOOST_TEST(step);
  BOOST_TEST(!ftol);
}

// ---- Backends on the test problems ----

BOOST_DATA_TEST_CASE(hs071_known_optimum, bdata::make(kEqualityBackends), spec) {
  const Problem p = Hs071();
  const SolveResult r = SolveWith(spec, p);
  BOOST_TEST_MESSAGE(Describe(r));
  BOOST_TEST(Converged(spec, r), Describe(r));
  BOOST_TEST(std::abs(r.objective - kHs071Optimum) / kHs071Optimum < std::max(AccuracyOf(spec), 1e-7));
  BOOST_TEST(r.constraint_violation <= r.options.constraint_tolerance);
  BOOST_TEST(r.objective == p.Cost(r.x));  // recomputed, not the backend's word
  BOOST_TEST(r.wall_time_s > 0.0);
  BOOST_TEST(r.iterations > 0);
  BOOST_TEST(!r.backend_options.empty());
  if (spec == "ipopt") {
    BOOST_TEST(r.multipliers.size() == 2);
    BOOST_TEST(r.options.exact_hessian);
    BOOST_TEST(r.solver_status == "Solve_Succeeded");
  }
}

BOOST_AUTO_TEST_CASE(backends_agree_on_hs071) {
  const Problem p = Hs071();
  const SolveResult ref = SolveWith("ipopt", p);
  BOOST_REQUIRE(ref.optimal());
  for (const auto& spec : kEqualityBackends) {
    const SolveResult r = SolveWith(spec, p);
    BOOST_TEST_CONTEXT(spec) {
      BOOST_TEST(Converged(spec, r), Describe(r));
      BOOST_TEST(std::abs(r.objective - ref.objective) / std::abs(ref.objective) <
                 (spec == "nlopt/cobyla" ? 1e-4 : 1e-6));
    }
  }
}

BOOST_DATA_TEST_CASE(convex_qp_closed_form, bdata::make(kEqualityBackends), spec) {
  const Problem p = ConvexQp();
  const VectorXd expected = ConvexQpSolution();
  const SolveResult r = SolveWith(spec, p);
  BOOST_TEST_MESSAGE(Describe(r));
  BOOST_TEST(Converged(spec, r), Describe(r));
  BOOST_TEST((r.x - expected).lpNorm<Eigen::Infinity>() < 10 * AccuracyOf(spec),
             "x error " << (r.x - expected).lpNorm<Eigen::Infinity>());
  BOOST_TEST(std::abs(r.objective - p.Cost(expected)) < AccuracyOf(spec) * (1 + std::abs(r.objective)));
}

BOOST_DATA_TEST_CASE(rosenbrock_unconstrained_and_bounded, bdata::make(kAllBackends), spec) {
  {
    const SolveResult r = SolveWith(spec, Rosenbrock());
    BOOST_TEST_MESSAGE(Describe(r));
    BOOST_TEST(Converged(spec, r), Describe(r));
    BOOST_TEST((r.x - Vec({1, 1})).lpNorm<Eigen::Infinity>() < 100 * AccuracyOf(spec),
               "unconstrained x = " << r.x.transpose());
  }
  {
    const SolveResult r = SolveWith(spec, Rosenbrock(0.5));
    BOOST_TEST_MESSAGE(Describe(r));
    BOOST_TEST(Converged(spec, r), Describe(r));
    BOOST_TEST((r.x - Vec({0.5, 0.25})).lpNorm<Eigen::Infinity>() < 100 * AccuracyOf(spec),
               "bounded x = " << r.x.transpose());
    BOOST_TEST(r.x[0] <= 0.5);  // bounds hold exactly
  }
}

BOOST_DATA_TEST_CASE(equality_on_a_circle, bdata::make(kEqualityBackends), spec) {
  const SolveResult r = SolveWith(spec, Circle());
  BOOST_TEST_MESSAGE(Describe(r));
  BOOST_TEST(Converged(spec, r), Describe(r));
  BOOST_TEST((r.x - Vec({-1, -1})).lpNorm<Eigen::Infinity>() < 10 * AccuracyOf(spec),
             "x = " << r.x.transpose());
  BOOST_TEST(std::abs(r.objective + 2.0) < AccuracyOf(spec));
  if (spec == "ipopt") {
    // Stationarity of f + λ g at (-1, -1): 1 + 2 λ x = 0, so λ = 1/2.
    BOOST_TEST(std::abs(r.multipliers[0] - 0.5) < 1e-6);
  }
}

BOOST_DATA_TEST_CASE(two_sided_constraints, bdata::make(kAllBackends), spec) {
  const Problem p = TwoSided();
  const VectorXd expected = TwoSidedSolution();
  const SolveResult r = SolveWith(spec, p);
  BOOST_TEST_MESSAGE(Describe(r));
  BOOST_TEST(Converged(spec, r), Describe(r));
  BOOST_TEST((r.x - expected).lpNorm<Eigen::Infinity>() < 10 * AccuracyOf(spec),
             "x = " << r.x.transpose());
  BOOST_TEST(std::abs(r.objective - p.Cost(expected)) < AccuracyOf(spec) * (1 + p.Cost(expected)));
}

BOOST_DATA_TEST_CASE(infeasible_is_never_optimal, bdata::make(kAllBackends), spec) {
  const SolveResult r = SolveWith(spec, Infeasible());
  BOOST_TEST_MESSAGE(Describe(r));
  BOOST_TEST((r.status == SolveStatus::kInfeasible || r.status == SolveStatus::kFailed),
             Describe(r));
  BOOST_TEST(r.constraint_violation > r.options.constraint_tolerance);
  BOOST_TEST(!r.message.empty());
  if (spec == "ipopt") BOOST_TEST(r.status == SolveStatus::kInfeasible, Describe(r));
  // Where NLopt claims convergence, the independent check must have overruled it.
  const std::string& code = r.solver_status;
  if (code == "SUCCESS" || code == "FTOL_REACHED" || code == "XTOL_REACHED") {
    BOOST_TEST(r.status == SolveStatus::kFailed);
    BOOST_TEST(r.message.find("violates") != std::string::npos, r.message);
  }
}

BOOST_DATA_TEST_CASE(unbounded_is_never_optimal, bdata::make(kAllBackends), spec) {
  const SolveResult r = SolveWith(spec, Unbounded());
  BOOST_TEST_MESSAGE(Describe(r));
  BOOST_TEST(!r.feasible(), Describe(r));
  if (spec == "ipopt" || spec == "nlopt/slsqp") {
    BOOST_TEST((r.status == SolveStatus::kUnbounded || r.status == SolveStatus::kIterationLimit),
               Describe(r));
  }
}

BOOST_DATA_TEST_CASE(iteration_limit, bdata::make(kAllBackends), spec) {
  SolverOptions o = OptionsFor(spec);
  o.max_iterations = 3;
  const SolveResult r = SolveWith(spec, Rosenbrock(), o);
  BOOST_TEST(r.status == SolveStatus::kIterationLimit, Describe(r));
  BOOST_TEST(r.options.max_iterations == 3);
  BOOST_TEST(r.iterations <= 4);
}

BOOST_DATA_TEST_CASE(throwing_evaluator_is_a_failed_result, bdata::make(kAllBackends), spec) {
  Problem p = Rosenbrock();
  CostFunctions f;  // zero, but refuses x0 > 0.5, which the path to (1, 1) must cross
  f.value = [](const ConstVectorRef& x) -> double {
    if (x[0] > 0.5) throw std::runtime_error("cost refused x0 > 0.5");
    return 0.0;
  };
  f.gradient = [](const ConstVectorRef&, VectorRef) {};
  f.hessian_pattern = {};
  f.hessian = [](const ConstVectorRef&, double*) {};
  p.AddCost(MakeCost("picky", f));
  // Ipopt takes a throw as an evaluation error and cuts its step back, for ever here: cap it.
  SolverOptions o = OptionsFor(spec);
  if (spec == "ipopt") o.max_iterations = 200;
  SolveResult r;
  BOOST_REQUIRE_NO_THROW(r = SolveWith(spec, p, o));
  BOOST_TEST_MESSAGE(Describe(r));
  BOOST_TEST(!r.optimal(), Describe(r));
  BOOST_TEST(r.message.find("refused") != std::string::npos, r.message);
}

BOOST_AUTO_TEST_CASE(mma_refuses_equality_constraints) {
  const auto nlopt = MakeSolver("nlopt");
  SolverOptions mma;
  mma.algorithm = "mma";
  BOOST_TEST(!nlopt->ExplainUnsupported(Circle(), mma).empty());
  BOOST_TEST(nlopt->ExplainUnsupported(TwoSided(), mma).empty());
  BOOST_CHECK_THROW(nlopt->Solve(Hs071(), mma), concord::InputError);
  for (const auto& spec : kEqualityBackends) {
    BOOST_TEST(MakeSolver(spec.substr(0, spec.find('/')))
                   ->ExplainUnsupported(Hs071(), OptionsFor(spec))
                   .empty());
  }
}

BOOST_AUTO_TEST_CASE(limited_memory_when_a_hessian_is_missing) {
  Problem p = Circle();
  CostFunctions f;  // a zero cost without a Hessian
  f.value = [](const ConstVectorRef&) { return 0.0; };
  f.gradient = [](const ConstVectorRef&, VectorRef) {};
  p.AddCost(MakeCost("no_hessian", f));
  BOOST_TEST(!p.HasHessian());
  const SolveResult r = SolveWith("ipopt", p);
  BOOST_TEST(r.optimal(), Describe(r));
  BOOST_TEST(!r.options.exact_hessian);
  BOOST_TEST(r.message.find("limited-memory") != std::string::npos, r.message);
  BOOST_TEST((r.x - Vec({-1, -1})).lpNorm<Eigen::Infinity>() < 1e-6);
}

// ---- Ipopt: threads and option files ----

BOOST_AUTO_TEST_CASE(ipopt_is_safe_from_parallel_threads) {
  const Problem p = Hs071();
  const SolveResult ref = SolveWith("ipopt", p);
  BOOST_REQUIRE(ref.optimal());
  std::vector<SolveResult> results[2];
  // No Boost.Test assertions inside the threads (they are not thread-safe).
  const auto ipopt = MakeSolver("ipopt");
  auto work = [&p, &ipopt](std::vector<SolveResult>& out) {
    for (int i = 0; i < 20; ++i) out.push_back(ipopt->Solve(p, SolverOptions()));
  };
  std::thread a(work, std::ref(results[0]));
  std::thread b(work, std::ref(results[1]));
  a.join();
  b.join();
  for (const auto& list : results) {
    BOOST_TEST(list.size() == 20u);
    for (const auto& r : list) {
      BOOST_TEST(r.optimal());
      BOOST_TEST(r.iterations == ref.iterations);
      BOOST_TEST((r.x.array() == ref.x.array()).all(), "x differs: " << r.x.transpose());
    }
  }
}

// NLopt needs no lock; this checks that solving one const Problem from two threads is safe.
BOOST_AUTO_TEST_CASE(nlopt_from_parallel_threads) {
  const Problem p = Hs071();
  const auto nlopt = MakeSolver("nlopt");
  const SolveResult ref = nlopt->Solve(p, SolverOptions());
  BOOST_REQUIRE(ref.optimal());
  std::vector<SolveResult> results[2];
  auto work = [&](std::vector<SolveResult>& out) {
    for (int i = 0; i < 20; ++i) out.push_back(nlopt->Solve(p, SolverOptions()));
  };
  std::thread a(work, std::ref(results[0]));
  std::thread b(work, std::ref(results[1]));
  a.join();
  b.join();
  for (const auto& list : results) {
    for (const auto& r : list) BOOST_TEST((r.x.array() == ref.x.array()).all());
  }
}

BOOST_AUTO_TEST_CASE(ipopt_ignores_an_options_file_in_the_working_folder) {
  const Problem p = Hs071();
  const SolveResult ref = SolveWith("ipopt", p);
  BOOST_REQUIRE(ref.optimal());
  BOOST_REQUIRE(ref.iterations > 1);

  const std::filesystem::path previous = std::filesystem::current_path();
  std::string pattern = (std::filesystem::temp_directory_path() / "concord_nlp_XXXXXX").string();
  BOOST_REQUIRE(::mkdtemp(pattern.data()) != nullptr);
  const std::filesystem::path dir = pattern;
  {
    std::ofstream opt(dir / "ipopt.opt");
    opt << "max_iter 1\nprint_level 5\ntol 1e-1\n";
  }
  std::filesystem::current_path(dir);
  SolveResult r;
  try {
    r = SolveWith("ipopt", p);
  } catch (...) {
    std::filesystem::current_path(previous);
    throw;
  }
  std::filesystem::current_path(previous);
  std::filesystem::remove_all(dir);

  BOOST_TEST(r.optimal(), Describe(r));
  BOOST_TEST(r.iterations == ref.iterations);
  BOOST_TEST((r.x.array() == ref.x.array()).all());
  bool disabled = false;
  for (const auto& [name, value] : r.backend_options) {
    if (name == "option_file_name") disabled = value.empty();
  }
  BOOST_TEST(disabled);
}
