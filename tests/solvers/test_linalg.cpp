#define BOOST_TEST_MODULE linalg
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <complex>
#include <random>
#include <stdexcept>
#include <string>

#include "solvers/common/errors.h"
#include "solvers/linalg/certificates.h"
#include "solvers/linalg/lyapunov.h"
#include "solvers/linalg/riccati.h"

using namespace concord::linalg;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

MatrixXd RandomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng) {
  std::normal_distribution<double> nd(0.0, 1.0);
  MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = nd(rng);
  return m;
}

MatrixXd RandomOrthogonal(Eigen::Index n, std::mt19937& rng) {
  return Eigen::HouseholderQR<MatrixXd>(RandomMatrix(n, n, rng)).householderQ();
}

// Independent of the library (Eigen's own eigen-solver, not LAPACK dgees).
double MaxRealEig(const MatrixXd& a) { return Eigen::EigenSolver<MatrixXd>(a, false).eigenvalues().real().maxCoeff(); }

double RelDiff(const MatrixXd& x, const MatrixXd& y) { return (x - y).norm() / y.norm(); }

// The message of the E that f throws ("" and a failure when it throws none, or another type).
template <class E, class F>
std::string Message(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    BOOST_ERROR("another exception type: " << e.what());
    return "";
  }
  BOOST_ERROR("no exception");
  return "";
}

// The paper's robot: state [p_x, p_y, v_x, v_y], input [u_x, u_y].
MatrixXd RobotA(double m) {
  MatrixXd a = MatrixXd::Zero(4, 4);
  a(0, 2) = a(1, 3) = 1.0;
  a(2, 2) = a(3, 3) = -1.0 / m;
  return a;
}
MatrixXd RobotB(double m) {
  MatrixXd b = MatrixXd::Zero(4, 2);
  b(2, 0) = b(3, 1) = 1.0 / m;
  return b;
}

// Closed form of Aᵀ X + X A − X G X + q I = 0 for the robot, G = B R⁻¹ Bᵀ with R = I/2.
// The axes decouple; per axis a = [[0,1],[0,−α]], G = [[0,0],[0,g]] with α = 1/m, g = 2/m².
// With X = [[p1,p2],[p2,p3]] the entries give
//   (1,1): −g p2² + q = 0                      → p2 = √(q/g)      (p2 > 0 for stability)
//   (2,2): 2(p2 − α p3) − g p3² + q = 0        → p3 = (−α + √(α² + g(2p2 + q)))/g
//   (1,2): p1 − α p2 − g p2 p3 = 0             → p1 = α p2 + g p2 p3
// and the closed loop s² + (α + g p3)s + g p2 is Hurwitz.
MatrixXd RobotProofFormClosedForm(double m, double q) {
  const double alpha = 1.0 / m, g = 2.0 / (m * m);
  const double p2 = std::sqrt(q / g);
  const double p3 = (-alpha + std::sqrt(alpha * alpha + g * (2.0 * p2 + q))) / g;
  const double p1 = alpha * p2 + g * p2 * p3;
  MatrixXd x = MatrixXd::Zero(4, 4);
  for (int axis = 0; axis < 2; ++axis) {
    const int p = axis, v = axis + 2;
    x(p, p) = p1;
    x(p, v) = x(v, p) = p2;
    x(v, v) = p3;
  }
  return x;
}

MatrixXd Residual(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& r,
                  const MatrixXd& x) {
  return a.transpose() * x + x * a - x * b * r.inverse() * b.transpose() * x + q;
}

}  // namespace

// ================================================================================================
BOOST_AUTO_TEST_SUITE(riccati)

// Scalar: 2 a x − (b²/r) x² + q = 0 → x = r(a ± √(a² + b² q / r))/b²; the stabilising root makes
// a − (b²/r) x = −√(a² + b² q / r) < 0, i.e. the + sign.
BOOST_AUTO_TEST_CASE(scalar_closed_form) {
  const double cases[][4] = {{1, 1, 1, 1}, {-2, 0.5, 3, 0.7}, {3, 2, 0.1, 5}, {0, 1, 1, 1}, {-1e-3, 10, 1e3, 1e-2}};
  for (const auto& c : cases) {
    const double a = c[0], b = c[1], q = c[2], r = c[3];
    const double expect = r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b);
    const CareResult res = care(MatrixXd::Constant(1, 1, a), MatrixXd::Constant(1, 1, b),
                                MatrixXd::Constant(1, 1, q), MatrixXd::Constant(1, 1, r));
    BOOST_TEST_CONTEXT("a=" << a << " b=" << b << " q=" << q << " r=" << r) {
      BOOST_TEST_REQUIRE(ToString(res.status) == "ok");
      BOOST_TEST(res.x(0, 0) == expect, boost::test_tools::tolerance(1e-12));
      BOOST_TEST(res.closed_loop_max_real == -std::sqrt(a * a + b * b * q / r),
                 boost::test_tools::tolerance(1e-10));
      BOOST_TEST(res.gain(0, 0) == b * expect / r, boost::test_tools::tolerance(1e-12));
      BOOST_TEST(res.residual_rel < 1e-14);
    }
  }
  // b = 0, a < 0: the equation is linear, x = −q/(2a).
  const CareResult lin = care(MatrixXd::Constant(1, 1, -4.0), MatrixXd::Zero(1, 1),
                              MatrixXd::Constant(1, 1, 2.0), MatrixXd::Identity(1, 1));
  BOOST_TEST_REQUIRE(ToString(lin.status) == "ok");
  BOOST_TEST(lin.x(0, 0) == 0.25, boost::test_tools::tolerance(1e-13));
}

