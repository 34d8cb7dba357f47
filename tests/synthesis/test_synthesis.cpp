#define BOOST_TEST_MODULE synthesis
#include <boost/test/unit_test.hpp>
#include <boost/test/data/test_case.hpp>

#include <cmath>
#include <iomanip>
#include <map>

#include "lib/model/agent.h"
#include "lib/model/graph.h"
#include "solvers/common/errors.h"
#include "solvers/linalg/certificates.h"
#include "solvers/nlp/solver.h"
#include "synthesis/network_r.h"
#include "synthesis/poly.h"
#include "synthesis/synthesis.h"
#include "tests/common/synth_request.h"

using namespace concord;
using namespace concord::synthesis;
namespace bdata = boost::unit_test::data;

namespace {

Eigen::MatrixXd M1(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }
using concord_test::Opt;
using concord_test::Rel;

}  // namespace

BOOST_AUTO_TEST_CASE(poly_constraints_have_exact_derivatives) {
  // (x0 + 2 x1)(x2 - 1) + 3 x0^2 - x1 and a cost x0 x1 + x2
  nlp::Problem pb;
  pb.AddVariables("x", 3, -10, 10, 0.5);
  const Poly a = Poly::Variable(0) + Poly::Variable(1, 2.0);
  const Poly b = Poly::Variable(2) - Poly::Constant(1.0);
  Poly g = Multiply(a, b) + Multiply(Poly::Variable(0, 3.0), Poly::Variable(0)) - Poly::Variable(1);
  pb.AddConstraint(MakePolyConstraint("g", {g, Multiply(Poly::Variable(1), Poly::Variable(2))},
                                      Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2)));
  pb.AddCost(MakePolyCost("f", Multiply(Poly::Variable(0), Poly::Variable(1)) + Poly::Variable(2)));
  const Eigen::VectorXd x = (Eigen::VectorXd(3) << 0.3, -1.2, 2.5).finished();
  const auto e = nlp::CheckDerivatives(pb, x);
  BOOST_TEST(e.hessian_checked);
  BOOST_TEST(e.Max() < 1e-7, e.worst);
  BOOST_TEST(std::abs(g.Value(x) - ((0.3 - 2.4) * 1.5 + 0.27 + 1.2)) < 1e-14);
}

// Scalar proof form: 2 a p − 2 b² p² < −q holds for p above the larger root, so the least p is
// p* = (a + sqrt(a² + 2 b² q)) / (2 b²) (with q + ε for the margin): min-trace's answer.
BOOST_DATA_TEST_CASE(scalar_proof_min_trace, bdata::make(std::vector<std::string>{"ipopt", "nlopt/slsqp", "nlopt/cobyla", "care"}), backend) {
  const double a = -1.0, b = 2.0, q = 3.0;
  SynthOptions o = Opt(backend, "proof", "min-trace", q);
  const AgentResult r = SynthesizeAgent(1, M1(a), M1(b), o);
  BOOST_TEST_INFO(r.message);
  BOOST_REQUIRE(r.status == Status::kOptimal);
  const double qe = q + o.epsilon;
  const double p = (a + std::sqrt(a * a + 2 * b * b * qe)) / (2 * b * b);
  BOOST_TEST(Rel(r.P(0, 0), p) < 1e-6, backend << ": " << r.P(0, 0) << " vs " << p);
  BOOST_TEST(r.certificate.passed);
  BOOST_TEST(r.K(0, 0) == -b * r.P(0, 0));
}

// Scalar proof form normalised (p <= 1): q < 2 b² p² − 2 a p is largest at p = 1 when
// 4 b² p − 2 a > 0 there: sup q = 2 b² − 2 a.
BOOST_DATA_TEST_CASE(scalar_proof_normalised_max_qmin, bdata::make(std::vector<std::string>{"ipopt", "care"}), backend) {
  const double a = -1.0, b = 1.0;
  SynthOptions o = Opt(backend, "proof", "max-qmin");
  o.normalise = true;
  const AgentResult r = SynthesizeAgent(1, M1(a), M1(b), o);
  BOOST_TEST_INFO(r.message);
  BOOST_REQUIRE(r.status == Status::kOptimal);
  BOOST_TEST(Rel(r.objective, 2 * b * b - 2 * a) < 1e-6, backend << ": " << r.objective);
}

