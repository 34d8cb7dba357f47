// Condition (8) as printed: A P + P Aᵀ − 2 B Bᵀ < −Q. Linear in P, so every formulation of it is
// convex; its natural gain is −BᵀP⁻¹ (DESIGN.md), and λ_min(Q) is bounded for every P where A is
// singular (Form8NullSpaceBound).
#pragma once

#include <optional>

#include "synthesis/forms/form.h"

namespace concord::synthesis {

class Form8Form final : public ConditionForm {
 public:
  Form id() const override { return Form::kForm8; }
  Eigen::MatrixXd Matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& P) const override;
  PolyMatrix Matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const PolyMatrix& P) const override;
  // The inverse of the proof form's Riccati solution X: A X⁻¹ + X⁻¹ Aᵀ − 2 B Bᵀ = −X⁻¹ Q X⁻¹ < 0.
  Eigen::MatrixXd StartingP(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double q) const override;
  bool ConvexInP() const override { return true; }
  std::optional<double> QminBound(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) const override;
};

// A bound valid for every P: with Aᵀ v = 0, vᵀ M(P) v = −2 vᵀ B Bᵀ v whatever P, so
// λ_min(Q) <= 2 λ_min(Vᵀ B Bᵀ V) over an orthonormal basis V of the left null space of A.
// Empty when A is nonsingular (no such bound).
std::optional<double> Form8NullSpaceBound(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

// The supremum of λ_min(Q) over every P without a solver, where it is known to be attained: for
// the damped double integrator (per axis A = [0 1; 0 −a], B = [0; a], a = 1/m, the state ordered
// positions then velocities) a P > 0 reaches the null-space bound 2/(1 + m²) exactly
// (docs/theorem1.md, "(8)"). The witness is checked numerically: P > 0 and the λ_min(Q) it
// admits within 1e-9 (relative) of the bound, which no P exceeds, so the supremum is the bound.
// Empty when (A, B) has another shape or the check fails (then ask max-qmin).
struct Form8Attained {
  double supremum = 0.0;      // the null-space bound
  double admitted = 0.0;      // λ_min(Q) the witness admits
  double witness_pmin = 0.0;  // λ_min(P) of the witness
  Eigen::MatrixXd P;          // the witness
};
std::optional<Form8Attained> Form8AttainedSupremum(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

}  // namespace concord::synthesis