// Double integrator, Q = I, R = 1. With X = [[x1,x2],[x2,x3]]:
//   AᵀX = [[0,0],[x1,x2]], XA = [[0,x1],[0,x2]], XBBᵀX = [[x2², x2x3],[x2x3, x3²]], so
//   (1,1): 1 − x2² = 0 → x2 = 1;  (2,2): 2x2 − x3² + 1 = 0 → x3 = √3;  (1,2): x1 = x2 x3 = √3.
BOOST_AUTO_TEST_CASE(double_integrator) {
  MatrixXd a(2, 2), b(2, 1);
  a << 0, 1, 0, 0;
  b << 0, 1;
  const CareResult res = care(a, b, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1));
  BOOST_TEST_REQUIRE(ToString(res.status) == "ok");
  MatrixXd expect(2, 2);
  expect << std::sqrt(3.0), 1, 1, std::sqrt(3.0);
  BOOST_TEST(RelDiff(res.x, expect) < 1e-13);
  BOOST_TEST(res.residual_rel < 1e-14);
  BOOST_TEST(res.closed_loop_max_real < 0.0);
  // Closed loop s² + √3 s + 1: roots −√3/2 ± i/2.
  BOOST_TEST(res.closed_loop_max_real == -std::sqrt(3.0) / 2, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(res.x_min_eigenvalue == std::sqrt(3.0) - 1, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(res.x.isApprox(res.x.transpose(), 0.0));
}

BOOST_AUTO_TEST_CASE(unstable_uncontrollable_mode_has_no_stabilising_solution) {
  MatrixXd a(2, 2), b(2, 1);
  a << 1, 0, 0, -1;  // mode +1 is unstable and B does not reach it
  b << 0, 1;
  const CareResult res = care(a, b, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1));
  BOOST_TEST(ToString(res.status) == "no_stabilising_solution");
  BOOST_TEST(!res.message.empty());

  // The same system in rotated coordinates: the structure is no longer visible.
  std::mt19937 rng(7);
  const MatrixXd t = RandomOrthogonal(2, rng);
  const CareResult rot = care(t * a * t.transpose(), t * b, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1));
  BOOST_TEST(ToString(rot.status) == "no_stabilising_solution");
  BOOST_TEST(rot.u11_sigma_min <= CareOptions{}.u11_tol);  // caught by the U11 test...
  BOOST_TEST(rot.message.find("not a graph") != std::string::npos, rot.message);
  // ...and, with that test switched off, by the closed-loop Hurwitz test (the uncontrollable
  // eigenvalue +1 survives any feedback).
  CareOptions no_u11;
  no_u11.u11_tol = 0.0;
  const CareResult rot2 = care(t * a * t.transpose(), t * b, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1), no_u11);
  BOOST_TEST(ToString(rot2.status) == "no_stabilising_solution");
  BOOST_TEST(rot2.message.find("does not stabilise") != std::string::npos, rot2.message);
  BOOST_TEST(rot2.closed_loop_max_real > 0.5);  // ≈ +1, blurred by roundoff in an X of size 1/ε

  // A stable uncontrollable mode is harmless: solution exists.
  a(0, 0) = -1.0;
  a(1, 1) = 2.0;
  const CareResult ok = care(a, b, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1));
  BOOST_TEST_REQUIRE(ToString(ok.status) == "ok");
  BOOST_TEST(ok.x(0, 0) == 0.5, boost::test_tools::tolerance(1e-12));  // −2x + 1 = 0
  BOOST_TEST(ok.residual_rel < 1e-14);
}

