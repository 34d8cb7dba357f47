// The proof's form: Aᵀ P + P A − 2 P B Bᵀ P < −Q, what the proof of Theorem 1 uses with
// K = −BᵀP. Quadratic in P (convex in P⁻¹, not in P); its Riccati equation has a stabilising
// solution for every Q, which makes max-qmin (unnormalised) and max-rate unbounded.
#pragma once

#include "synthesis/forms/form.h"

namespace concord::synthesis {

class ProofForm final : public ConditionForm {
 public:
  Form id() const override { return Form::kProof; }
  Eigen::MatrixXd Matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& P) const override;
  PolyMatrix Matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const PolyMatrix& P) const override;
  // The Riccati solution for Q = q I (the identity when there is none).
  Eigen::MatrixXd StartingP(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double q) const override;
  bool ConvexInP() const override { return false; }
  // K = −BᵀP with R = I/2: max Re λ(A − 2 B Bᵀ P).
  double ClosedLoopAbscissa(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const Eigen::MatrixXd& P) const override;
  // max-qmin without normalising and max-rate: unbounded, shown along the Riccati family.
  std::optional<AnalyticAnswer> Analytic(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                         const SynthOptions& o) const override;
};

// The stabilising X of Aᵀ X + X A − 2 X B Bᵀ X + q I = 0 (R = I/2); empty when the solver fails.
Eigen::MatrixXd ProofRiccati(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double q,
                             double* residual = nullptr);

}  // namespace concord::synthesis
