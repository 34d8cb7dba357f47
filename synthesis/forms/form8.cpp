#include "synthesis/forms/form8.h"

#include <cmath>

#include "solvers/linalg/certificates.h"
#include "synthesis/forms/proof.h"
#include "synthesis/symmetric.h"

namespace concord::synthesis {

Eigen::MatrixXd Form8Form::Matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                  const Eigen::MatrixXd& P) const {
  return A * P + P * A.transpose() - 2.0 * B * B.transpose();
}

PolyMatrix Form8Form::Matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const PolyMatrix& P) const {
  return Add(Add(MulConstLeft(A, P), MulConstRight(P, A.transpose())), FromConstant(2.0 * B * B.transpose()), -1.0);
}

Eigen::MatrixXd Form8Form::StartingP(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double q) const {
  const Eigen::MatrixXd X = ProofRiccati(A, B, std::max(q, 1e-3));
  if (X.size() == 0) return Eigen::MatrixXd::Identity(A.rows(), A.cols());
  return Sym(X.inverse());
}

std::optional<double> Form8Form::QminBound(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) const {
  return Form8NullSpaceBound(A, B);
}

std::optional<double> Form8NullSpaceBound(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A.transpose(), Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  const double tol = std::max(1.0, s.size() ? s(0) : 0.0) * 1e-12 * A.rows();
  int rank = 0;
  for (int k = 0; k < s.size(); ++k) rank += s(k) > tol;
  if (rank == A.rows()) return std::nullopt;
  const Eigen::MatrixXd V = svd.matrixV().rightCols(A.rows() - rank);  // Aᵀ V = 0
  const Eigen::MatrixXd BtV = B.transpose() * V;
  return 2.0 * linalg::MinEigSym(BtV.transpose() * BtV);
}

}  // namespace concord::synthesis

namespace concord::synthesis {

namespace {

// a when (A, B) is the damped double integrator over axes = B.cols() axes, bit for bit; else 0.
double DampedDoubleIntegrator(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::Index d = B.cols();
  if (d == 0 || A.rows() != 2 * d || A.cols() != 2 * d || B.rows() != 2 * d) return 0.0;
  const double a = B(d, 0);
  if (!(a > 0) || !std::isfinite(a)) return 0.0;
  Eigen::MatrixXd A0 = Eigen::MatrixXd::Zero(2 * d, 2 * d), B0 = Eigen::MatrixXd::Zero(2 * d, d);
  A0.topRightCorner(d, d).setIdentity();
  A0.bottomRightCorner(d, d).diagonal().setConstant(-a);
  B0.bottomRows(d).diagonal().setConstant(a);
  return A == A0 && B == B0 ? a : 0.0;
}

}  // namespace

std::optional<Form8Attained> Form8AttainedSupremum(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const double a = DampedDoubleIntegrator(A, B);
  if (a == 0.0) return std::nullopt;
  const auto bound = Form8NullSpaceBound(A, B);
  if (!bound) return std::nullopt;
  // Per axis Q(P) = 2 B Bᵀ − A P − P Aᵀ equals μ I + κ w wᵀ (μ = 2/(1 + m²), w ⊥ (1, m)) for
  // P = [p q; q s] with q = −(μ + κ m²/(1 + m²))/2, s = a q + κ m/(1 + m²), any κ; κ = 4/m²
  // makes s > 0, and p twice q²/s makes P > 0.
  const double m = 1.0 / a, d = 1.0 + m * m;
  const double q = -3.0 / d, s = a / d, p = 18.0 * m / d;
  const Eigen::Index n = B.cols();
  Eigen::MatrixXd P(2 * n, 2 * n);
  P << p * Eigen::MatrixXd::Identity(n, n), q * Eigen::MatrixXd::Identity(n, n), q * Eigen::MatrixXd::Identity(n, n),
      s * Eigen::MatrixXd::Identity(n, n);
  Form8Attained r;
  r.supremum = *bound;
  r.admitted = AdmittedQmin(Form::kForm8, A, B, P);
  r.witness_pmin = linalg::MinEigSym(P);
  r.P = std::move(P);
  if (!(r.witness_pmin > 0) || !(std::abs(r.admitted - r.supremum) <= 1e-9 * r.supremum)) return std::nullopt;
  return r;
}

}  // namespace concord::synthesis