BOOST_AUTO_TEST_CASE(imaginary_axis_modes_have_no_stabilising_solution) {
  // Undetectable integrator: a = 0, b = 1, q = 0 → x² = 0, closed loop a − x = 0 is not stable.
  const CareResult s = care(MatrixXd::Zero(1, 1), MatrixXd::Ones(1, 1), MatrixXd::Zero(1, 1),
                            MatrixXd::Identity(1, 1));
  BOOST_TEST(ToString(s.status) == "no_stabilising_solution");
  // Uncontrollable oscillator (B = 0): Hamiltonian eigenvalues ±i, each a 2×2 Jordan block.
  MatrixXd a(2, 2);
  a << 0, 1, -1, 0;
  const CareResult o = care(a, MatrixXd::Zero(2, 1), MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1));
  BOOST_TEST(ToString(o.status) == "no_stabilising_solution");
  BOOST_TEST(o.message.find("imaginary axis") != std::string::npos, o.message);  // the gap test fired
  BOOST_TEST(o.imag_axis_gap <= CareOptions{}.imag_axis_tol);
  // An uncontrollable, observable integrator inside a random controllable system, hidden by a
  // rotation: the Hamiltonian's Jordan block at 0 splits by roundoff into ±O(√ε), which must
  // still be recognised as on the axis rather than returned as a "stabilising" X of size 1/√ε.
  for (unsigned seed = 0; seed < 6; ++seed) {
    std::mt19937 rng(seed);
    const int n = 5;
    const MatrixXd t = RandomOrthogonal(n, rng);
    MatrixXd a5 = MatrixXd::Zero(n, n), b5 = MatrixXd::Zero(n, 2);
    a5.bottomRightCorner(n - 1, n - 1) = RandomMatrix(n - 1, n - 1, rng);
    b5.bottomRows(n - 1) = RandomMatrix(n - 1, 2, rng);
    const CareResult j = care(t * a5 * t.transpose(), t * b5, MatrixXd::Identity(n, n), MatrixXd::Identity(2, 2));
    BOOST_TEST(ToString(j.status) == "no_stabilising_solution", "seed " << seed << ": " << j.message);
    BOOST_TEST(j.message.find("imaginary axis") != std::string::npos, j.message);
    // The same system with the mode moved to −1 is fine.
    a5(0, 0) = -1.0;
    const CareResult k = care(t * a5 * t.transpose(), t * b5, MatrixXd::Identity(n, n), MatrixXd::Identity(2, 2));
    BOOST_TEST(ToString(k.status) == "ok", "seed " << seed << ": " << k.message);
    BOOST_TEST(k.residual_rel < 1e-12);
  }
}

