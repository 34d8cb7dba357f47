#include "synthesis/forms/proof.h"

#include <cmath>

#include <fmt/format.h>

#include "solvers/linalg/certificates.h"
#include "solvers/linalg/riccati.h"

namespace concord::synthesis {

Eigen::MatrixXd ProofRiccati(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double q, double* residual) {
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols());
  const auto r = linalg::care(A, B, q * Eigen::MatrixXd::Identity(n, n), 0.5 * Eigen::MatrixXd::Identity(m, m));
  if (residual) *residual = r.residual_rel;
  if (r.status != linalg::CareStatus::kOk) return Eigen::MatrixXd();
  return r.x;
}

Eigen::MatrixXd ProofForm::Matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                  const Eigen::MatrixXd& P) const {
  return A.transpose() * P + P * A - 2.0 * P * B * B.transpose() * P;
}

PolyMatrix ProofForm::Matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const PolyMatrix& P) const {
  return Add(Add(MulConstLeft(A.transpose(), P), MulConstRight(P, A)),
             Multiply(P, MulConstLeft(2.0 * B * B.transpose(), P)), -1.0);
}

Eigen::MatrixXd ProofForm::StartingP(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double q) const {
  const Eigen::MatrixXd X = ProofRiccati(A, B, std::max(q, 1e-3));
  if (X.size() == 0) return Eigen::MatrixXd::Identity(A.rows(), A.cols());
  return X;
}

double ProofForm::ClosedLoopAbscissa(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                     const Eigen::MatrixXd& P) const {
  const Eigen::MatrixXd Acl = A - 2.0 * B * B.transpose() * P;
  return Eigen::EigenSolver<Eigen::MatrixXd>(Acl, false).eigenvalues().real().maxCoeff();
}

namespace {

// The supremum of λ_min(Q) is unbounded: the Riccati equation has a stabilising solution for
// every Q (for stabilisable (A, B)). Shown rather than left to a solver to diverge.
AnalyticAnswer UnboundedQmin(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  std::string shown;
  for (double q : {1e2, 1e4, 1e6}) {
    double res = 0;
    const Eigen::MatrixXd X = ProofRiccati(A, B, q, &res);
    if (X.size()) shown += fmt::format("{}q = {:g}: residual {:.1e}", shown.empty() ? "" : "; ", q, res);
  }
  AnalyticAnswer a;
  a.supremum = INFINITY;
  a.objective = INFINITY;
  a.evidence = "A^T P + P A - 2 P B B^T P + q I = 0 has a stabilising solution for every q > 0 (" + shown +
               "); pass --normalise for the problem with lambda_max(P) <= 1";
  return a;
}

// Along the Riccati family X(q) (solution for Q = q I), λ_min(Q) = q while λ_max(X(q)) grows like
// √q (the quadratic term 2 X B Bᵀ X balances q I), so η = q / λ_max(X(q)) grows like √q. Shown
// rather than left to a solver to run to the box.
AnalyticAnswer UnboundedRate(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double qmin) {
  std::string shown;
  for (double q : {std::max(qmin, 1.0), 1e2 * std::max(qmin, 1.0), 1e4 * std::max(qmin, 1.0)}) {
    const Eigen::MatrixXd X = ProofRiccati(A, B, q);
    if (!X.size()) continue;
    shown += fmt::format("{}q = {:g}: eta = {:.6g}", shown.empty() ? "" : "; ", q, q / linalg::MaxEigSym(X));
  }
  AnalyticAnswer a;
  a.objective = INFINITY;
  a.evidence = "eta = lambda_min(Q) / lambda_max(P) grows like sqrt(q) along the stabilising solutions of "
               "A^T P + P A - 2 P B B^T P + q I = 0 (" + shown + ")";
  return a;
}

}  // namespace

std::optional<AnalyticAnswer> ProofForm::Analytic(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                  const SynthOptions& o) const {
  if (o.objective == Objective::kMaxQmin && !o.normalise) return UnboundedQmin(A, B);
  if (o.objective == Objective::kMaxRate) return UnboundedRate(A, B, o.qmin);
  return std::nullopt;
}

}  // namespace concord::synthesis
