// The certificate of a P, recomputed from P alone, independently of the solver that produced it.
#pragma once

#include <Eigen/Dense>

#include "solvers/verified/definiteness.h"
#include "synthesis/options.h"

namespace concord::synthesis {

// Certifies P for the form and the required Q, with the objective's own conditions (a variable Q
// admitted at all, max-rate's floor, normalised max-qmin's λ_max(P) <= 1).
Certificate Certify(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& P,
                    const Eigen::MatrixXd& Q, const SynthOptions& options);

// The certificate's two definiteness claims proven (solvers/verified) beside the floating-point
// one: (P + Pᵀ)/2 ≻ 0 and sym(M(P)) + Q ≺ 0, with A and B exact (the model's: lib's ExactA/ExactB
// from the mass) and P, Q as the decimals written into synth.json and gains.yaml.
struct CertificateProof {
  verified::Proof p_positive_definite;
  verified::Proof condition;  // empty Q: not proven, why says so
};
CertificateProof ProveCertificate(Form form, const verified::RationalMatrix& A, const verified::RationalMatrix& B,
                                  const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q);

}  // namespace concord::synthesis
