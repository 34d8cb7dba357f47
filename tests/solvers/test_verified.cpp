// solvers/verified: exact rationals, exact LDLᵀ against determinant minors, Rump's test.
#define BOOST_TEST_MODULE verified
#include <boost/test/unit_test.hpp>

#include <random>

#include <Eigen/Eigenvalues>

#include "solvers/common/errors.h"
#include "solvers/verified/definiteness.h"
#include "../common/exact_minors.h"

using namespace concord;
using namespace concord::verified;
using namespace concord_test;

namespace {

RationalMatrix M(const std::vector<std::vector<std::string>>& rows) { return RationalMatrix::FromStrings(rows); }

Verdict V(const RationalMatrix& m, Definiteness d) { return ExactDefiniteness(m, d).verdict; }

}  // namespace

BOOST_AUTO_TEST_CASE(decimals_are_exact) {
  BOOST_TEST(ParseDecimal("0.1") == Rational(1, 10));
  BOOST_TEST(ParseDecimal("-1.5e-3") == Rational(-3, 2000));
  BOOST_TEST(ParseDecimal("+2E2") == Rational(200));
  BOOST_TEST(ParseDecimal("0.0338") == Rational(338, 10000));
  BOOST_TEST(DecimalOf(0.1) == Rational(1, 10));
  BOOST_TEST(DecimalOf(0.0338) == Rational(338, 10000));
  BOOST_TEST(ExactOf(0.1) != Rational(1, 10));  // the double is not one tenth
  BOOST_TEST(ExactOf(0.5) == Rational(1, 2));
  for (const char* bad : {"", "-", "1.2.3", "1e", "0x10", "1,5", "e5"}) BOOST_CHECK_THROW(ParseDecimal(bad), InputError);
  BOOST_CHECK_THROW(ExactOf(INFINITY), InputError);
}

BOOST_AUTO_TEST_CASE(two_by_two_by_determinant_sign) {
  // det 1 > 0, trace > 0: ≻ 0.
  BOOST_TEST((V(M({{"2", "1"}, {"1", "1"}}), Definiteness::kPositiveDefinite) == Verdict::kHolds));
  // det −3 < 0: indefinite.
  const RationalMatrix indefinite = M({{"1", "2"}, {"2", "1"}});
  BOOST_TEST((V(indefinite, Definiteness::kPositiveDefinite) == Verdict::kFails));
  BOOST_TEST((V(indefinite, Definiteness::kPositiveSemidefinite) == Verdict::kFails));
  BOOST_TEST((V(indefinite, Definiteness::kNegativeDefinite) == Verdict::kFails));
  BOOST_TEST((V(M({{"-2", "1"}, {"1", "-1"}}), Definiteness::kNegativeDefinite) == Verdict::kHolds));
  const Proof p = ExactDefiniteness(M({{"2", "1"}, {"1", "1"}}), Definiteness::kPositiveDefinite);
  BOOST_TEST(p.proven);
  BOOST_TEST((p.method == Method::kExactLdlt));
  BOOST_TEST(std::string(ToString(p.method)) == "exact-ldlt");
  BOOST_TEST(p.margin > 0);
  BOOST_CHECK_THROW(ExactDefiniteness(M({{"1", "2"}, {"0", "1"}}), Definiteness::kPositiveDefinite), InputError);
}

BOOST_AUTO_TEST_CASE(singular_semidefinite) {
  for (const auto& m : {M({{"1", "1"}, {"1", "1"}}), M({{"0", "0"}, {"0", "1"}}),
                        M({{"1", "1", "1"}, {"1", "1", "1"}, {"1", "1", "1"}}), M({{"0", "0"}, {"0", "0"}})}) {
    BOOST_TEST((V(m, Definiteness::kPositiveSemidefinite) == Verdict::kHolds));
    BOOST_TEST((V(m, Definiteness::kPositiveDefinite) == Verdict::kFails));
  }
  // A zero diagonal with a nonzero off-diagonal: the minor −1 < 0.
  BOOST_TEST((V(M({{"0", "1"}, {"1", "0"}}), Definiteness::kPositiveSemidefinite) == Verdict::kFails));
  BOOST_TEST((V(M({{"1", "1", "0"}, {"1", "1", "1"}, {"0", "1", "1"}}), Definiteness::kPositiveSemidefinite) ==
              Verdict::kFails));
}