BOOST_AUTO_TEST_CASE(random_stabilisable_systems) {
  std::mt19937 rng(20240601);
  for (const int n : {4, 8, 20}) {
    for (int trial = 0; trial < 3; ++trial) {
      const int m = 1 + trial;
      const MatrixXd a = RandomMatrix(n, n, rng);  // generically unstable
      const MatrixXd b = RandomMatrix(n, m, rng);
      const MatrixXd c = RandomMatrix(trial == 0 ? 1 : n, n, rng);  // trial 0: Q of rank 1
      const MatrixXd q = c.transpose() * c + (trial == 0 ? 0.0 : 0.1) * MatrixXd::Identity(n, n);
      const MatrixXd rm = RandomMatrix(m, m, rng);
      const MatrixXd r = rm * rm.transpose() + MatrixXd::Identity(m, m);
      const CareResult res = care(a, b, q, r);
      BOOST_TEST_CONTEXT("n=" << n << " m=" << m) {
        BOOST_TEST_REQUIRE(ToString(res.status) == "ok", res.message);
        BOOST_TEST(res.residual_rel < 1e-10);
        // The certificate is recomputed here independently of the library.
        const MatrixXd rr = Residual(a, b, q, r, res.x);
        const double denom = q.norm() + a.norm() * res.x.norm() +
                             res.x.squaredNorm() * (b * r.inverse() * b.transpose()).norm();
        BOOST_TEST(rr.norm() / denom < 1e-10);
        BOOST_TEST(MaxRealEig(a - b * r.inverse() * b.transpose() * res.x) < 0.0);
        BOOST_TEST(res.closed_loop_max_real < 0.0);
        BOOST_TEST(res.x_min_eigenvalue >= -1e-10 * res.x_max_eigenvalue);  // Q ⪰ 0 → X ⪰ 0
        BOOST_TEST((res.x - res.x.transpose()).norm() == 0.0);
        BOOST_TEST(RelDiff(res.gain, r.inverse() * b.transpose() * res.x) < 1e-10);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(balancing_and_refinement_options) {
  // A badly scaled problem: A = S A0 S⁻¹, B = S B0, Q = I with S = diag(1e4, 1, 1e-4, 1). Then
  // X = S⁻¹ X0 S⁻¹, where X0 solves the well-scaled problem (A0, B0, Q0 = S², R):
  //   AᵀX + XA − XBR⁻¹BᵀX + I = S⁻¹(A0ᵀX0 + X0A0 − X0B0R⁻¹B0ᵀX0 + S²)S⁻¹.
  std::mt19937 rng(99);
  const int n = 4;
  VectorXd s(n);
  s << 1e4, 1, 1e-4, 1;
  const MatrixXd a0 = RandomMatrix(n, n, rng), b0 = RandomMatrix(n, 2, rng);
  const MatrixXd a = s.asDiagonal() * a0 * s.cwiseInverse().asDiagonal();
  const MatrixXd b = s.asDiagonal() * b0;
  const MatrixXd q = MatrixXd::Identity(n, n);
  const MatrixXd r = MatrixXd::Identity(2, 2);
  const CareResult well = care(a0, b0, MatrixXd(s.array().square().matrix().asDiagonal()), r);
  BOOST_TEST_REQUIRE(ToString(well.status) == "ok", well.message);
  const MatrixXd xref = s.cwiseInverse().asDiagonal() * well.x * s.cwiseInverse().asDiagonal();

  const CareResult bal = care(a, b, q, r);
  BOOST_TEST_REQUIRE(ToString(bal.status) == "ok", bal.message);
  BOOST_TEST(bal.residual_rel < 1e-10);
  BOOST_TEST(bal.residual_rel_balanced < 1e-10);
  BOOST_TEST((bal.balancing.array() != 1.0).any());  // balancing actually did something
  BOOST_TEST(RelDiff(bal.x, xref) < 1e-10);

  CareOptions plain;
  plain.balance = false;
  plain.scale = false;
  plain.max_newton_steps = 0;
  // Unbalanced, ‖H‖_F ≈ 1e8 while the slowest closed-loop eigenvalue is ≈ −1.45: the default
  // imaginary-axis tolerance (relative to the factored ‖H‖) would misfire, which is one reason
  // balancing is the default.
  plain.imag_axis_tol = 1e-12;
  const CareResult raw = care(a, b, q, r, plain);
  BOOST_TEST_REQUIRE(ToString(raw.status) == "ok", raw.message);
  BOOST_TEST(raw.newton_steps == 0);
  BOOST_TEST(raw.residual_rel == raw.residual_rel_before_refinement);
  BOOST_TEST(raw.residual_rel == raw.residual_rel_balanced);  // D = I
  BOOST_TEST((raw.balancing.array() == 1.0).all());
  BOOST_TEST(RelDiff(raw.x, xref) < 1e-4);  // unbalanced loses digits here (≈ 3e-6 observed)

  // Forced refinement never makes the residual worse, reports both values, and (one Lyapunov
  // solve per step) recovers the digits the unbalanced Schur solution lost.
  plain.max_newton_steps = 2;
  plain.newton_threshold = 0.0;
  const CareResult ref = care(a, b, q, r, plain);
  BOOST_TEST_REQUIRE(ToString(ref.status) == "ok");
  BOOST_TEST(ref.newton_steps >= 1);
  BOOST_TEST(ref.newton_steps <= 2);
  BOOST_TEST(ref.residual_rel <= ref.residual_rel_before_refinement);
  BOOST_TEST(ref.residual_abs < raw.residual_abs);
  BOOST_TEST(RelDiff(ref.x, xref) < 1e-10);
}

BOOST_AUTO_TEST_CASE(robot_proof_form) {
  // Aᵀ P + P A − 2 P B Bᵀ P + q I = 0 is care(A, B, qI, R = I/2); K = R⁻¹BᵀP = 2BᵀP.
  for (const double m : {0.2, 10.0, 2.0, 0.5}) {
    for (const double qs : {1.0, 3.0, 100.0}) {
      const MatrixXd a = RobotA(m), b = RobotB(m);
      const MatrixXd q = qs * MatrixXd::Identity(4, 4);
      const MatrixXd r = 0.5 * MatrixXd::Identity(2, 2);
      const CareResult res = care(a, b, q, r);
      BOOST_TEST_CONTEXT("m=" << m << " q=" << qs) {
        BOOST_TEST_REQUIRE(ToString(res.status) == "ok", res.message);
        BOOST_TEST(res.residual_rel < 1e-10);
        const MatrixXd direct = a.transpose() * res.x + res.x * a -
                                2.0 * res.x * b * b.transpose() * res.x + q;
        BOOST_TEST(direct.norm() / q.norm() < 1e-10);
        BOOST_TEST(MaxRealEig(a - 2.0 * b * b.transpose() * res.x) < 0.0);
        BOOST_TEST(RelDiff(res.x, RobotProofFormClosedForm(m, qs)) < 1e-10);
        BOOST_TEST(RelDiff(res.gain, 2.0 * b.transpose() * res.x) < 1e-12);
        BOOST_TEST(res.x_min_eigenvalue > 0.0);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(bad_input_throws) {
  const MatrixXd a = MatrixXd::Identity(2, 2), b = MatrixXd::Ones(2, 1), q = MatrixXd::Identity(2, 2);
  const MatrixXd r = MatrixXd::Identity(1, 1);
  BOOST_TEST(Message<concord::InputError>([&] { care(a, b, q, -r); }) ==
             "care: R: must be symmetric positive definite");
  // Sizes: the matrix, its size and the expected one.
  BOOST_TEST(Message<concord::DimensionError>([&] { care(a, b, MatrixXd::Identity(3, 3), r); }) ==
             "care: Q is 3 x 3, expected 2 x 2");
  BOOST_TEST(Message<concord::DimensionError>([&] { care(a, MatrixXd::Ones(3, 1), q, r); }) ==
             "care: B is 3 x 1, expected 2 x 1");
  BOOST_TEST(Message<concord::DimensionError>([&] { care(MatrixXd::Ones(2, 3), b, q, r); }) ==
             "care: A is 2 x 3, expected a square matrix");
  BOOST_TEST(Message<concord::DimensionError>([&] { care(a, b, q, MatrixXd::Identity(2, 2)); }) ==
             "care: R is 2 x 2, expected 1 x 1");
  try {
    care(a, b, MatrixXd::Zero(2, 3), r);
    BOOST_FAIL("no DimensionError");
  } catch (const concord::DimensionError& e) {
    BOOST_TEST(e.matrix() == "Q");
    BOOST_TEST((e.rows() == 2 && e.cols() == 3 && e.expected_rows() == 2 && e.expected_cols() == 2));
    BOOST_TEST(concord::ExitCode(e) == 2);
  }
  MatrixXd nan = q;
  nan(0, 1) = std::nan("");
  BOOST_TEST(Message<concord::InputError>([&] { care(a, b, nan, r); }) ==
             "care: Q: expected finite entries, found nan at (0, 1)");
}

BOOST_AUTO_TEST_SUITE_END()

// ================================================================================================
BOOST_AUTO_TEST_SUITE(lyapunov)

BOOST_AUTO_TEST_CASE(scalar_and_2x2_closed_forms) {
  // a x + x a + q = 0 → x = −q / (2a).
  const LyapunovResult s = lyap(MatrixXd::Constant(1, 1, -2.0), MatrixXd::Constant(1, 1, 3.0));
  BOOST_TEST_REQUIRE(ToString(s.status) == "ok");
  BOOST_TEST(s.x(0, 0) == 0.75, boost::test_tools::tolerance(1e-14));

  // A = [[0,1],[−2,−3]], Q = I, X = [[x1,x2],[x2,x3]].
  // lyap (A X + X Aᵀ + I = 0): AX = [[x2, x3],[−2x1−3x2, −2x2−3x3]];
  //   (1,1): 2x2 = −1 → x2 = −1/2;  (2,2): −4x2 − 6x3 = −1 → x3 = 1/2;  (1,2): x3 − 2x1 − 3x2 = 0 → x1 = 1.
  // lyap_t (Aᵀ X + X A + I = 0): AᵀX = [[−2x2, −2x3],[x1−3x2, x2−3x3]];
  //   (1,1): −4x2 = −1 → x2 = 1/4;  (2,2): 2x2 − 6x3 = −1 → x3 = 1/4;  (1,2): x1 − 3x2 − 2x3 = 0 → x1 = 5/4.
  MatrixXd a(2, 2);
  a << 0, 1, -2, -3;
  MatrixXd expect(2, 2), expect_t(2, 2);
  expect << 1, -0.5, -0.5, 0.5;
  expect_t << 1.25, 0.25, 0.25, 0.25;
  const LyapunovResult l = lyap(a, MatrixXd::Identity(2, 2));
  const LyapunovResult lt = lyap_t(a, MatrixXd::Identity(2, 2));
  BOOST_TEST_REQUIRE(ToString(l.status) == "ok");
  BOOST_TEST_REQUIRE(ToString(lt.status) == "ok");
  BOOST_TEST(!l.transposed_form);
  BOOST_TEST(lt.transposed_form);
  BOOST_TEST(RelDiff(l.x, expect) < 1e-14);
  BOOST_TEST(RelDiff(lt.x, expect_t) < 1e-14);
  BOOST_TEST(l.residual_rel < 1e-15);
}

BOOST_AUTO_TEST_CASE(bad_input_is_typed) {
  const MatrixXd a = -MatrixXd::Identity(2, 2);
  BOOST_TEST(Message<concord::DimensionError>([&] { lyap(a, MatrixXd::Identity(3, 2)); }) ==
             "lyap: Q is 3 x 2, expected 2 x 2");
  BOOST_TEST(Message<concord::DimensionError>([&] { lyap_t(MatrixXd::Ones(1, 2), MatrixXd::Ones(1, 1)); }) ==
             "lyap_t: A is 1 x 2, expected a square matrix");
  MatrixXd inf = a;
  inf(1, 0) = -std::numeric_limits<double>::infinity();
  BOOST_TEST(Message<concord::InputError>([&] { lyap(inf, MatrixXd::Identity(2, 2)); }) ==
             "lyap: A: expected finite entries, found -inf at (1, 0)");
}

BOOST_AUTO_TEST_CASE(random_stable_cases) {
  std::mt19937 rng(4242);
  for (const int n : {3, 10, 30}) {
    MatrixXd a = RandomMatrix(n, n, rng);
    a -= (MaxRealEig(a) + 0.5) * MatrixXd::Identity(n, n);  // Hurwitz, abscissa −0.5
    const MatrixXd c = RandomMatrix(n, n, rng);
    const MatrixXd q = c * c.transpose();
    const LyapunovResult l = lyap(a, q);
    const LyapunovResult lt = lyap_t(a, q);
    BOOST_TEST_CONTEXT("n=" << n) {
      BOOST_TEST_REQUIRE(ToString(l.status) == "ok");
      BOOST_TEST_REQUIRE(ToString(lt.status) == "ok");
      const double rel = (a * l.x + l.x * a.transpose() + q).norm() / (2 * a.norm() * l.x.norm() + q.norm());
      const double rel_t = (a.transpose() * lt.x + lt.x * a + q).norm() / (2 * a.norm() * lt.x.norm() + q.norm());
      BOOST_TEST(rel < 1e-13);
      BOOST_TEST(rel_t < 1e-13);
      BOOST_TEST(l.residual_rel == rel, boost::test_tools::tolerance(1e-6));
      BOOST_TEST(Eigen::SelfAdjointEigenSolver<MatrixXd>(l.x).eigenvalues()(0) > 0.0);  // Hurwitz, Q ≻ 0
      BOOST_TEST(RelDiff(lt.x, lyap(a.transpose(), q).x) < 1e-10);
    }
  }
  // A non-symmetric right-hand side is a Sylvester problem; still solved, not symmetrised.
  MatrixXd a = RandomMatrix(5, 5, rng);
  a -= (MaxRealEig(a) + 1.0) * MatrixXd::Identity(5, 5);
  const MatrixXd q = RandomMatrix(5, 5, rng);
  const LyapunovResult ns = lyap(a, q);
  BOOST_TEST_REQUIRE(ToString(ns.status) == "ok");
  BOOST_TEST((a * ns.x + ns.x * a.transpose() + q).norm() < 1e-12 * q.norm());
}

BOOST_AUTO_TEST_CASE(singular_cases_detected) {
  MatrixXd a(2, 2);
  a << 1, 0, 0, -1;  // λ1 + λ2 = 0
  BOOST_TEST(ToString(lyap(a, MatrixXd::Identity(2, 2)).status) == "singular");
  a << 0, 1, -1, 0;  // ±i
  BOOST_TEST(ToString(lyap_t(a, MatrixXd::Identity(2, 2)).status) == "singular");
  BOOST_TEST(ToString(lyap(MatrixXd::Zero(3, 3), MatrixXd::Identity(3, 3)).status) == "singular");
  // Nearly singular: λ1 + λ2 = 1e-13, which dtrsyl would still solve without complaint
  // (X12 = −1e13); the separation test reports it, and can be switched off.
  a << 1, 0, 0, -1 + 1e-13;
  const MatrixXd ones = MatrixXd::Ones(2, 2);
  const LyapunovResult near = lyap(a, ones);
  BOOST_TEST(ToString(near.status) == "singular");
  BOOST_TEST(near.separation < 1e-12);
  LyapunovOptions lax;
  lax.singular_tol = 0.0;
  const LyapunovResult forced = lyap(a, ones, lax);
  BOOST_TEST_REQUIRE(ToString(forced.status) == "ok");
  BOOST_TEST(forced.x(0, 1) == -1e13, boost::test_tools::tolerance(1e-3));
  // Unstable but not singular (λ = 1, 2): solvable, X ≺ 0.
  a << 1, 5, 0, 2;
  const LyapunovResult u = lyap(a, MatrixXd::Identity(2, 2));
  BOOST_TEST_REQUIRE(ToString(u.status) == "ok");
  BOOST_TEST(u.residual_rel < 1e-14);
  BOOST_TEST(Eigen::SelfAdjointEigenSolver<MatrixXd>(u.x).eigenvalues()(1) < 0.0);
}

BOOST_AUTO_TEST_SUITE_END()

// ================================================================================================
BOOST_AUTO_TEST_SUITE(certificates)

BOOST_AUTO_TEST_CASE(symmetric_part_eigenvalues) {
  MatrixXd m(2, 2);
  m << 1, 2, 0, 1;  // symmetric part [[1,1],[1,1]]: eigenvalues 0, 2
  const VectorXd ev = SymmetricPartEigenvalues(m);
  BOOST_TEST_REQUIRE(ev.size() == 2);
  BOOST_TEST(ev(0) == 0.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(ev(1) == 2.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(MaxEigSym(m) == 2.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(std::abs(MinEigSym(m)) < 1e-15);
}

BOOST_AUTO_TEST_CASE(positive_definite_accepted) {
  MatrixXd p(2, 2);
  p << 2, 1, 1, 2;
  const DefinitenessCertificate c = PositiveDefiniteCertificate(p);
  BOOST_TEST(ToString(c.verdict) == "positive_definite");
  BOOST_TEST(c.lambda_min == 1.0, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(c.lambda_max == 3.0, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(c.cholesky_ok);
  BOOST_TEST(c.asymmetry_abs == 0.0);
}

BOOST_AUTO_TEST_CASE(indefinite_rejected) {
  MatrixXd p(2, 2);
  p << 1, 0, 0, -1;
  const DefinitenessCertificate c = PositiveDefiniteCertificate(p);
  BOOST_TEST(ToString(c.verdict) == "not_positive_definite");
  BOOST_TEST(c.lambda_min == -1.0, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(!c.cholesky_ok);
  // Semidefinite is not definite.
  p << 1, 1, 1, 1;
  BOOST_TEST(ToString(PositiveDefiniteCertificate(p).verdict) == "not_positive_definite");
}

BOOST_AUTO_TEST_CASE(asymmetric_rejected_and_reported) {
  MatrixXd p(2, 2);
  p << 2, 1, 0, 2;  // P − Pᵀ = [[0,1],[−1,0]], ‖·‖_F = √2, ‖P‖_F = 3
  const DefinitenessCertificate c = PositiveDefiniteCertificate(p);
  BOOST_TEST(ToString(c.verdict) == "not_symmetric");
  BOOST_TEST(c.asymmetry_abs == std::sqrt(2.0), boost::test_tools::tolerance(1e-14));
  BOOST_TEST(c.asymmetry_rel == std::sqrt(2.0) / 3.0, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(c.symmetric_part_positive_definite);  // [[2, .5],[.5, 2]]
  BOOST_TEST(c.lambda_min == 1.5, boost::test_tools::tolerance(1e-14));
  // A tiny asymmetry within tolerance is accepted.
  p(1, 0) = 1.0 - 1e-14;
  BOOST_TEST(ToString(PositiveDefiniteCertificate(p).verdict) == "positive_definite");
  BOOST_TEST(ToString(PositiveDefiniteCertificate(p, 1e-16).verdict) == "not_symmetric");
}

BOOST_AUTO_TEST_CASE(perturbed_to_indefinite_rejected) {
  std::mt19937 rng(3);
  const MatrixXd u = RandomOrthogonal(3, rng);
  VectorXd d(3);
  d << 1e-6, 1.0, 10.0;
  MatrixXd p = u * d.asDiagonal() * u.transpose();
  p = 0.5 * (p + p.transpose()).eval();
  const DefinitenessCertificate good = PositiveDefiniteCertificate(p);
  BOOST_TEST(ToString(good.verdict) == "positive_definite");
  BOOST_TEST(good.lambda_min == 1e-6, boost::test_tools::tolerance(1e-6));
  const MatrixXd bad = p - 2e-6 * MatrixXd::Identity(3, 3);
  const DefinitenessCertificate c = PositiveDefiniteCertificate(bad);
  BOOST_TEST(ToString(c.verdict) == "not_positive_definite");
  BOOST_TEST(c.lambda_min == -1e-6, boost::test_tools::tolerance(1e-6));
  // A margin larger than λ_min rejects the original too.
  DefinitenessOptions o;
  o.margin_abs = 1e-5;
  const DefinitenessCertificate strict = PositiveDefiniteCertificate(p, o);
  BOOST_TEST(ToString(strict.verdict) == "not_positive_definite");
  BOOST_TEST(!strict.cholesky_ok);
}

BOOST_AUTO_TEST_CASE(non_finite_rejected) {
  MatrixXd p = MatrixXd::Identity(2, 2);
  p(0, 0) = std::numeric_limits<double>::infinity();
  BOOST_TEST(ToString(PositiveDefiniteCertificate(p).verdict) == "non_finite");
}

BOOST_AUTO_TEST_CASE(norms_and_hurwitz) {
  std::mt19937 rng(11);
  VectorXd s(3);
  s << 3.0, 2.0, 1.0;
  const MatrixXd m = RandomOrthogonal(3, rng) * s.asDiagonal() * RandomOrthogonal(3, rng);
  BOOST_TEST(SpectralNorm(m) == 3.0, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(SpectralNorm(m.leftCols(2)) <= 3.0 + 1e-14);
  MatrixXd a(2, 2);
  a << -1, 100, 0, -2;
  BOOST_TEST(Hurwitz(a) == -1.0, boost::test_tools::tolerance(1e-13));
  a << 0, 1, -1, 0;
  BOOST_TEST(std::abs(Hurwitz(a)) < 1e-14);
  a << 0.5, 1, 0, -3;
  BOOST_TEST(Hurwitz(a) == 0.5, boost::test_tools::tolerance(1e-13));
}

BOOST_AUTO_TEST_CASE(controllability_rank) {
  MatrixXd a(2, 2), b(2, 1);
  a << 0, 1, 0, 0;
  b << 0, 1;
  const ControllabilityResult di = ControllabilityRank(a, b);
  BOOST_TEST(di.rank == 2);
  BOOST_TEST(di.full_rank);
  BOOST_TEST(di.uncontrollable_eigenvalues.size() == 0);

  for (const double m : {0.2, 10.0, 2.0, 0.5}) {
    const ControllabilityResult r = ControllabilityRank(RobotA(m), RobotB(m));
    BOOST_TEST(r.rank == 4, "m=" << m);
  }

  // Only one of two modes reachable; hidden by a rotation.
  std::mt19937 rng(5);
  const MatrixXd t = RandomOrthogonal(2, rng);
  a << -1, 0, 0, 2;
  const ControllabilityResult u = ControllabilityRank(t * a * t.transpose(), t * b);
  BOOST_TEST(u.rank == 1);
  BOOST_TEST(!u.full_rank);
  BOOST_TEST_REQUIRE(u.uncontrollable_eigenvalues.size() == 1);
  BOOST_TEST(u.uncontrollable_eigenvalues[0].real() == -1.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(ControllabilityRank(a, MatrixXd::Zero(2, 1)).rank == 0);
}

BOOST_AUTO_TEST_CASE(stabilisability_pbh) {
  std::mt19937 rng(8);
  const MatrixXd t = RandomOrthogonal(2, rng);
  MatrixXd a(2, 2), b(2, 1);
  b << 0, 1;
  // Uncontrollable but stable mode (−1): stabilisable.
  a << -1, 0, 0, 2;
  const StabilisabilityResult ok = IsStabilisable(t * a * t.transpose(), t * b);
  BOOST_TEST(ToString(ok.verdict) == "stabilisable");
  BOOST_TEST(!ok.failing_eigenvalue.has_value());
  BOOST_TEST(ok.tests.size() == 1u);  // only λ = 2 needs testing
  // Uncontrollable unstable mode (+1): not stabilisable, and λ = 1 is named.
  a << 1, 0, 0, -2;
  const StabilisabilityResult bad = IsStabilisable(t * a * t.transpose(), t * b);
  BOOST_TEST(ToString(bad.verdict) == "not_stabilisable");
  BOOST_TEST_REQUIRE(bad.failing_eigenvalue.has_value());
  BOOST_TEST(bad.failing_eigenvalue->real() == 1.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(bad.min_sigma_rel < 1e-12);
  // A marginal uncontrollable mode (λ = 0) is not stabilisable either.
  a << 0, 0, 0, -1;
  const StabilisabilityResult marg = IsStabilisable(a, b);
  BOOST_TEST(ToString(marg.verdict) == "not_stabilisable");
  BOOST_TEST_REQUIRE(marg.failing_eigenvalue.has_value());
  BOOST_TEST(std::abs(*marg.failing_eigenvalue) < 1e-14);
  // An uncontrollable unstable complex pair 0.5 ± 2i.
  MatrixXd a3 = MatrixXd::Zero(3, 3), b3 = MatrixXd::Zero(3, 1);
  a3 << 0.5, 2, 0, -2, 0.5, 0, 0, 0, -1;
  b3 << 0, 0, 1;
  const StabilisabilityResult pair = IsStabilisable(a3, b3);
  BOOST_TEST(ToString(pair.verdict) == "not_stabilisable");
  BOOST_TEST_REQUIRE(pair.failing_eigenvalue.has_value());
  BOOST_TEST(pair.failing_eigenvalue->real() == 0.5, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(std::abs(pair.failing_eigenvalue->imag()) == 2.0, boost::test_tools::tolerance(1e-12));
  // The robot (controllable) is stabilisable; its marginal modes are tested and pass.
  const StabilisabilityResult robot = IsStabilisable(RobotA(0.5), RobotB(0.5));
  BOOST_TEST(ToString(robot.verdict) == "stabilisable");
  BOOST_TEST(robot.tests.size() >= 2u);
}

BOOST_AUTO_TEST_SUITE_END()
