// care: the proof form by its Riccati equation A^T P + P A − 2 P B B^T P + Q' = 0 with
// Q' = Q + ε I (the strict inequality with margin). min-trace: the stabilising solution is the
// least P of the inequality, so it is also the minimum-trace answer. max-qmin (normalised): the
// largest q with λ_max(X(q)) <= 1, by bisection (λ_max(X(q)) increases with q).
#include <cmath>

#include "solvers/linalg/riccati.h"
#include "synthesis/backends/backend.h"
#include "synthesis/certify.h"
#include "synthesis/objectives/objective.h"
#include "synthesis/symmetric.h"

namespace concord::synthesis {

namespace {

linalg::CareResult Riccati(const AgentRequest& q, const Eigen::MatrixXd& Q) {
  const int m = static_cast<int>(q.B.cols());
  return linalg::care(q.A, q.B, Sym(Q), 0.5 * Eigen::MatrixXd::Identity(m, m));
}

void SolveNormalisedMaxQmin(const AgentRequest& q, AgentResult& r) {
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(q.A.rows(), q.A.rows());
  double lo = 0.0, hi = 1.0;
  auto lmax_at = [&](double level) {
    const auto c = Riccati(q, level * I);
    return c.status == linalg::CareStatus::kOk ? c.x_max_eigenvalue : INFINITY;
  };
  while (lmax_at(hi) <= 1.0 && hi < q.options.bound) hi *= 2;
  for (int k = 0; k < 200 && hi - lo > 1e-13 * hi; ++k) (lmax_at(0.5 * (lo + hi)) <= 1.0 ? lo : hi) = 0.5 * (lo + hi);
  const auto c = Riccati(q, lo * I);
  r.P = c.x;
  r.iterations = 200;
  r.solver_status = ToString(c.status);
  r.certificate = Certify(q.A, q.B, r.P, lo * I, q.options);
  r.certificate.riccati_residual = c.residual_rel;
  r.Q = r.certificate.qmin_admitted * I;
}

// False when the equation has no stabilising solution (r says why).
bool SolveForQ(const AgentRequest& q, AgentResult& r) {
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(q.A.rows(), q.A.rows());
  const auto c = Riccati(q, q.Q + q.options.epsilon * I);
  r.solver_status = ToString(c.status);
  if (c.status != linalg::CareStatus::kOk) {
    r.status = Status::kFailed;
    r.message = c.message;
    return false;
  }
  r.P = c.x;
  r.certificate = Certify(q.A, q.B, r.P, q.Q, q.options);
  r.certificate.riccati_residual = c.residual_rel;
  r.Q = q.Q;
  return true;
}

AgentResult SolveByRiccati(const AgentRequest& q) {
  AgentResult r;
  if (q.options.objective == Objective::kMaxQmin) {
    SolveNormalisedMaxQmin(q, r);
  } else if (!SolveForQ(q, r)) {
    return r;
  }
  r.objective = q.objective.Value(r.certificate);
  r.status = !r.certificate.passed ? Status::kFailed : q.objective.ClaimsOptimum() ? Status::kOptimal : Status::kFeasible;
  if (!r.certificate.passed) r.message = "certificate: " + r.certificate.reason;
  r.supremum = q.objective.Supremum(r.objective);
  return r;
}

bool CareSupports(Form form, Objective objective) {
  return form == Form::kProof &&
         (objective == Objective::kFeasible || objective == Objective::kMinTrace || objective == Objective::kMaxQmin);
}

}  // namespace

SynthBackend CareBackend() {
  SynthBackend b;
  b.name = b.family = "care";
  b.summary = "the proof form by its Riccati equation (feasible, min-trace; max-qmin normalised by bisection)";
  b.kind = BackendKind::kRiccati;
  b.supports = CareSupports;
  b.scope = " (care: form proof; feasible, min-trace, max-qmin)";
  b.unavailable = [] { return std::string(); };
  b.solve = SolveByRiccati;
  return b;
}

}  // namespace concord::synthesis