BOOST_AUTO_TEST_CASE(proof_max_qmin_is_unbounded_without_normalising) {
  const Agent ag = DoubleIntegratorAgent(1, 0.5);
  const AgentResult r = SynthesizeAgent(1, ag.A, ag.B, Opt("ipopt", "proof", "max-qmin"));
  BOOST_TEST(r.status == Status::kUnbounded);
  BOOST_TEST(r.evidence.find("every q") != std::string::npos);
}

// Form (8) for the paper's robots: with Aᵀ v = 0, v = (1, 0, m, 0) or (0, 1, 0, m), vᵀ M v =
// −2 vᵀ B Bᵀ v = −2 (a² + b²) whatever P, and |v|² = (1 + m²)(a² + b²): sup λ_min(Q) = 2 / (1 + m²).
BOOST_AUTO_TEST_CASE(form8_null_space_bound_is_two_over_one_plus_m_squared) {
  for (double m : {0.2, 10.0, 2.0, 0.5}) {
    const Agent ag = DoubleIntegratorAgent(1, m);
    const auto bound = Form8NullSpaceBound(ag.A, ag.B);
    BOOST_REQUIRE(bound.has_value());
    BOOST_TEST(Rel(*bound, 2.0 / (1.0 + m * m)) < 1e-12, "m = " << m);
  }
  BOOST_TEST(!Form8NullSpaceBound(M1(-1.0), M1(1.0)).has_value());
}

BOOST_DATA_TEST_CASE(form8_max_qmin_reaches_the_bound, bdata::make(std::vector<std::string>{"ipopt"}), backend) {
  const double m = 0.5;
  const Agent ag = DoubleIntegratorAgent(1, m);
  const AgentResult r = SynthesizeAgent(1, ag.A, ag.B, Opt(backend, "form8", "max-qmin"));
  BOOST_TEST_INFO(r.message << " " << r.evidence);
  // the supremum 2 / (1 + m^2) is reached (README: max-qmin, the supremum of lambda_min(Q)): optimal
  BOOST_TEST((r.status == Status::kOptimal), ToString(r.status));
  BOOST_TEST(r.certificate.passed);
  BOOST_TEST(r.objective <= 2.0 / (1 + m * m) + 1e-9);
  BOOST_TEST(Rel(r.objective, 2.0 / (1 + m * m)) < 1e-4, backend << ": " << r.objective);
}

// The attained route of verify's supremum at scale: the witness P > 0 reaches the null-space
// bound to rounding, and max-qmin (Ipopt) finds the same value; another (A, B) gets no answer.
BOOST_AUTO_TEST_CASE(form8_attained_supremum_agrees_with_max_qmin) {
  for (double m : {0.2, 0.5, 1.0, 3.7, 10.0}) {
    const Agent ag = DoubleIntegratorAgent(1, m);
    const auto a = Form8AttainedSupremum(ag.A, ag.B);
    BOOST_REQUIRE(a.has_value());
    BOOST_TEST(Rel(a->supremum, 2.0 / (1 + m * m)) < 1e-12, "m = " << m);
    BOOST_TEST(Rel(a->admitted, a->supremum) < 1e-12, "m = " << m);
    BOOST_TEST(a->witness_pmin > 0);
    BOOST_TEST(Rel(AdmittedQmin(Form::kForm8, ag.A, ag.B, a->P), a->supremum) < 1e-12);
    const AgentResult r = SynthesizeAgent(1, ag.A, ag.B, Opt("ipopt", "form8", "max-qmin"));
    BOOST_REQUIRE(r.supremum.has_value());
    BOOST_TEST(Rel(*r.supremum, a->supremum) < 1e-7, "m = " << m << ": " << *r.supremum << " vs " << a->supremum);
  }
  Agent other = DoubleIntegratorAgent(1, 2.0);
  other.A(0, 0) = -0.1;  // not the damped double integrator
  BOOST_TEST(!Form8AttainedSupremum(other.A, other.B).has_value());
  BOOST_TEST(!Form8AttainedSupremum(M1(-1.0), M1(1.0)).has_value());
}