BOOST_AUTO_TEST_CASE(below_the_rounding_bound_is_never_holds) {
  // [[1, 1], [1, 1 − 1e-20]]: λ_min ≈ −5e-21. As doubles it reads [[1, 1], [1, 1]].
  const RationalMatrix neg = M({{"1", "1"}, {"1", "0.99999999999999999999"}});
  BOOST_TEST((V(neg, Definiteness::kPositiveSemidefinite) == Verdict::kFails));
  // Beyond the exact size, the same matrix's enclosure is undecided, not holds.
  const Proof r = Decide(neg, Definiteness::kPositiveDefinite, /*exact_up_to=*/1);
  BOOST_TEST((r.method == Method::kRumpCholesky));
  BOOST_TEST((r.verdict == Verdict::kUndecided));
  BOOST_TEST(!r.proven);
  // λ_min ≈ +5e-21 > 0: exact says holds (it is true); Rump cannot, so it says undecided.
  const RationalMatrix pos = M({{"1", "1"}, {"1", "1.00000000000000000001"}});
  BOOST_TEST((V(pos, Definiteness::kPositiveDefinite) == Verdict::kHolds));
  BOOST_TEST((Decide(pos, Definiteness::kPositiveDefinite, 1).verdict == Verdict::kUndecided));
  // A point matrix with λ_min = 1e-17 well below c ≈ 2 n u trace.
  Eigen::MatrixXd a(2, 2);
  a << 1, 0, 0, 1e-17;
  BOOST_TEST((RumpPositiveDefinite(IntervalMatrix::Point(a)).verdict == Verdict::kUndecided));
  a(1, 1) = 1e-3;
  BOOST_TEST((RumpPositiveDefinite(IntervalMatrix::Point(a)).verdict == Verdict::kHolds));
}

BOOST_AUTO_TEST_CASE(exact_ldlt_against_determinant_minors) {
  std::mt19937 rng(12);
  std::uniform_int_distribution<int> num(-4, 4), den(1, 3), size(1, 5), rank(0, 5);
  int counts[2][2] = {};
  for (int trial = 0; trial < 600; ++trial) {
    const int n = size(rng);
    RationalMatrix a(n, n);
    if (trial % 2 == 0) {  // random symmetric
      for (int i = 0; i < n; ++i)
        for (int j = i; j < n; ++j) a(i, j) = a(j, i) = Rational(num(rng), den(rng));
    } else {  // Gram matrices BᵀB of random rank (semidefinite, often singular), maybe shifted
      const int k = std::min(n, rank(rng));
      RationalMatrix b(k, n);
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < n; ++j) b(i, j) = Rational(num(rng), den(rng));
      a = b.Transpose() * b;
      if (trial % 6 == 1) a(0, 0) -= Rational(1, 7);
    }
    const bool pd = MinorsPd(a), psd = MinorsPsd(a);
    BOOST_TEST((V(a, Definiteness::kPositiveDefinite) == Verdict::kHolds) == pd, "trial " << trial);
    BOOST_TEST((V(a, Definiteness::kPositiveSemidefinite) == Verdict::kHolds) == psd, "trial " << trial);
    BOOST_TEST((V(a, Definiteness::kNegativeDefinite) == Verdict::kHolds) == MinorsPd(Rational(-1) * a),
               "trial " << trial);
    ++counts[pd][psd];
  }
  // Every class occurs: indefinite, singular semidefinite, definite.
  BOOST_TEST(counts[0][0] > 20);
  BOOST_TEST(counts[0][1] > 20);
  BOOST_TEST(counts[1][1] > 20);
}

