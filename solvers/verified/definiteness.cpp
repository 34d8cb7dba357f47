#include "solvers/verified/definiteness.h"

#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "solvers/common/errors.h"

namespace concord::verified {

const char* ToString(Verdict v) {
  switch (v) {
    case Verdict::kHolds: return "holds";
    case Verdict::kFails: return "fails";
    case Verdict::kUndecided: return "undecided";
  }
  return "undecided";
}

const char* ToString(Method m) {
  switch (m) {
    case Method::kExactLdlt: return "exact-ldlt";
    case Method::kRumpCholesky: return "rump-cholesky";
    case Method::kNone: return "none";
  }
  return "none";
}

const char* ToString(Definiteness d) {
  switch (d) {
    case Definiteness::kPositiveDefinite: return "> 0";
    case Definiteness::kPositiveSemidefinite: return ">= 0";
    case Definiteness::kNegativeDefinite: return "< 0";
  }
  return "?";
}

namespace {

Proof Exact(Verdict v, double margin, std::string why) {
  Proof p;
  p.proven = true;
  p.verdict = v;
  p.method = Method::kExactLdlt;
  p.margin = margin;
  p.why = std::move(why);
  return p;
}

// The remaining index whose diagonal is largest (symmetric pivoting), and the smallest diagonal.
void Diagonals(const RationalMatrix& W, const std::vector<int>& left, int& largest, int& smallest) {
  largest = smallest = left.front();
  for (const int i : left) {
    if (W(i, i) > W(largest, largest)) largest = i;
    if (W(i, i) < W(smallest, smallest)) smallest = i;
  }
}

// A PSD matrix whose remaining Schur complement has a zero diagonal must be zero there: a
// nonzero off-diagonal b gives the principal minor -b^2 < 0.
Proof ZeroDiagonalRest(const RationalMatrix& W, const std::vector<int>& left, int rank, int n, double min_pivot) {
  for (const int i : left)
    for (const int j : left)
      if (i != j && !W(i, j).is_zero())
        return Exact(Verdict::kFails, 0.0,
                     fmt::format("exact LDL^T: after {} positive pivots the Schur complement has a zero diagonal "
                                 "and the off-diagonal entry ({}, {}) = {:.3g} != 0", rank, i + 1, j + 1, ToDouble(W(i, j))));
  return Exact(Verdict::kHolds, 0.0,
               fmt::format("exact LDL^T: {} positive pivots (the smallest {:.6g}) and {} zero pivots with a zero "
                           "Schur complement: positive semidefinite of rank {}", rank, min_pivot, n - rank, rank));
}

}  // namespace

Proof ExactDefiniteness(const RationalMatrix& S, Definiteness claim) {
  if (!S.IsSymmetric())
    throw InputError("ExactDefiniteness", "S", fmt::format("a symmetric matrix (given {} x {}, not symmetric)", S.rows(), S.cols()));
  const int n = S.rows();
  RationalMatrix W = claim == Definiteness::kNegativeDefinite ? Rational(-1) * S : S;
  const bool strict = claim != Definiteness::kPositiveSemidefinite;
  std::vector<int> left(n);
  for (int i = 0; i < n; ++i) left[i] = i;
  double min_pivot = std::numeric_limits<double>::infinity();
  for (int rank = 0; rank < n; ++rank) {
    int p = 0, low = 0;
    Diagonals(W, left, p, low);
    if (W(low, low) < 0 || (strict && W(low, low).is_zero()))
      return Exact(Verdict::kFails, ToDouble(W(low, low)),
                   fmt::format("exact LDL^T: after {} positive pivots the Schur complement's diagonal entry {} is "
                               "{:.6g}", rank, low + 1, ToDouble(W(low, low))));
    if (W(p, p).is_zero()) return ZeroDiagonalRest(W, left, rank, n, min_pivot);
    const Rational d = W(p, p);
    min_pivot = std::min(min_pivot, ToDouble(d));
    std::erase(left, p);
    for (const int i : left) {
      if (W(i, p).is_zero()) continue;
      const Rational f = W(i, p) / d;
      for (const int j : left)
        if (!W(p, j).is_zero()) W(i, j) -= f * W(p, j);
    }
  }
  if (n == 0) min_pivot = 0.0;
  return Exact(Verdict::kHolds, min_pivot,
               fmt::format("exact LDL^T: {} positive pivots, the smallest {:.6g}", n, min_pivot));
}

}  // namespace concord::verified

namespace concord::verified {

Proof DecideEnclosure(const IntervalMatrix& A, Definiteness claim, double hint) {
  if (claim == Definiteness::kNegativeDefinite) return RumpPositiveDefinite(A.Negated(), hint);
  Proof p = RumpPositiveDefinite(A, hint);
  if (claim == Definiteness::kPositiveSemidefinite && p.verdict == Verdict::kHolds)
    p.why += " (positive definite, hence semidefinite)";
  if (claim == Definiteness::kPositiveSemidefinite && p.verdict == Verdict::kFails && !(p.margin < 0)) {
    // A zero diagonal proves "not > 0" only: it is allowed in ⪰ 0 (a negative one or a witness
    // with xᵀAx < 0 is not).
    p.proven = false;
    p.verdict = Verdict::kUndecided;
    p.why += "; semidefiniteness is not decided by Rump's test";
  }
  return p;
}

Proof Decide(const RationalMatrix& S, Definiteness claim, int exact_up_to) {
  if (S.rows() <= exact_up_to) return ExactDefiniteness(S, claim);
  if (!S.IsSymmetric())
    throw InputError("Decide", "S", fmt::format("a symmetric matrix (given {} x {}, not symmetric)", S.rows(), S.cols()));
  // Each entry's double is within one ulp of it (or 0 for a tiny one: widened by hand below).
  IntervalMatrix e = IntervalMatrix::AroundRounded(S.ToDouble());
  for (int i = 0; i < S.rows(); ++i)
    for (int j = 0; j < S.cols(); ++j)
      if (!S(i, j).is_zero() && e.lo(i, j) == 0 && e.hi(i, j) == 0) {
        e.lo(i, j) = -std::numeric_limits<double>::min();
        e.hi(i, j) = std::numeric_limits<double>::min();
      }
  return DecideEnclosure(e, claim);
}

}  // namespace concord::verified