BOOST_AUTO_TEST_CASE(form8_infeasible_request_reports_the_supremum) {
  // Theorem 1 asks lambda_min(Q) > 2; form (8) never admits it for these robots.
  const Agent ag = DoubleIntegratorAgent(1, 0.2);
  const AgentResult r = SynthesizeAgent(1, ag.A, ag.B, Opt("ipopt", "form8", "feasible", 2.5));
  BOOST_TEST(r.status == Status::kInfeasible, r.status << ": " << r.message);
  BOOST_REQUIRE(r.supremum.has_value());
  BOOST_TEST(*r.supremum <= 2.0 / (1 + 0.04) + 1e-9);
  BOOST_TEST(r.evidence.find("null space") != std::string::npos);
}

BOOST_DATA_TEST_CASE(backends_agree_on_the_paper_robots_min_trace,
                     bdata::make(std::vector<std::string>{"ipopt", "nlopt/slsqp"}), backend) {
  for (double m : {0.2, 10.0, 2.0, 0.5}) {
    const Agent ag = DoubleIntegratorAgent(1, m);
    const AgentResult ref = SynthesizeAgent(1, ag.A, ag.B, Opt("care", "proof", "min-trace", 3.0));
    BOOST_REQUIRE(ref.status == Status::kOptimal);
    BOOST_TEST(ref.certificate.riccati_residual < 1e-10);
    const AgentResult r = SynthesizeAgent(1, ag.A, ag.B, Opt(backend, "proof", "min-trace", 3.0));
    BOOST_TEST_INFO(backend << " m = " << m << ": " << r.message);
    BOOST_TEST(r.status == Status::kOptimal);
    BOOST_TEST(Rel(r.objective, ref.objective) < 1e-6, backend << " m = " << m << ": " << r.objective << " vs " << ref.objective);
  }
}

BOOST_AUTO_TEST_CASE(certificate_rejects_a_perturbed_P) {
  const Agent ag = DoubleIntegratorAgent(1, 2.0);
  SynthOptions o = Opt("care", "proof", "feasible", 1.0);
  const AgentResult r = SynthesizeAgent(1, ag.A, ag.B, o);
  BOOST_REQUIRE(r.certificate.passed);
  Eigen::MatrixXd P = r.P;
  P(0, 0) -= 1.05 * r.certificate.p_eigenvalues(0) * 10;  // indefinite
  BOOST_TEST(!Certify(ag.A, ag.B, P, Eigen::MatrixXd::Identity(4, 4), o).passed);
  P = r.P;
  P(0, 2) += 1e-3;  // asymmetric
  BOOST_TEST(!Certify(ag.A, ag.B, P, Eigen::MatrixXd::Identity(4, 4), o).passed);
  // a P that is positive definite but violates the inequality: the Riccati solution for a much
  // smaller Q certifies for that Q, not for Q = 10 I.
  const AgentResult small = SynthesizeAgent(1, ag.A, ag.B, Opt("care", "proof", "feasible", 0.01));
  BOOST_TEST(!Certify(ag.A, ag.B, small.P, 10 * Eigen::MatrixXd::Identity(4, 4), o).passed);
}

