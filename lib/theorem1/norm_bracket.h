// A spectral norm decided for what a check needs (docs/theorem1.md, "At scale"): a Lanczos or
// power estimate is a value from below, |M v| / |v| <= |M|, and a cheap certified upper bound
// (Collatz–Wielandt on a nonnegative majorant) closes the bracket. When the check's decision is
// the same at both ends, the bracket decides it (certified); otherwise the estimate is refined,
// first to a loose Ritz tolerance, then to the strict one, and the decision is the estimate's.
#pragma once

#include <functional>

#include <Eigen/Core>

#include "lib/model/graph_matrices.h"
#include "solvers/linalg/sparse_spectra.h"

namespace concord {

// How one norm was decided.
enum class NormStage {
  kBracket,        // by [power estimate, upper bound]: certified
  kLooseBracket,   // by [loose Lanczos estimate, upper bound]: certified
  kStrictBracket,  // by [strict Lanczos estimate, upper bound]: certified
  kEstimate,       // the strict Lanczos estimate's decision: not certified
};

struct NormDecision {
  double value = 0.0;  // the best estimate from below
  double upper = 0.0;  // the certified upper bound
  NormStage stage = NormStage::kEstimate;
  long products = 0;   // products with M and M^T
};

// upper(v): a certified upper bound of |M| (it may use the current right vector v as a start);
// decides(sigma): the check's decision were |M| = sigma. warm: the previous call's right vector
// (or empty); on return the vector found. loose_tolerance <= linalg::kRitzTolerance: every value
// by the strict Lanczos (the values, not only the decision; the bracket then says if it is
// certified).
NormDecision DecideNorm(int rows, int cols, const linalg::Product& m, const linalg::Product& mt,
                        const std::function<double(const Eigen::VectorXd&)>& upper,
                        const std::function<bool(double)>& decides, Eigen::VectorXd* warm, double loose_tolerance);

// A certified upper bound of |T| (spectral) for an entrywise nonnegative T, given gram(x, y):
// y = T^T T x. By Collatz–Wielandt rho(T^T T) <= max_i (T^T T x)_i / x_i for any x > 0; x starts
// from start (floored to be positive) and takes a few power steps. Rounding is covered by a
// relative 1e-12.
using GramProduct = std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& y)>;
double NonnegativeNormBound(const GramProduct& gram, const Eigen::VectorXd& start);
double NonnegativeNormBound(const SparseMatrix& T, const Eigen::VectorXd& start);

}  // namespace concord
