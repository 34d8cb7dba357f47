#include "lib/theorem1/norm_bracket.h"

#include <algorithm>
#include <cmath>

namespace concord {

namespace {

constexpr int kPowerSteps = 2;    // from the previous sample's vector, before any Lanczos
constexpr int kBoundSteps = 3;    // power steps of the Collatz–Wielandt vector
constexpr double kRounding = 1e-12;

}  // namespace

double NonnegativeNormBound(const SparseMatrix& T, const Eigen::VectorXd& start) {
  if (T.nonZeros() == 0) return 0.0;
  return NonnegativeNormBound([&](const Eigen::VectorXd& x, Eigen::VectorXd& y) { y = T.transpose() * (T * x); },
                              start.size() == T.cols() ? start : Eigen::VectorXd::Ones(T.cols()));
}

double NonnegativeNormBound(const GramProduct& gram, const Eigen::VectorXd& start) {
  const Eigen::Index n = start.size();
  if (n == 0) return 0.0;
  Eigen::VectorXd x = start.cwiseAbs(), y(n);
  const double top = x.maxCoeff();
  x.array() += top > 0 ? 1e-3 * top : 1.0;
  double bound = INFINITY;
  for (int k = 0; k < kBoundSteps; ++k) {
    gram(x, y);
    bound = std::min(bound, y.cwiseQuotient(x).maxCoeff());
    const double ymax = y.maxCoeff();
    if (!(ymax > 0)) return 0.0;
    x = y / ymax;
    x.array() += 1e-12;  // stays positive
  }
  return std::sqrt(bound) * (1.0 + kRounding);
}

NormDecision DecideNorm(int rows, int cols, const linalg::Product& m, const linalg::Product& mt,
                        const std::function<double(const Eigen::VectorXd&)>& upper,
                        const std::function<bool(double)>& decides, Eigen::VectorXd* warm, double loose_tolerance) {
  NormDecision d;
  auto decided = [&](double lo) { return decides(lo * (1.0 - kRounding)) == decides(d.upper); };
  const bool values = loose_tolerance <= linalg::kRitzTolerance;  // every value to the strict tolerance
  if (!values) {
    Eigen::VectorXd v = warm->size() == cols && warm->norm() > 0 ? *warm : Eigen::VectorXd::Ones(cols);
    Eigen::VectorXd mv(rows);
    // Power steps from the previous sample's vector: |M v| / |v| only grows towards |M| along them.
    for (int k = 0; k <= kPowerSteps && v.norm() > 0; ++k) {
      v /= v.norm();
      m(v.data(), mv.data());
      ++d.products;
      d.value = std::max(d.value, mv.norm());
      if (k == kPowerSteps) break;
      mt(mv.data(), v.data());
      ++d.products;
    }
    if (v.norm() > 0) *warm = v;
    d.upper = std::max(upper(*warm), d.value);
    d.stage = NormStage::kBracket;
    if (decided(d.value)) return d;
  }
  const NormStage stages[] = {NormStage::kLooseBracket, NormStage::kStrictBracket};
  const double tolerances[] = {loose_tolerance, linalg::kRitzTolerance};
  for (int s = values ? 1 : 0; s < 2; ++s) {
    const linalg::SpectralEstimate e = linalg::SpectralNormOf(rows, cols, m, mt, warm, tolerances[s]);
    d.products += 2 * e.products + 1;
    d.value = values ? e.value : std::max(d.value, e.lower);
    d.upper = std::max(upper(*warm), d.value);
    d.stage = stages[s];
    if (decided(d.value)) return d;
  }
  d.stage = NormStage::kEstimate;
  return d;
}

}  // namespace concord
