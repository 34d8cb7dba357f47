// lib/theorem1/exact_conditions: the matrices of Theorem 1's static conditions in exact rationals
// from the decimal input, and their proofs at small and large sizes.
#define BOOST_TEST_MODULE exact_conditions
#include <boost/test/unit_test.hpp>

#include "lib/model/agent.h"
#include "lib/model/graph.h"
#include "lib/theorem1/exact_conditions.h"
#include "lib/theorem1/r_lg.h"

using namespace concord;
using verified::Method;
using verified::Rational;
using verified::Verdict;

BOOST_AUTO_TEST_CASE(a_and_b_from_the_mass) {
  const Agent a = DoubleIntegratorAgent(1, 0.3);
  BOOST_TEST(ExactA(a)(2, 2) == Rational(-10, 3));  // the double is -3.3333333333333335
  BOOST_TEST(ExactB(a)(3, 1) == Rational(10, 3));
  BOOST_TEST(ExactA(a)(0, 2) == Rational(1));
  Agent given = a;
  given.mass = 0;  // A and B given: their decimals
  BOOST_TEST(ExactA(given)(2, 2) == verified::ParseDecimal("-3.3333333333333335"));
}

BOOST_AUTO_TEST_CASE(the_decimal_is_the_matrix_not_its_binary_rounding) {
  // [[0.1, 0.3], [0.3, 0.9]] is singular as written (0.09 - 0.09 = 0); its doubles give a
  // positive determinant, so a proof from the rounded doubles would say > 0.
  Eigen::MatrixXd P(2, 2);
  P << 0.1, 0.3, 0.3, 0.9;
  const auto binary = verified::ExactDefiniteness(verified::RationalMatrix::Exact(P), verified::Definiteness::kPositiveDefinite);
  BOOST_TEST((binary.verdict == Verdict::kHolds));
  const auto p = ProvePPositiveDefinite(P);
  BOOST_TEST(p.proven);
  BOOST_TEST((p.verdict == Verdict::kFails));
  BOOST_TEST((verified::Decide(verified::RationalMatrix::Decimal(P), verified::Definiteness::kPositiveSemidefinite).verdict ==
              Verdict::kHolds));
}

BOOST_AUTO_TEST_CASE(condition_matrix_by_hand) {
  // Scalar agent x' = -x + u (A = -1, B = 1), P = 1: (8) printed: -1 - 1 - 2 = -4; the proof's
  // form: -1 - 1 - 2 = -4. Below -Q for q < 4, not for q = 4 (equality) or more.
  Agent a;
  a.A = Eigen::MatrixXd::Constant(1, 1, -1.0);
  a.B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  const Eigen::MatrixXd P = Eigen::MatrixXd::Constant(1, 1, 1.0);
  for (const Eq8Form f : {Eq8Form::kPrinted, Eq8Form::kProof}) {
    BOOST_TEST(ExactConditionMatrix(f, ExactA(a), ExactB(a), verified::RationalMatrix::Decimal(P))(0, 0) == Rational(-4));
    BOOST_TEST((ProveConditionBelow(f, ExactA(a), ExactB(a), P, {}, 3.9).verdict == Verdict::kHolds));
    BOOST_TEST((ProveConditionBelow(f, ExactA(a), ExactB(a), P, {}, 4.0).verdict == Verdict::kFails));
  }
  // P = 2: printed -2 - 2 - 2 = -6; proof -2 - 2 - 8 = -12.
  const Eigen::MatrixXd P2 = Eigen::MatrixXd::Constant(1, 1, 2.0);
  BOOST_TEST((ProveConditionBelow(Eq8Form::kPrinted, ExactA(a), ExactB(a), P2, {}, 6.0).verdict == Verdict::kFails));
  BOOST_TEST((ProveConditionBelow(Eq8Form::kProof, ExactA(a), ExactB(a), P2, {}, 11.99).verdict == Verdict::kHolds));
}

BOOST_AUTO_TEST_CASE(r_lg_exact_and_at_scale) {
  // Every robot pinned, no edges: sym(H) = I, so r = 1 is exactly on the boundary (>= 0 holds).
  for (const int n : {5, 60}) {
    Graph g(n);
    for (int i = 1; i <= n; ++i) g.SetPinning(i, 1.0);
    const auto at = ProveRLgSymmetricPart(g, 1.0, 1.0);
    if (n <= verified::kExactUpTo) {
      BOOST_TEST((at.method == Method::kExactLdlt));
      BOOST_TEST((at.verdict == Verdict::kHolds));  // singular, semidefinite
    } else {
      BOOST_TEST((at.method == Method::kRumpCholesky));
      BOOST_TEST((at.verdict == Verdict::kUndecided));  // on the boundary: never "holds" by rounding
    }
    BOOST_TEST((ProveRLgSymmetricPart(g, 1.5, 1.0).verdict == Verdict::kHolds));
  }
  // A chain of 200: λ_min of the symmetric part is small; twice the minimal r is proven, half is not.
  const Graph chain = ChainTopology(200);
  const double lambda = SymmetricPartReading(chain).lambda;
  const auto well = ProveRLgSymmetricPart(chain, 2 / lambda, lambda);
  BOOST_TEST(well.proven);
  BOOST_TEST((well.verdict == Verdict::kHolds));
  BOOST_TEST(well.margin > 0.1);  // r λ − 1 = 1, proven to a fraction of it
  BOOST_TEST((ProveRLgSymmetricPart(chain, 0.5 / lambda, lambda).verdict != Verdict::kHolds));
  // Exactly: the paper's chain of five at r = 5 fails (r λ_min = 0.67 < 1).
  const auto five = ProveRLgSymmetricPart(ChainTopology(5), 5.0);
  BOOST_TEST(five.proven);
  BOOST_TEST((five.verdict == Verdict::kFails));
}