BOOST_AUTO_TEST_CASE(every_objective_on_a_paper_robot) {
  const Agent ag = DoubleIntegratorAgent(3, 2.0);
  // The one status the README states for each (form, objective): feasible is a feasibility problem
  // (no optimum to claim); proof max-rate is unbounded (eta grows like sqrt(q) along the Riccati
  // solutions); proof min-cond's infimum 1 is not attained (feasible, with evidence); the rest optimal.
  const std::map<std::pair<std::string, std::string>, Status> expected = {
      {{"form8", "feasible"}, Status::kFeasible},  {{"form8", "max-rate"}, Status::kOptimal},
      {{"form8", "min-trace"}, Status::kOptimal},  {{"form8", "min-cond"}, Status::kOptimal},
      {{"proof", "feasible"}, Status::kFeasible},  {{"proof", "max-rate"}, Status::kUnbounded},
      {{"proof", "min-trace"}, Status::kOptimal},  {{"proof", "min-cond"}, Status::kFeasible}};
  for (const std::string form : {"form8", "proof"})
    for (const std::string obj : {"feasible", "max-rate", "min-trace", "min-cond"}) {
      const double q = form == "form8" ? 0.2 : 1.0;  // form8's supremum here is 0.4
      const AgentResult r = SynthesizeAgent(3, ag.A, ag.B, Opt("ipopt", form, obj, q));
      BOOST_TEST_INFO(form << " " << obj << ": " << r.status << " " << r.message << " " << r.evidence);
      BOOST_TEST((r.status == expected.at({form, obj})), ToString(r.status) << " vs " << ToString(expected.at({form, obj})));
      if (r.status != Status::kUnbounded) BOOST_TEST(r.certificate.passed);
    }
}

BOOST_AUTO_TEST_CASE(minimal_r_for_the_chain_and_fig14) {
  // The chain: L + G is lower bidiagonal with unit diagonal, eigenvalues all 1 -> r = 1; its
  // symmetric part is tridiagonal with 1 on the diagonal and -1/2 off it: lambda_min = 1 - cos(pi/6).
  const auto e = MinimalR(Fig3Topology(), "eigenvalues");
  BOOST_REQUIRE(e.r.has_value());
  BOOST_TEST(std::abs(*e.r - 1.0) < 1e-12);
  const auto s = MinimalR(Fig3Topology(), "symmetric_part");
  BOOST_REQUIRE(s.r.has_value());
  BOOST_TEST(std::abs(s.lambda - (1.0 - std::cos(M_PI / 6))) < 1e-12);
  // A graph whose symmetric part is indefinite: robot 2 hears 1 with weight 5, only 1 is pinned.
  Graph g(2);
  g.SetPinning(1, 1.0);
  g.SetEdge(2, 1, 5.0);
  const auto t = MinimalR(g, "symmetric_part");
  BOOST_TEST(!t.r.has_value());
  BOOST_TEST(MinimalR(g, "eigenvalues").r.has_value());
  BOOST_CHECK_THROW(MinimalR(g, "singular_values"), concord::InputError);
  // Products of degree above 2 are a bug of the formulation, not an input.
  const Poly quadratic = Multiply(Poly::Variable(0), Poly::Variable(1));
  BOOST_CHECK_THROW(Multiply(quadratic, Poly::Variable(2)), concord::InternalError);
}

// ---- Issue 3: backends agree on the certified objective, per form and objective, on the paper's
// five robots. The reference is the first backend that Supports() the case (care where it
// applies, else ipopt); every other backend must reach the same status and, when there is an
// objective to compare, the same certified value (1e-6 relative; 1e-4 for derivative-free).
namespace {

const std::vector<double> kPaperMasses = {0.2, 10.0, 2.0, 0.5, 0.5};
const std::vector<std::string> kCases = {"feasible", "max-qmin", "max-qmin/normalised", "max-rate", "min-trace",
                                         "min-cond"};

// A request each form can meet: form (8) admits λ_min(Q) < 2 / (1 + m²) only (null-space bound).
SynthOptions PaperCase(const std::string& backend, const std::string& form, const std::string& c, double m) {
  const std::string objective = c.substr(0, c.find('/'));
  SynthOptions o = Opt(backend, form, objective, form == "form8" ? 0.5 * 2.0 / (1.0 + m * m) : 1.0);
  o.normalise = c.find("/normalised") != std::string::npos;
  return o;
}

}  // namespace

