// Continuous Lyapunov equations by Bartels–Stewart (LAPACK dgees + dtrsyl). Generic numerics.
//
// Naming: `lyap` and `lyap_t` keep python-control's lower-case verbs (control.lyap) on purpose, so
// that formulas carry over from that ecosystem unchanged; every other function here is UpperCamel.
//
// Conventions (python-control's):
//   lyap(A, Q):    A X + X Aᵀ + Q = 0   (controllability-Gramian form)
//   lyap_t(A, Q):  Aᵀ X + X A + Q = 0   (observability / V = xᵀXx form)
// Unique solution iff λ_i(A) + λ_j(A) ≠ 0 for all i, j; for Hurwitz A and Q ⪰ 0, X ⪰ 0.
#pragma once

#include <Eigen/Core>

#include <string>

namespace concord::linalg {

enum class LyapunovStatus {
  kOk,
  kSingular,  // λ_i + λ_j = 0 for some pair (to singular_tol): no unique solution
  kFailed,    // LAPACK failure or non-finite solution
};
std::string ToString(LyapunovStatus s);

struct LyapunovOptions {
  // The equation is declared singular when min_{i,j} |λ_i + λ_j| ≤ singular_tol · ‖A‖_F.
  double singular_tol = 1e-12;
  // Return (X + Xᵀ)/2 when Q is symmetric to 100 ε (the exact solution is then symmetric).
  bool symmetrise = true;
};

struct LyapunovResult {
  LyapunovStatus status = LyapunovStatus::kFailed;
  Eigen::MatrixXd x;
  bool transposed_form = false;  // true: Aᵀ X + X A + Q = 0 was solved
  // Certificate, recomputed from the returned X: R = A X + X Aᵀ + Q (or the transposed form).
  double residual_abs = 0.0;  // ‖R‖_F
  double residual_rel = 0.0;  // ‖R‖_F / (2‖A‖_F‖X‖_F + ‖Q‖_F)
  double separation = 0.0;    // min_{i,j} |λ_i + λ_j| / ‖A‖_F (0 when A = 0)
  double sylvester_scale = 1.0;  // dtrsyl's overflow guard (1 normally)
  LyapunovOptions options;
  std::string message;
};

// Throw DimensionError on mismatched sizes, InputError on non-finite entries.
LyapunovResult lyap(const Eigen::Ref<const Eigen::MatrixXd>& a,
                    const Eigen::Ref<const Eigen::MatrixXd>& q, const LyapunovOptions& options = {});
LyapunovResult lyap_t(const Eigen::Ref<const Eigen::MatrixXd>& a,
                      const Eigen::Ref<const Eigen::MatrixXd>& q,
                      const LyapunovOptions& options = {});

}  // namespace concord::linalg
