// Continuous algebraic Riccati equation by the ordered real Schur form of the Hamiltonian (LAPACK
// dgees with an open-left-half-plane selection), certified after the fact. Generic numerics.
//
// Naming: `care` keeps python-control's lower-case verb (control.care) on purpose; every other
// function in solvers/linalg is UpperCamel.
//
//   care(A, B, Q, R):  Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0,   R = Rᵀ ≻ 0,  Q = Qᵀ,
// returning the stabilising solution X = Xᵀ (A − B R⁻¹ Bᵀ X Hurwitz) when it exists.
// The form Aᵀ P + P A − 2 P B Bᵀ P + Q = 0 is care(A, B, Q, R = I/2).
#pragma once

#include <Eigen/Core>

#include <string>

namespace concord::linalg {

enum class CareStatus {
  kOk,
  // The Hamiltonian has eigenvalues on (or, to imag_axis_tol, at) the imaginary axis, or its stable
  // invariant subspace is not the graph of a matrix (U11 singular), or the result does not
  // stabilise: (A, B) not stabilisable or (Q, A) has an undetectable mode on the imaginary axis.
  kNoStabilisingSolution,
  kFailed,  // LAPACK failure, non-finite result, or residual above accept_tol after refinement
};
std::string ToString(CareStatus s);

struct CareOptions {
  // Symplectic diagonal balancing: X̃ = D X D with D = diag(2^k) chosen to even out the row and
  // column norms of the Hamiltonian while keeping it Hamiltonian.
  bool balance = true;
  // Solve for Y = X/σ with σ = sqrt(‖Q‖/‖G‖), G = B R⁻¹ Bᵀ, so both blocks have equal norm.
  bool scale = true;
  // Kleinman–Newton steps (each one Lyapunov solve) while max(residual_rel,
  // residual_rel_balanced) exceeds newton_threshold; a step is kept only if it lowers that.
  int max_newton_steps = 2;
  double newton_threshold = 1e-13;
  double accept_tol = 1e-8;  // max(residual_rel, residual_rel_balanced) above this: kFailed
  // |Re λ| ≤ imag_axis_tol · ‖H‖_F counts as on the imaginary axis (Hamiltonian eigenvalues, and
  // closed-loop eigenvalues in the Hurwitz test). A Jordan block on the axis (e.g. an
  // uncontrollable but observable integrator) splits under roundoff into ±O(√ε)‖H‖, so the
  // default is about 2√ε, not a multiple of ε. Problems with a closed-loop decay rate below it
  // are reported as having no (numerically) stabilising solution.
  double imag_axis_tol = 3e-8;
  // σ_min(U11) ≤ u11_tol: the stable subspace is not a graph (U has orthonormal columns, so
  // σ_max(U11) ≤ 1 and this is relative). Kept near ε: a legitimately large X also makes
  // σ_min(U11) small (≈ 1/‖X‖). The closed-loop Hurwitz test backs this one up.
  double u11_tol = 1e-14;
};

struct CareResult {
  CareStatus status = CareStatus::kFailed;
  Eigen::MatrixXd x;     // stabilising solution (symmetrised), when status is kOk
  Eigen::MatrixXd gain;  // K = R⁻¹ Bᵀ X; u = −K x gives the closed loop A − B K
  // Certificate, recomputed in the original coordinates from the returned X:
  //   Res = Aᵀ X + X A − X G X + Q,  G = B R⁻¹ Bᵀ.
  double residual_abs = 0.0;  // ‖Res‖_F
  double residual_rel = 0.0;  // ‖Res‖_F / (‖Q‖_F + ‖A‖_F ‖X‖_F + ‖X‖_F² ‖G‖_F)
  // The same relative measure after the balancing similarity (X → D X D, Res → D Res D). In a
  // badly scaled problem the plain measure can be tiny while X has few correct digits; this one
  // is not fooled by the scaling D (identical to residual_rel when balance is off).
  double residual_rel_balanced = 0.0;
  double residual_rel_before_refinement = 0.0;           // straight from the Schur vectors
  double residual_rel_balanced_before_refinement = 0.0;
  int newton_steps = 0;                          // steps kept
  double asymmetry_before_symmetrising = 0.0;    // ‖X − Xᵀ‖_F / ‖X‖_F of U21 U11⁻¹ (accuracy hint)
  double closed_loop_max_real = 0.0;             // max Re λ(A − G X); < 0 certifies stabilising
  Eigen::VectorXcd closed_loop_eigenvalues;
  double x_min_eigenvalue = 0.0;                 // λ_min(X)
  double x_max_eigenvalue = 0.0;                 // λ_max(X)
  Eigen::VectorXcd hamiltonian_eigenvalues;      // 2n, stable ones first
  double imag_axis_gap = 0.0;   // min |Re λ(H)| / ‖H‖_F (scaled Hamiltonian)
  double u11_sigma_min = 0.0;   // σ_min(U11)
  double sigma = 1.0;           // the Q/G scaling used
  Eigen::VectorXd balancing;    // diagonal of D (all ones without balancing)
  double q_asymmetry = 0.0;     // ‖Q − Qᵀ‖_F / ‖Q‖_F of the input (its symmetric part is used)
  double r_asymmetry = 0.0;     // likewise for R
  CareOptions options;
  std::string message;
};

// Throws DimensionError on mismatched sizes, InputError on non-finite entries or R not positive
// definite.
// Q and R enter through their symmetric parts (input asymmetry is reported, not fatal).
CareResult care(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
                const Eigen::Ref<const Eigen::MatrixXd>& q, const Eigen::Ref<const Eigen::MatrixXd>& r,
                const CareOptions& options = {});

}  // namespace concord::linalg