BOOST_DATA_TEST_CASE(backends_agree_on_the_paper_robots,
                     bdata::make(std::vector<std::string>{"form8", "proof"}) * bdata::make(kCases), form, c) {
  for (std::size_t k = 0; k < kPaperMasses.size(); ++k) {
    const double m = kPaperMasses[k];
    const Agent ag = DoubleIntegratorAgent(static_cast<int>(k) + 1, m);
    std::vector<std::string> backends;
    for (const std::string b : {"care", "ipopt", "nlopt/slsqp", "nlopt/cobyla"})
      if (Supports(b, ParseForm(form), ParseObjective(c.substr(0, c.find('/'))))) backends.push_back(b);
    BOOST_REQUIRE(!backends.empty());
    const AgentResult ref = SynthesizeAgent(ag.id, ag.A, ag.B, PaperCase(backends.front(), form, c, m));
    for (const auto& b : backends) {
      const AgentResult r = b == backends.front() ? ref : SynthesizeAgent(ag.id, ag.A, ag.B, PaperCase(b, form, c, m));
      BOOST_TEST_INFO(form << " " << c << " m = " << m << " " << b << ": " << r.status << " objective "
                           << std::setprecision(10) << r.objective << " vs " << ref.objective << " (" << ref.backend
                           << "); " << r.message << " " << r.evidence);
      BOOST_TEST_MESSAGE(form << " " << c << " m=" << m << " " << b << ": " << r.status << " " << std::setprecision(10)
                              << r.objective << " ref " << ref.objective << " | " << r.message << " | " << r.evidence);
      BOOST_TEST(r.status == ref.status);
      BOOST_TEST(r.status != Status::kFailed);
      if (r.status == Status::kUnbounded) continue;
      BOOST_TEST(r.certificate.passed, r.certificate.reason);
      // Feasible answers (the feasibility objective, and optima that are not attained, e.g. proof
      // min-cond, whose infimum 1 is approached as P grows) are certified, not compared.
      if (r.status == Status::kFeasible) continue;
      const double tol = b == "nlopt/cobyla" ? 1e-4 : 1e-6;
      BOOST_TEST(Rel(r.objective, ref.objective) < tol);
    }
  }
}

// Issue 3: the care route solves the Riccati equation to a residual below 1e-10 and its K = −BᵀP
// (R = I/2) gives a Hurwitz A − 2 B Bᵀ P; the certificate carries the closed-loop spectral abscissa.
BOOST_AUTO_TEST_CASE(care_solutions_are_stabilising_on_the_paper_robots) {
  for (std::size_t k = 0; k < kPaperMasses.size(); ++k) {
    const Agent ag = DoubleIntegratorAgent(static_cast<int>(k) + 1, kPaperMasses[k]);
    for (const std::string obj : {"feasible", "min-trace"}) {
      const AgentResult r = SynthesizeAgent(ag.id, ag.A, ag.B, Opt("care", "proof", obj, 3.0));
      BOOST_TEST_INFO("m = " << kPaperMasses[k] << " " << obj);
      BOOST_REQUIRE(r.certificate.passed);
      BOOST_TEST(r.certificate.riccati_residual < 1e-10);
      BOOST_TEST(r.certificate.closed_loop_abscissa < 0.0);
      const Eigen::MatrixXd Acl = ag.A - 2.0 * ag.B * ag.B.transpose() * r.P;
      BOOST_TEST(Eigen::EigenSolver<Eigen::MatrixXd>(Acl).eigenvalues().real().maxCoeff() ==
                     r.certificate.closed_loop_abscissa, boost::test_tools::tolerance(1e-12));
    }
    // Every certified proof-form P is stabilising (Lyapunov: (A − 2BBᵀP)ᵀP + P(A − 2BBᵀP) < −Q − 2PBBᵀP).
    const AgentResult r = SynthesizeAgent(ag.id, ag.A, ag.B, Opt("ipopt", "proof", "min-trace", 1.0));
    BOOST_REQUIRE(r.certificate.passed);
    BOOST_TEST(r.certificate.closed_loop_abscissa < 0.0);
    BOOST_TEST(std::isnan(SynthesizeAgent(ag.id, ag.A, ag.B, Opt("ipopt", "form8", "feasible", 0.001))
                              .certificate.closed_loop_abscissa));
  }
}

