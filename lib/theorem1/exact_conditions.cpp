#include "lib/theorem1/exact_conditions.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace concord {

using verified::DecimalOf;
using verified::Definiteness;
using verified::Rational;
using verified::RationalMatrix;

namespace {

bool FromMass(const Agent& a) {
  return a.mass > 0 && a.A.rows() == 4 && a.B.cols() == 2 && a.A == DoubleIntegratorA(a.mass) &&
         a.B == DoubleIntegratorB(a.mass);
}

}  // namespace

RationalMatrix ExactA(const Agent& a) {
  if (!FromMass(a)) return RationalMatrix::Decimal(a.A);
  RationalMatrix A(4, 4);
  const Rational inv = 1 / DecimalOf(a.mass);
  A(0, 2) = 1;
  A(1, 3) = 1;
  A(2, 2) = -inv;
  A(3, 3) = -inv;
  return A;
}

RationalMatrix ExactB(const Agent& a) {
  if (!FromMass(a)) return RationalMatrix::Decimal(a.B);
  RationalMatrix B(4, 2);
  const Rational inv = 1 / DecimalOf(a.mass);
  B(2, 0) = inv;
  B(3, 1) = inv;
  return B;
}

RationalMatrix ExactConditionMatrix(Eq8Form form, const RationalMatrix& A, const RationalMatrix& B,
                                    const RationalMatrix& P) {
  const RationalMatrix BBt = B * B.Transpose();
  const RationalMatrix M = form == Eq8Form::kPrinted ? A * P + P * A.Transpose() - Rational(2) * BBt
                                                     : A.Transpose() * P + P * A - Rational(2) * (P * BBt * P);
  return M.SymmetricPart();
}

verified::Proof ProvePPositiveDefinite(const Eigen::MatrixXd& P) {
  return verified::Decide(RationalMatrix::Decimal(P).SymmetricPart(), Definiteness::kPositiveDefinite);
}

verified::Proof ProveConditionBelow(Eq8Form form, const RationalMatrix& A, const RationalMatrix& B,
                                    const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q, double q) {
  RationalMatrix S = ExactConditionMatrix(form, A, B, RationalMatrix::Decimal(P));
  if (Q.size()) {
    S = S + RationalMatrix::Decimal(Q).SymmetricPart();
  } else {
    const Rational qq = DecimalOf(q);
    for (int i = 0; i < S.rows(); ++i) S(i, i) += qq;
  }
  return verified::Decide(S, Definiteness::kNegativeDefinite);
}

namespace {

RationalMatrix ExactRSymH(const Graph& g, const Rational& r) {
  const int n = g.size();
  RationalMatrix S(n, n);
  for (int i = 1; i <= n; ++i) {
    S(i - 1, i - 1) += DecimalOf(g.g(i));
    for (const auto& [j, w] : g.InNeighbours(i)) {
      const Rational a = DecimalOf(w);
      S(i - 1, i - 1) += a;
      S(i - 1, j - 1) -= a / 2;
      S(j - 1, i - 1) -= a / 2;
    }
  }
  S = r * S;
  for (int i = 0; i < n; ++i) S(i, i) -= 1;
  return S;
}

// Outward rounding: the exact result of an operation on doubles lies within one ulp of the
// rounded one, so [pred(lo op), succ(hi op)] encloses it.
struct Interval {
  double lo = 0.0, hi = 0.0;
  static Interval Around(double x) {
    return {std::nextafter(x, -std::numeric_limits<double>::infinity()),
            std::nextafter(x, std::numeric_limits<double>::infinity())};
  }
};
double Down(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }
double Upward(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }
Interval Add(Interval a, Interval b) { return {Down(a.lo + b.lo), Upward(a.hi + b.hi)}; }
Interval Mul(Interval a, Interval b) {
  const double p[] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return {Down(*std::min_element(p, p + 4)), Upward(*std::max_element(p, p + 4))};
}

verified::IntervalMatrix EnclosedRSymH(const Graph& g, double r) {
  const int n = g.size();
  std::vector<Interval> diag(n);
  Eigen::MatrixXd lo = Eigen::MatrixXd::Zero(n, n), hi = Eigen::MatrixXd::Zero(n, n);
  const Interval ri = Interval::Around(r);
  for (int i = 1; i <= n; ++i) {
    diag[i - 1] = Add(diag[i - 1], Interval::Around(g.g(i)));
    for (const auto& [j, w] : g.InNeighbours(i)) {
      const Interval a = Interval::Around(w);
      diag[i - 1] = Add(diag[i - 1], a);
      // −r a / 2 on both sides of the diagonal (halving is exact)
      const Interval off = Mul(ri, {-a.hi / 2, -a.lo / 2});
      lo(i - 1, j - 1) = Down(lo(i - 1, j - 1) + off.lo);
      hi(i - 1, j - 1) = Upward(hi(i - 1, j - 1) + off.hi);
      lo(j - 1, i - 1) = Down(lo(j - 1, i - 1) + off.lo);
      hi(j - 1, i - 1) = Upward(hi(j - 1, i - 1) + off.hi);
    }
  }
  for (int i = 0; i < n; ++i) {
    const Interval d = Add(Mul(ri, diag[i]), {-1.0, -1.0});
    lo(i, i) = d.lo;
    hi(i, i) = d.hi;
  }
  return {lo, hi};
}

}  // namespace

verified::Proof ProveRLgSymmetricPart(const Graph& g, double r, double lambda_hint) {
  if (g.size() <= verified::kExactUpTo)
    return verified::ExactDefiniteness(ExactRSymH(g, DecimalOf(r)), Definiteness::kPositiveSemidefinite);
  if (g.size() > kRumpDenseUpTo) {
    verified::Proof p;
    p.why = fmt::format("not proven: {} followers, above the dense verified Cholesky's {}", g.size(), kRumpDenseUpTo);
    return p;
  }
  // The hint is λ_min of sym(L + G): r λ − 1 is the margin to aim for.
  return verified::DecideEnclosure(EnclosedRSymH(g, r), Definiteness::kPositiveSemidefinite, r * lambda_hint - 1);
}

}  // namespace concord
