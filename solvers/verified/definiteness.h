// Proofs of definiteness. Small matrices exactly: LDLᵀ with symmetric pivoting over rationals.
// Large ones: an interval enclosure of the matrix into a floating-point Cholesky with Rump's
// shift (S. M. Rump, "Verification of positive definiteness", BIT 46, 2006), whose success proves
// every matrix of the enclosure positive definite. A verdict is "holds" only when proven.
#pragma once

#include <string>

#include <Eigen/Dense>

#include "solvers/verified/rational.h"

namespace concord::verified {

enum class Verdict { kHolds, kFails, kUndecided };
enum class Method { kExactLdlt, kRumpCholesky, kNone };
enum class Definiteness {
  kPositiveDefinite,      // ≻ 0
  kPositiveSemidefinite,  // ⪰ 0
  kNegativeDefinite,      // ≺ 0
};
const char* ToString(Verdict v);       // holds | fails | undecided
const char* ToString(Method m);        // exact-ldlt | rump-cholesky | none
const char* ToString(Definiteness d);  // "> 0" | ">= 0" | "< 0"

struct Proof {
  bool proven = false;  // the verdict is a proof (holds or fails), not an estimate
  Verdict verdict = Verdict::kUndecided;
  Method method = Method::kNone;
  // exact-ldlt: the smallest pivot of D, signed so that > 0 means the claim holds (0 for a
  // semidefinite matrix with a zero pivot); rump-cholesky: a proven lower bound on λ_min of the
  // (sign-adjusted) matrix where it holds, the shift that failed otherwise.
  double margin = 0.0;
  std::string why;  // how it was decided, or why not
};

// Decides the claim for a symmetric rational matrix exactly (InputError if it is not symmetric).
Proof ExactDefiniteness(const RationalMatrix& S, Definiteness claim);

// A symmetric matrix known only to lie entrywise in [lo, hi] (both symmetric, lo <= hi).
struct IntervalMatrix {
  Eigen::MatrixXd lo, hi;
  static IntervalMatrix Point(const Eigen::MatrixXd& m);  // lo = hi = m
  // Every entry widened to [pred(x), succ(x)]: the double and any value it was rounded from.
  // A zero stays [0, 0] (a structural zero; a caller whose values may underflow to 0 widens them).
  static IntervalMatrix AroundRounded(const Eigen::MatrixXd& m);
  IntervalMatrix Negated() const;
  int size() const { return static_cast<int>(lo.rows()); }
};

// Rump's test: a proof that every matrix of the enclosure is ≻ 0; or a proof that none is (a
// diagonal entry <= 0, or where Cholesky breaks down, a witness x with xᵀAx < 0 over the whole
// enclosure, checked in exact rationals: margin < 0 then bounds xᵀAx and none is even ⪰ 0);
// otherwise undecided. hint > 0: an estimate of λ_min; a shift near it is
// tried first so that the proven margin is informative, then the smallest admissible shift.
Proof RumpPositiveDefinite(const IntervalMatrix& A, double hint = 0.0);

// The shift c of Rump's test for a matrix of this size and diagonal: Cholesky of fl(mid − c I)
// succeeding proves λ_min(A) > 0 for every A with |A − mid| <= rad (entrywise).
double RumpShift(const Eigen::MatrixXd& mid, const Eigen::MatrixXd& rad);

// Size limit of the exact route (rows); larger matrices take an enclosure.
inline constexpr int kExactUpTo = 40;

// The claim for a symmetric rational matrix: exact up to exact_up_to rows, beyond it Rump's test
// on the enclosure of its rounded entries (a ⪰ 0 claim then holds only as ≻ 0).
Proof Decide(const RationalMatrix& S, Definiteness claim, int exact_up_to = kExactUpTo);
// The claim for a matrix given as an enclosure (any size: Rump's test).
Proof DecideEnclosure(const IntervalMatrix& A, Definiteness claim, double hint = 0.0);

}  // namespace concord::verified