// Refusals the CLI turns into exit 2 ("--backend nlopt --algorithm cobyla --form proof --objective
// min-cond", "--backend nlopt --form form8 --objective max-rate"): backends that do not reach the
// agreement bar are not offered.
BOOST_AUTO_TEST_CASE(supports_refuses_what_does_not_reach_the_bar) {
  using O = Objective;
  for (Form form : AllForms())
    for (Objective obj : AllObjectives())
      BOOST_TEST(Supports("nlopt/cobyla", form, obj) == !(form == Form::kProof && obj == O::kMinCond), form << " " << obj);
  for (O obj : {O::kMaxRate, O::kMinCond}) BOOST_TEST(!Supports("nlopt/slsqp", Form::kForm8, obj));
  for (O obj : {O::kMaxQmin, O::kMinCond}) BOOST_TEST(!Supports("nlopt/slsqp", Form::kProof, obj));
  for (O obj : {O::kFeasible, O::kMaxQmin, O::kMinTrace}) BOOST_TEST(Supports("nlopt/slsqp", Form::kForm8, obj));
  for (O obj : {O::kFeasible, O::kMaxRate, O::kMinTrace}) BOOST_TEST(Supports("nlopt/slsqp", Form::kProof, obj));
  const Agent ag = DoubleIntegratorAgent(1, 2.0);
  BOOST_CHECK_THROW(SynthesizeAgent(1, ag.A, ag.B, Opt("nlopt/cobyla", "proof", "min-cond")), InputError);
  BOOST_CHECK_THROW(SynthesizeAgent(1, ag.A, ag.B, Opt("nlopt/slsqp", "form8", "max-rate", 0.2)), InputError);
  BOOST_TEST(SynthBackends().Get("nlopt/cobyla").scope.find("min-cond") != std::string::npos);
  BOOST_TEST(SynthBackends().Get("nlopt/slsqp").scope.find("max-rate") != std::string::npos);
}

