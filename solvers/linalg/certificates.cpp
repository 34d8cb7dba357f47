#include "solvers/linalg/certificates.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

#include "solvers/linalg/lapack_internal.h"

namespace concord::linalg {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::string ToString(DefinitenessVerdict v) {
  switch (v) {
    case DefinitenessVerdict::kPositiveDefinite: return "positive_definite";
    case DefinitenessVerdict::kNotSymmetric: return "not_symmetric";
    case DefinitenessVerdict::kNotPositiveDefinite: return "not_positive_definite";
    case DefinitenessVerdict::kNonFinite: return "non_finite";
  }
  return "unknown";
}

std::string ToString(StabilisabilityVerdict v) {
  switch (v) {
    case StabilisabilityVerdict::kStabilisable: return "stabilisable";
    case StabilisabilityVerdict::kNotStabilisable: return "not_stabilisable";
  }
  return "unknown";
}

VectorXd SymmetricPartEigenvalues(const Eigen::Ref<const MatrixXd>& m) {
  detail::RequireSquare("SymmetricPartEigenvalues", "M", m);
  detail::RequireFinite("SymmetricPartEigenvalues", "M", m);
  if (m.rows() == 0) return VectorXd(0);
  const MatrixXd s = 0.5 * (m + m.transpose());
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(s, Eigen::EigenvaluesOnly).eigenvalues();
}

double MaxEigSym(const Eigen::Ref<const MatrixXd>& m) {
  const VectorXd ev = SymmetricPartEigenvalues(m);
  return ev.size() ? ev(ev.size() - 1) : -std::numeric_limits<double>::infinity();
}

double MinEigSym(const Eigen::Ref<const MatrixXd>& m) {
  const VectorXd ev = SymmetricPartEigenvalues(m);
  return ev.size() ? ev(0) : std::numeric_limits<double>::infinity();
}

double SpectralNorm(const Eigen::Ref<const MatrixXd>& m) {
  detail::RequireFinite("SpectralNorm", "M", m);
  if (m.size() == 0) return 0.0;
  return Eigen::BDCSVD<MatrixXd>(m).singularValues()(0);
}

Eigen::VectorXcd Eigenvalues(const Eigen::Ref<const MatrixXd>& a) {
  detail::RequireSquare("Eigenvalues", "A", a);
  detail::RequireFinite("Eigenvalues", "A", a);
  return detail::Eigenvalues(a);
}

double Hurwitz(const Eigen::Ref<const MatrixXd>& a) {
  const Eigen::VectorXcd ev = Eigenvalues(a);
  return ev.size() ? ev.real().maxCoeff() : -std::numeric_limits<double>::infinity();
}

DefinitenessCertificate PositiveDefiniteCertificate(const Eigen::Ref<const MatrixXd>& p,
                                                    const DefinitenessOptions& options) {
  detail::RequireSquare("PositiveDefiniteCertificate", "P", p);
  DefinitenessCertificate c;
  c.options = options;
  if (!p.allFinite()) {
    c.verdict = DefinitenessVerdict::kNonFinite;
    c.message = "P has non-finite entries";
    return c;
  }
  const Eigen::Index n = p.rows();
  c.asymmetry_abs = (p - p.transpose()).norm();
  c.asymmetry_rel = detail::RelativeAsymmetry(p);
  if (n == 0) {
    c.verdict = DefinitenessVerdict::kNotPositiveDefinite;
    c.message = "P is empty";
    return c;
  }
  const MatrixXd s = 0.5 * (p + p.transpose());
  const VectorXd ev = Eigen::SelfAdjointEigenSolver<MatrixXd>(s, Eigen::EigenvaluesOnly).eigenvalues();
  c.lambda_min = ev(0);
  c.lambda_max = ev(n - 1);
  c.margin = options.margin_abs + options.margin_rel * ev.cwiseAbs().maxCoeff();
  // A second, independent witness: Cholesky of S − margin·I (no eigen-solver involved).
  const Eigen::LLT<MatrixXd> llt(s - c.margin * MatrixXd::Identity(n, n));
  c.cholesky_ok = llt.info() == Eigen::Success;
  c.symmetric_part_positive_definite = c.cholesky_ok && c.lambda_min > c.margin;

  if (c.asymmetry_rel > options.symmetry_tol) {
    c.verdict = DefinitenessVerdict::kNotSymmetric;
    c.message = "P is not symmetric: ‖P − Pᵀ‖_F / ‖P‖_F = " + detail::Sci(c.asymmetry_rel) +
                "; its symmetric part is " +
                (c.symmetric_part_positive_definite ? "positive definite" : "not positive definite") +
                " (λ_min = " + detail::Sci(c.lambda_min) + ")";
  } else if (!c.symmetric_part_positive_definite) {
    c.verdict = DefinitenessVerdict::kNotPositiveDefinite;
    c.message = "λ_min = " + detail::Sci(c.lambda_min) + " ≤ margin " + detail::Sci(c.margin) +
                (c.cholesky_ok ? "" : "; Cholesky of S − margin·I failed");
  } else {
    c.verdict = DefinitenessVerdict::kPositiveDefinite;
    c.message = "λ_min = " + detail::Sci(c.lambda_min);
  }
  return c;
}

DefinitenessCertificate PositiveDefiniteCertificate(const Eigen::Ref<const MatrixXd>& p, double tol) {
  DefinitenessOptions o;
  o.symmetry_tol = tol;
  o.margin_rel = tol;
  return PositiveDefiniteCertificate(p, o);
}

ControllabilityResult ControllabilityRank(const Eigen::Ref<const MatrixXd>& a,
                                          const Eigen::Ref<const MatrixXd>& b,
                                          const ControllabilityOptions& options) {
  constexpr const char* kRoutine = "ControllabilityRank";
  detail::RequireSquare(kRoutine, "A", a);
  detail::RequireShape(kRoutine, "B", b, a.rows(), b.cols());
  detail::RequireFinite(kRoutine, "A", a);
  detail::RequireFinite(kRoutine, "B", b);
  ControllabilityResult r;
  r.options = options;
  const Eigen::Index n = a.rows();
  r.n = static_cast<int>(n);
  const double scale = std::max(SpectralNorm(a), SpectralNorm(b));
  MatrixXd basis(n, 0);
  r.smallest_kept_rel = std::numeric_limits<double>::infinity();
  if (scale > 0.0 && n > 0) {
    const double threshold = options.tol * scale;
    MatrixXd w = b;
    while (basis.cols() < n && w.cols() > 0) {
      if (basis.cols() > 0) {  // twice is enough (Kahan–Parlett)
        w -= basis * (basis.transpose() * w);
        w -= basis * (basis.transpose() * w);
      }
      const Eigen::JacobiSVD<MatrixXd> svd(w, Eigen::ComputeThinU);
      const VectorXd& s = svd.singularValues();
      Eigen::Index k = 0;
      while (k < s.size() && s(k) > threshold && basis.cols() + k < n) ++k;
      if (k < s.size()) r.largest_dropped_rel = std::max(r.largest_dropped_rel, s(k) / scale);
      if (k == 0) break;
      r.smallest_kept_rel = std::min(r.smallest_kept_rel, s(k - 1) / scale);
      const MatrixXd fresh = svd.matrixU().leftCols(k);
      MatrixXd grown(n, basis.cols() + k);
      grown << basis, fresh;
      basis = std::move(grown);
      w = a * fresh;
    }
  }
  if (basis.cols() == 0) r.smallest_kept_rel = 0.0;
  r.rank = static_cast<int>(basis.cols());
  r.full_rank = r.rank == r.n;
  if (r.rank < r.n) {
    // Complete the basis; A is block upper triangular in [V, W], its (2,2) block holds the
    // uncontrollable modes.
    const MatrixXd qfull = Eigen::HouseholderQR<MatrixXd>(basis).householderQ();
    const MatrixXd comp = qfull.rightCols(n - r.rank);
    r.uncontrollable_eigenvalues = detail::Eigenvalues(comp.transpose() * a * comp);
  }
  r.basis = std::move(basis);
  return r;
}

StabilisabilityResult IsStabilisable(const Eigen::Ref<const MatrixXd>& a,
                                     const Eigen::Ref<const MatrixXd>& b,
                                     const StabilisabilityOptions& options) {
  constexpr const char* kRoutine = "IsStabilisable";
  detail::RequireSquare(kRoutine, "A", a);
  detail::RequireShape(kRoutine, "B", b, a.rows(), b.cols());
  detail::RequireFinite(kRoutine, "A", a);
  detail::RequireFinite(kRoutine, "B", b);
  StabilisabilityResult r;
  r.options = options;
  r.min_sigma_rel = std::numeric_limits<double>::infinity();
  const Eigen::Index n = a.rows(), m = b.cols();
  MatrixXd ab(n, n + m);
  ab << a, b;
  const double norm_ab = SpectralNorm(ab);
  const double cutoff = -options.unstable_tol * SpectralNorm(a);
  Eigen::VectorXcd ev = detail::Eigenvalues(a);
  std::vector<std::complex<double>> tested;
  for (Eigen::Index i = 0; i < ev.size(); ++i)
    if (ev[i].real() >= cutoff && ev[i].imag() >= 0.0) tested.push_back(ev[i]);
  std::sort(tested.begin(), tested.end(),
            [](const auto& x, const auto& y) { return x.real() > y.real(); });

  for (const auto& lambda : tested) {
    Eigen::MatrixXcd pbh(n, n + m);
    pbh << a.cast<std::complex<double>>() -
               lambda * Eigen::MatrixXcd::Identity(n, n),
        b.cast<std::complex<double>>();
    const VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXcd>(pbh).singularValues();
    PbhTest t;
    t.eigenvalue = lambda;
    t.sigma_min = s(n - 1);
    t.sigma_min_rel = norm_ab > 0.0 ? t.sigma_min / norm_ab : t.sigma_min;
    t.passed = t.sigma_min_rel > options.rank_tol;
    r.min_sigma_rel = std::min(r.min_sigma_rel, t.sigma_min_rel);
    if (!t.passed && !r.failing_eigenvalue) r.failing_eigenvalue = lambda;
    r.tests.push_back(t);
  }
  if (r.failing_eigenvalue) {
    r.verdict = StabilisabilityVerdict::kNotStabilisable;
    const auto& l = *r.failing_eigenvalue;
    r.message = "rank [A − λI, B] < n at λ = " + detail::Sci(l.real()) +
                (l.imag() != 0.0 ? " + " + detail::Sci(l.imag()) + "i" : std::string()) +
                " (an uncontrollable mode that is not asymptotically stable)";
  } else {
    r.verdict = StabilisabilityVerdict::kStabilisable;
    r.message = std::to_string(r.tests.size()) + " non-stable eigenvalue(s) tested, all controllable";
  }
  return r;
}

}  // namespace concord::linalg
