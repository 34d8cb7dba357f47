#include "synthesis/certify.h"

#include <cmath>

#include <fmt/format.h>

#include "lib/theorem1/exact_conditions.h"
#include "solvers/linalg/certificates.h"
#include "synthesis/forms/form.h"
#include "synthesis/objectives/objective.h"

namespace concord::synthesis {

bool Usable(const AgentResult& r) {
  return r.certificate.passed && (r.status == Status::kOptimal || r.status == Status::kFeasible);
}

Certificate Certify(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& P,
                    const Eigen::MatrixXd& Q, const SynthOptions& o) {
  Certificate c;
  if (!P.allFinite()) {
    c.reason = "P is not finite";
    return c;
  }
  const ConditionForm& form = FormOf(o.form);
  c.p_asymmetry = (P - P.transpose()).norm() / std::max(P.norm(), 1e-300);
  c.p_eigenvalues = linalg::SymmetricPartEigenvalues(P);
  const double lmin = c.p_eigenvalues(0), lmax = c.p_eigenvalues(c.p_eigenvalues.size() - 1);
  const Eigen::MatrixXd M = form.Matrix(A, B, P);
  c.condition_max_eig = linalg::MaxEigSym(M + Q);
  c.qmin_admitted = -linalg::MaxEigSym(M);
  c.rate = lmax > 0 ? c.qmin_admitted / lmax : 0.0;
  c.trace = P.trace();
  c.cond = lmin > 0 ? lmax / lmin : INFINITY;
  c.closed_loop_abscissa = form.ClosedLoopAbscissa(A, B, P);
  if (c.p_asymmetry > 1e-12) {
    c.reason = fmt::format("P is not symmetric (relative asymmetry {:.2e})", c.p_asymmetry);
  } else if (!(lmin > 0)) {
    c.reason = fmt::format("P is not positive definite (lambda_min {:.3e})", lmin);
  } else {
    c.reason = ObjectiveOf(o.objective).Unmet(c, o, lmax);
    c.passed = c.reason.empty();
  }
  return c;
}

CertificateProof ProveCertificate(Form form, const verified::RationalMatrix& A, const verified::RationalMatrix& B,
                                  const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q) {
  CertificateProof proof;
  if (P.size() == 0 || !P.allFinite()) {
    proof.p_positive_definite.why = proof.condition.why = "no finite P";
    return proof;
  }
  proof.p_positive_definite = ProvePPositiveDefinite(P);
  if (Q.size() == 0 || !Q.allFinite()) {
    proof.condition.why = "no finite Q";
    return proof;
  }
  proof.condition = ProveConditionBelow(form == Form::kForm8 ? Eq8Form::kPrinted : Eq8Form::kProof, A, B, P, Q);
  return proof;
}

}  // namespace concord::synthesis