// The paper's robots, state (x, y, vx, vy): A = A1 ⊗ I2 with A1 = [[0, 1], [0, −1/m]], B Bᵀ =
// diag(0, 1/m²) ⊗ I2, so with Q = q I the problem is one 2x2 block per axis (proof at
// AxisDecoupling). Any coupling in Q, or Q's axes weighted differently, is not decoupled.
BOOST_AUTO_TEST_CASE(axis_decoupling_only_where_exact) {
  const double m = 2.0;
  const Agent ag = DoubleIntegratorAgent(1, m);
  const auto d = AxisDecoupling(ag.A, ag.B, Eigen::MatrixXd::Identity(4, 4));
  BOOST_REQUIRE(d.has_value());
  BOOST_TEST(d->copies == 2);
  BOOST_TEST(d->interleaved);
  const Eigen::Matrix2d A1 = (Eigen::Matrix2d() << 0, 1, 0, -1 / m).finished();
  BOOST_TEST((d->A1 - A1).norm() == 0.0);
  BOOST_TEST((d->B1 * d->B1.transpose() - Eigen::Vector2d(0, 1 / (m * m)).asDiagonal().toDenseMatrix()).norm() < 1e-15);
  const Eigen::Matrix2d P1 = (Eigen::Matrix2d() << 2, 0.5, 0.5, 1).finished();
  const Eigen::MatrixXd P = d->Expand(P1);
  BOOST_TEST(P(0, 0) == 2.0);
  BOOST_TEST(P(1, 1) == 2.0);
  BOOST_TEST(P(0, 2) == 0.5);
  BOOST_TEST(P(1, 3) == 0.5);
  BOOST_TEST(P(0, 1) == 0.0);
  BOOST_TEST(P(0, 3) == 0.0);
  // M(P1 ⊗ I) = M1(P1) ⊗ I for both forms.
  for (Form form : AllForms())
    BOOST_TEST((ConditionMatrix(form, ag.A, ag.B, P) - d->Expand(ConditionMatrix(form, d->A1, d->B1, P1))).norm() < 1e-14);
  // Per-axis Q = diag(1, 3) ⊗ I2 still decouples; a coupling or unequal axes do not.
  Eigen::MatrixXd Q = Eigen::Vector4d(1, 1, 3, 3).asDiagonal();
  BOOST_TEST(AxisDecoupling(ag.A, ag.B, Q).has_value());
  Q = Eigen::Vector4d(1, 2, 3, 3).asDiagonal();
  BOOST_TEST(!AxisDecoupling(ag.A, ag.B, Q).has_value());
  Q = Eigen::MatrixXd::Identity(4, 4);
  Q(0, 1) = Q(1, 0) = 0.1;
  BOOST_TEST(!AxisDecoupling(ag.A, ag.B, Q).has_value());
  // A robot whose axes differ (drag on x only) is not decoupled.
  Eigen::MatrixXd A = ag.A;
  A(3, 3) = 0.0;
  BOOST_TEST(!AxisDecoupling(A, ag.B, Eigen::MatrixXd::Identity(4, 4)).has_value());
}

// The reduction is exact: Ipopt on the 2x2 block and on the full 4x4 problem reach the same
// certified value (form (8), where the block is used), and a non-decoupled request is solved in full.
BOOST_AUTO_TEST_CASE(reduced_and_full_problems_agree) {
  for (double m : {0.2, 10.0, 2.0, 0.5})
    for (const std::string c : {"max-qmin", "max-qmin/normalised", "max-rate", "min-trace", "min-cond"}) {
      const Agent ag = DoubleIntegratorAgent(1, m);
      SynthOptions o = PaperCase("ipopt", "form8", c, m);
      const AgentResult reduced = SynthesizeAgent(1, ag.A, ag.B, o);
      o.decouple = false;
      const AgentResult full = SynthesizeAgent(1, ag.A, ag.B, o);
      BOOST_TEST_INFO(c << " m = " << m << ": " << reduced.objective << " vs " << full.objective << " " << full.message);
      BOOST_TEST(reduced.axis_copies == 2);
      BOOST_TEST(full.axis_copies == 1);
      BOOST_TEST(reduced.status == Status::kOptimal);
      BOOST_TEST(full.status == Status::kOptimal);
      BOOST_TEST(Rel(reduced.objective, full.objective) < 1e-6);
    }
  // A Q coupling the axes: solved in full, and certified for that Q.
  const Agent ag = DoubleIntegratorAgent(1, 2.0);
  SynthOptions o = Opt("ipopt", "form8", "min-trace", 0.1);
  Eigen::MatrixXd Q = 0.1 * Eigen::MatrixXd::Identity(4, 4);
  Q(0, 1) = Q(1, 0) = 0.05;
  o.Q = Q;
  const AgentResult r = SynthesizeAgent(1, ag.A, ag.B, o);
  BOOST_TEST(r.axis_copies == 1);
  BOOST_TEST(r.status == Status::kOptimal, r.message);
  BOOST_TEST(r.certificate.passed);
  BOOST_TEST(linalg::MaxEigSym(ConditionMatrix(Form::kForm8, ag.A, ag.B, r.P) + Q) < 0.0);
}

