#include "solvers/linalg/lyapunov.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solvers/linalg/lapack_internal.h"

namespace concord::linalg {

std::string ToString(LyapunovStatus s) {
  switch (s) {
    case LyapunovStatus::kOk: return "ok";
    case LyapunovStatus::kSingular: return "singular";
    case LyapunovStatus::kFailed: return "failed";
  }
  return "unknown";
}

namespace {

// min_{i,j} |λ_i + λ_j| / ‖A‖_F (0 when A = 0): how far the Sylvester operator is from singular.
double Separation(const Eigen::VectorXcd& eigenvalues, double norm_a) {
  double sep = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i)
    for (Eigen::Index j = i; j < eigenvalues.size(); ++j)
      sep = std::min(sep, std::abs(eigenvalues[i] + eigenvalues[j]));
  return norm_a > 0.0 ? sep / norm_a : 0.0;
}

// A = U T Uᵀ: A X + X Aᵀ = −Q becomes T Y + Y Tᵀ = −Uᵀ Q U with Y = Uᵀ X U (transposed:
// Tᵀ Y + Y T). Sets r.x and r.sylvester_scale; returns dtrsyl's INFO.
int SolveInSchurBasis(const detail::RealSchurResult& schur, const Eigen::Ref<const Eigen::MatrixXd>& q,
                      bool transposed, LyapunovResult& r) {
  const Eigen::MatrixXd& u = schur.u;
  const Eigen::MatrixXd c = -(u.transpose() * q * u);
  const detail::SylvesterResult syl = transposed
                                          ? detail::TriangularSylvester('T', 'N', schur.t, schur.t, c)
                                          : detail::TriangularSylvester('N', 'T', schur.t, schur.t, c);
  r.sylvester_scale = syl.scale;
  if (syl.info < 0) return syl.info;
  r.x = u * syl.y * u.transpose();
  const double eps = std::numeric_limits<double>::epsilon();
  if (r.options.symmetrise && detail::RelativeAsymmetry(q) <= 100.0 * eps)
    r.x = (0.5 * (r.x + r.x.transpose())).eval();
  return syl.info;
}

// The certificate, recomputed from the returned X.
void Residual(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& q,
              double norm_a, LyapunovResult& r) {
  const Eigen::MatrixXd res = r.transposed_form ? Eigen::MatrixXd(a.transpose() * r.x + r.x * a + q)
                                                : Eigen::MatrixXd(a * r.x + r.x * a.transpose() + q);
  r.residual_abs = res.norm();
  const double denom = 2.0 * norm_a * r.x.norm() + q.norm();
  r.residual_rel = denom > 0.0 ? r.residual_abs / denom : r.residual_abs;
}

LyapunovResult Solve(const char* routine, const Eigen::Ref<const Eigen::MatrixXd>& a,
                     const Eigen::Ref<const Eigen::MatrixXd>& q, bool transposed,
                     const LyapunovOptions& options) {
  detail::RequireSquare(routine, "A", a);
  detail::RequireShape(routine, "Q", q, a.rows(), a.rows());
  detail::RequireFinite(routine, "A", a);
  detail::RequireFinite(routine, "Q", q);

  LyapunovResult r;
  r.options = options;
  r.transposed_form = transposed;
  if (a.rows() == 0) {
    r.status = LyapunovStatus::kOk;
    r.x.resize(0, 0);
    return r;
  }
  const detail::RealSchurResult schur = detail::RealSchur(a, detail::SchurOrder::kNone, true);
  if (schur.info != 0) {
    r.message = "dgees failed (INFO = " + std::to_string(schur.info) + ")";
    return r;
  }
  // λ(A) + λ(A) = 0 makes the Sylvester operator singular; check it before dtrsyl perturbs it.
  const double norm_a = a.norm();
  r.separation = Separation(schur.eigenvalues, norm_a);
  if (r.separation <= options.singular_tol) {
    r.status = LyapunovStatus::kSingular;
    r.message = "A has eigenvalues with λ_i + λ_j ≈ 0 (relative separation " +
                detail::Sci(r.separation) + ")";
    return r;
  }
  const int info = SolveInSchurBasis(schur, q, transposed, r);
  if (info < 0) {
    r.message = "dtrsyl rejected argument " + std::to_string(-info);
    return r;
  }
  Residual(a, q, norm_a, r);
  if (!r.x.allFinite()) {
    r.message = "solution is not finite";
    return r;
  }
  if (info == 1) {
    // dtrsyl had to perturb (near-)common eigenvalues: the solution is not unique to working accuracy.
    r.status = LyapunovStatus::kSingular;
    r.message = "dtrsyl reported nearly common eigenvalues of A and -A";
    return r;
  }
  r.status = LyapunovStatus::kOk;
  return r;
}

}  // namespace

LyapunovResult lyap(const Eigen::Ref<const Eigen::MatrixXd>& a,
                    const Eigen::Ref<const Eigen::MatrixXd>& q, const LyapunovOptions& options) {
  return Solve("lyap", a, q, false, options);
}

LyapunovResult lyap_t(const Eigen::Ref<const Eigen::MatrixXd>& a,
                      const Eigen::Ref<const Eigen::MatrixXd>& q, const LyapunovOptions& options) {
  return Solve("lyap_t", a, q, true, options);
}

}  // namespace concord::linalg