BOOST_AUTO_TEST_CASE(rump_proves_well_conditioned_and_refuses_near_singular) {
  const int n = 100;
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  Eigen::MatrixXd B(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) B(i, j) = g(rng);
  const Eigen::MatrixXd A = B.transpose() * B / n + Eigen::MatrixXd::Identity(n, n);
  const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues()(0);
  const Proof p = RumpPositiveDefinite(IntervalMatrix::AroundRounded(A), lmin);
  BOOST_TEST(p.proven);
  BOOST_TEST((p.verdict == Verdict::kHolds));
  BOOST_TEST(std::string(ToString(p.method)) == "rump-cholesky");
  BOOST_TEST(p.margin > 0.4 * lmin);  // the hint's shift proves a margin of λ_min's order
  BOOST_TEST(p.margin <= lmin);
  BOOST_TEST((RumpPositiveDefinite(IntervalMatrix::AroundRounded(A)).verdict == Verdict::kHolds));

  // Rank one plus 1e-14 I: λ_min = 1e-14, below c ≈ (n + 1) u trace ≈ 1e-12.
  Eigen::VectorXd v = Eigen::VectorXd::Ones(n);
  const Eigen::MatrixXd near = v * v.transpose() + 1e-14 * Eigen::MatrixXd::Identity(n, n);
  const Proof q = RumpPositiveDefinite(IntervalMatrix::Point(near));
  BOOST_TEST((q.verdict == Verdict::kUndecided));
  BOOST_TEST(!q.proven);
  BOOST_TEST(q.margin > 1e-14);  // the rounding bound it could not clear
  // Indefinite: never holds; a nonpositive diagonal is a proven failure.
  Eigen::MatrixXd ind = A;
  ind(5, 5) = -1;
  const Proof f = RumpPositiveDefinite(IntervalMatrix::Point(ind));
  BOOST_TEST((f.verdict == Verdict::kFails));
  BOOST_TEST(f.proven);
  ind(5, 5) = 1e-3;
  ind(5, 6) = ind(6, 5) = 3;
  // A 2 x 2 block with determinant 1e-3 - 9 < 0: the broken Cholesky's witness x proves
  // x^T A x < 0 in exact rationals, so it is not even semidefinite.
  const Proof w = RumpPositiveDefinite(IntervalMatrix::Point(ind));
  BOOST_TEST((w.verdict == Verdict::kFails));
  BOOST_TEST(w.proven);
  BOOST_TEST(w.margin < 0);
  BOOST_TEST((DecideEnclosure(IntervalMatrix::Point(ind), Definiteness::kPositiveSemidefinite).verdict == Verdict::kFails));
  // A zero diagonal proves "not > 0" only: for >= 0 it stays undecided.
  Eigen::MatrixXd zero_diag = Eigen::MatrixXd::Identity(n, n);
  zero_diag(3, 3) = 0;
  BOOST_TEST((RumpPositiveDefinite(IntervalMatrix::Point(zero_diag)).verdict == Verdict::kFails));
  BOOST_TEST((DecideEnclosure(IntervalMatrix::Point(zero_diag), Definiteness::kPositiveSemidefinite).verdict ==
              Verdict::kUndecided));
  // A wide enclosure around a definite matrix is not proven: rad counts.
  IntervalMatrix wide = IntervalMatrix::Point(A);
  wide.lo.array() -= 0.5 * lmin / n * 4;
  wide.hi.array() += 0.5 * lmin / n * 4;
  BOOST_TEST((RumpPositiveDefinite(wide).verdict == Verdict::kUndecided));
}

BOOST_AUTO_TEST_CASE(decide_dispatches_by_size) {
  RationalMatrix a = RationalMatrix::Identity(3);
  BOOST_TEST((Decide(a, Definiteness::kPositiveDefinite).method == Method::kExactLdlt));
  BOOST_TEST((Decide(a, Definiteness::kPositiveDefinite, 2).method == Method::kRumpCholesky));
  BOOST_TEST((Decide(a, Definiteness::kPositiveDefinite, 2).verdict == Verdict::kHolds));
  BOOST_TEST((Decide(Rational(-1) * a, Definiteness::kNegativeDefinite, 2).verdict == Verdict::kHolds));
  BOOST_TEST((Decide(a, Definiteness::kPositiveSemidefinite, 2).verdict == Verdict::kHolds));
  BOOST_TEST((Decide(a, Definiteness::kNegativeDefinite, 2).verdict != Verdict::kHolds));
}
