// Rump's verification of positive definiteness (BIT 46, 2006), written from the idea of the
// paper: if floating-point Cholesky of fl(mid − c I) runs to completion, the computed factor
// satisfies R̃ᵀR̃ = Ã + ΔA with ‖ΔA‖₂ <= γ_{n+1}/(1 − γ_{n+1}) · trace(Ã) (the classical backward
// error bound, any order of summation), so λ_min(Ã) >= −‖ΔA‖₂. With Ã = mid − c I + E (the
// rounded subtraction, |E_jj| <= u |mid_jj − c|) and |A − mid| <= rad, every A of the enclosure
// has λ_min(A) >= c − ‖ΔA‖₂ − ‖E‖₂ − ‖rad‖₂, which is > 0 when c exceeds those bounds.
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "solvers/verified/definiteness.h"

namespace concord::verified {

namespace {

constexpr double kU = std::numeric_limits<double>::epsilon() / 2;         // unit roundoff 2^-53
constexpr double kEta = std::numeric_limits<double>::denorm_min();       // underflow unit 2^-1074
// The bounds below are computed in rounding to nearest; each is a sum of at most n + 3 terms of
// one sign, whose relative error is below (n + 3) u < 1e-9 for n <= 1e6. Inflating by 1e-6 makes
// them upper bounds for every size this code accepts (kMaxSize).
constexpr double kSafety = 1.0 + 1e-6;
constexpr int kMaxSize = 1000000;

double Up(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }

struct Bounds {
  double fixed = 0.0;     // γ'·T + u·max|mid_jj| + ‖rad‖ + underflow: independent of the shift
  double per_shift = kU;  // the shift's own share of ‖E‖ (u·c)
};

Bounds ErrorBounds(const Eigen::MatrixXd& mid, const Eigen::MatrixXd& rad) {
  const int n = static_cast<int>(mid.rows());
  const double gamma = (n + 1) * kU / (1 - (n + 1) * kU);
  const double gamma_p = gamma / (1 - gamma);
  double trace = 0.0, max_diag = 0.0, rad_norm = 0.0;
  for (int j = 0; j < n; ++j) {
    trace += std::max(mid(j, j), 0.0);  // fl(mid_jj − c) <= mid_jj for c >= 0
    max_diag = std::max(max_diag, std::abs(mid(j, j)));
    // ‖rad‖₂ <= ‖rad‖_∞ for a symmetric nonnegative rad.
    rad_norm = std::max(rad_norm, rad.row(j).sum());
  }
  Bounds b;
  const double underflow = 4.0 * (n + 1) * (2.0 * n + trace) * kEta;
  b.fixed = kSafety * (gamma_p * trace + kU * max_diag + rad_norm + underflow);
  b.per_shift = kSafety * kU;
  return b;
}

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Cholesky of fl(mid − shift I) in floating point into L; -1 on success, else the failing column.
int ShiftedCholesky(const Eigen::MatrixXd& mid, double shift, RowMatrix& L) {
  const int n = static_cast<int>(mid.rows());
  L.setZero(n, n);
  for (int j = 0; j < n; ++j) {
    const double d = (mid(j, j) - shift) - L.row(j).head(j).squaredNorm();
    if (!(d > 0) || !std::isfinite(d)) return j;
    const double r = std::sqrt(d);
    L(j, j) = r;
    for (int i = j + 1; i < n; ++i) L(i, j) = (mid(i, j) - L.row(i).head(j).dot(L.row(j).head(j))) / r;
  }
  return -1;
}

// Where Cholesky broke at column k, x = [−A11⁻¹ a; 1] on the leading k + 1 rows makes xᵀ(mid − s I)x
// the failed pivot. The largest xᵀAx over the enclosure, in exact rationals: < 0 proves that no
// matrix of it is even semidefinite.
Rational WitnessBound(const IntervalMatrix& A, const RowMatrix& L, int k) {
  Eigen::VectorXd y = A.lo.col(k).head(k) / 2 + A.hi.col(k).head(k) / 2;
  const auto L11 = L.topLeftCorner(k, k).triangularView<Eigen::Lower>();
  L11.solveInPlace(y);
  L11.transpose().solveInPlace(y);
  std::vector<Rational> x(k + 1);
  for (int i = 0; i < k; ++i) x[i] = Rational(-y(i));
  x[k] = 1;
  Rational sum = 0;
  for (int i = 0; i <= k; ++i) {
    if (x[i].is_zero()) continue;
    for (int j = 0; j <= k; ++j) {
      // Exact zeros of the enclosure (the structure of a sparse network) contribute nothing.
      if (x[j].is_zero() || (A.lo(i, j) == 0 && A.hi(i, j) == 0)) continue;
      const Rational w = x[i] * x[j];
      sum += w * Rational(w > 0 ? A.hi(i, j) : A.lo(i, j));
    }
  }
  return sum;
}

Proof Rump(bool proven, Verdict v, double margin, std::string why) {
  Proof p;
  p.proven = proven;
  p.verdict = v;
  p.method = Method::kRumpCholesky;
  p.margin = margin;
  p.why = std::move(why);
  return p;
}

}  // namespace

double RumpShift(const Eigen::MatrixXd& mid, const Eigen::MatrixXd& rad) {
  const Bounds b = ErrorBounds(mid, rad);
  // c (1 − per_shift) > fixed; the next double up makes it strict.
  return Up(b.fixed / (1 - b.per_shift) * kSafety);
}

IntervalMatrix IntervalMatrix::Point(const Eigen::MatrixXd& m) { return {m, m}; }

IntervalMatrix IntervalMatrix::AroundRounded(const Eigen::MatrixXd& m) {
  IntervalMatrix e{m, m};
  e.lo = m.unaryExpr([](double x) { return x == 0 ? 0.0 : std::nextafter(x, -std::numeric_limits<double>::infinity()); });
  e.hi = m.unaryExpr([](double x) { return x == 0 ? 0.0 : Up(x); });
  return e;
}

IntervalMatrix IntervalMatrix::Negated() const { return {-hi, -lo}; }

Proof RumpPositiveDefinite(const IntervalMatrix& A, double hint) {
  const int n = A.size();
  if (A.lo.rows() != A.lo.cols() || A.hi.rows() != n || A.hi.cols() != n)
    throw DimensionError("RumpPositiveDefinite", "A", "hi", A.hi.rows(), A.hi.cols(), n, n);
  if (n > kMaxSize) return Rump(false, Verdict::kUndecided, 0.0, fmt::format("too large: {} rows", n));
  if (!A.lo.allFinite() || !A.hi.allFinite())
    return Rump(false, Verdict::kUndecided, 0.0, "the enclosure is not finite");
  for (int j = 0; j < n; ++j)
    if (A.hi(j, j) <= 0)
      return Rump(true, Verdict::kFails, A.hi(j, j),
                  fmt::format("diagonal entry {} is at most {:.6g} <= 0, so no matrix of the enclosure is positive "
                              "definite", j + 1, A.hi(j, j)));
  const Eigen::MatrixXd mid = (A.lo + A.hi) / 2;
  Eigen::MatrixXd rad(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) rad(i, j) = Up(std::max(Up(A.hi(i, j) - mid(i, j)), Up(mid(i, j) - A.lo(i, j))));
  const Bounds b = ErrorBounds(mid, rad);
  const double c = RumpShift(mid, rad);
  // A shift near the estimate proves a margin of that order; the smallest shift proves > 0 only.
  std::vector<double> shifts;
  if (hint / 2 > c) shifts.push_back(hint / 2);
  shifts.push_back(c);
  for (const double shift : shifts) {
    RowMatrix L;
    const int failed = ShiftedCholesky(mid, shift, L);
    if (failed >= 0 && shift != c) continue;
    if (failed >= 0) {
      const Rational bound = WitnessBound(A, L, failed);
      if (bound < 0)
        return Rump(true, Verdict::kFails, ToDouble(bound),
                    fmt::format("Cholesky of A - c I breaks down at column {}; its witness x gives x^T A x <= {:.6g} < 0 "
                                "for every A of the enclosure (exact rationals): not even semidefinite",
                                failed + 1, ToDouble(bound)));
      return Rump(false, Verdict::kUndecided, c,
                  fmt::format("Cholesky of A - c I (c = {:.3g}, the rounding bound for n = {}) breaks down at "
                              "column {}: lambda_min(A) is below the rounding bound or negative; not decided",
                              c, n, failed + 1));
    }
    // λ_min(A) >= shift − fixed − per_shift·shift, rounded down by a few ulps.
    const double margin = shift * (1 - b.per_shift - 4 * kU) - b.fixed * (1 + 4 * kU);
    return Rump(true, Verdict::kHolds, margin,
                fmt::format("Cholesky of A - s I succeeded with s = {:.6g} >= the rounding bound c = {:.3g} (n = {}): "
                            "lambda_min(A) >= {:.6g} for every A of the enclosure", shift, c, n, margin));
  }
  CONCORD_THROW_UNLESS(false, "Rump's test tried no shift");
  return {};
}

}  // namespace concord::verified