// Form (8) max-rate over floors from 10% to 90% of the supremum 2 / (1 + m²): Ipopt on the full
// problem and COBYLA on the block (from P = I) reach the same certified rate. The epigraph form
// max η, q >= η t failed on several of these (the paper's m = 0.2 at 50% among them).
BOOST_AUTO_TEST_CASE(form8_max_rate_over_floors) {
  for (double m : {0.2, 0.5, 10.0})
    for (double frac : {0.1, 0.5, 0.9}) {
      const Agent ag = DoubleIntegratorAgent(1, m);
      SynthOptions o = Opt("ipopt", "form8", "max-rate", frac * 2.0 / (1.0 + m * m));
      o.decouple = false;
      const AgentResult r = SynthesizeAgent(1, ag.A, ag.B, o);
      const AgentResult c = SynthesizeAgent(1, ag.A, ag.B, Opt("nlopt/cobyla", "form8", "max-rate", o.qmin));
      BOOST_TEST_INFO("m = " << m << " floor " << o.qmin << ": " << r.objective << " vs " << c.objective << " " << r.message);
      BOOST_TEST(r.status == Status::kOptimal);
      BOOST_TEST(c.status == Status::kOptimal);
      BOOST_TEST(r.certificate.qmin_admitted >= o.qmin * (1 - 1e-9));
      BOOST_TEST(Rel(c.objective, r.objective) < 1e-4);
    }
}

// COBYLA without the 2x2 reduction falls back to the eigenvalue formulation, which is not reliable:
// whatever it returns is at best `feasible`, never claimed optimal.
BOOST_AUTO_TEST_CASE(cobyla_in_full_never_claims_optimal) {
  const Agent ag = DoubleIntegratorAgent(1, 0.5);
  SynthOptions o = Opt("nlopt/cobyla", "form8", "min-trace", 0.4);
  o.decouple = false;
  const AgentResult r = SynthesizeAgent(1, ag.A, ag.B, o);
  BOOST_TEST(r.axis_copies == 1);
  BOOST_TEST(r.status != Status::kOptimal);
  if (r.status == Status::kFeasible) BOOST_TEST(r.certificate.passed);
  o.decouple = true;
  const AgentResult b = SynthesizeAgent(1, ag.A, ag.B, o);
  BOOST_TEST(b.axis_copies == 2);
  BOOST_TEST(b.status == Status::kOptimal, b.message);
}

// Form (8), scalar: 2 a p − 2 b² < −q. For a < 0 the largest q at p is 2 b² + 2 |a| p, so
// η = q / p = 2 b² / p + 2 |a| grows without bound as p → 0: the supremum of the rate is approached
// as P → 0 and never attained (the margin P ≥ ε I is what stops the solver). The paper's robots are
// different: A has a left null space (the positions), on which vᵀ M(P) v = 2 vᵀ A P v → 0 with P, so
// the floor λ_min(Q) ≥ qmin keeps P away from 0 and the rate stays bounded.
BOOST_AUTO_TEST_CASE(scalar_form8_max_rate_runs_to_p_zero) {
  const AgentResult r = SynthesizeAgent(1, M1(-1.0), M1(1.0), Opt("ipopt", "form8", "max-rate", 0.5));
  BOOST_TEST_INFO(r.status << " " << r.message << " " << r.evidence << " P = " << r.P);
  BOOST_TEST(r.status == Status::kUnbounded);
}

BOOST_AUTO_TEST_CASE(supports_names_each_nlopt_algorithm) {
  for (Form form : AllForms())
    for (Objective obj : AllObjectives()) {
      BOOST_TEST(!Supports("nlopt/mma", form, obj));
      BOOST_TEST(Supports(BackendName("nlopt", "slsqp"), form, obj) == Supports("nlopt/slsqp", form, obj));
      BOOST_TEST(Supports("ipopt", form, obj));
    }
  BOOST_TEST(!Supports("gurobi", Form::kProof, Objective::kFeasible));
  BOOST_TEST(!Supports("care", Form::kForm8, Objective::kFeasible));
}
