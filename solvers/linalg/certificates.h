// Eigenvalue, definiteness, norm and controllability certificates. Generic numerics: each answer
// comes with the numbers it rests on, so a caller can report margins rather than a yes/no.
#pragma once

#include <Eigen/Core>

#include <complex>
#include <optional>
#include <string>
#include <vector>

namespace concord::linalg {

// Eigenvalues of the symmetric part (M + Mᵀ)/2, ascending. M square.
Eigen::VectorXd SymmetricPartEigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& m);
double MaxEigSym(const Eigen::Ref<const Eigen::MatrixXd>& m);  // λ_max((M + Mᵀ)/2)
double MinEigSym(const Eigen::Ref<const Eigen::MatrixXd>& m);  // λ_min((M + Mᵀ)/2)

// Largest singular value (0 for an empty matrix).
double SpectralNorm(const Eigen::Ref<const Eigen::MatrixXd>& m);

// Spectral abscissa max Re λ(A): A is Hurwitz iff the value is < 0 (−inf for an empty matrix).
double Hurwitz(const Eigen::Ref<const Eigen::MatrixXd>& a);

// Eigenvalues of a general square matrix (LAPACK real Schur), in no particular order.
Eigen::VectorXcd Eigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& a);

// ---- positive definiteness ---------------------------------------------------------------------

enum class DefinitenessVerdict {
  kPositiveDefinite,     // symmetric to symmetry_tol and S − margin·I ≻ 0 (both witnesses agree)
  kNotSymmetric,         // ‖P − Pᵀ‖_F / ‖P‖_F > symmetry_tol (the symmetric part is still assessed)
  kNotPositiveDefinite,  // symmetric, but λ_min(S) ≤ margin or the Cholesky factorisation failed
  kNonFinite,
};
std::string ToString(DefinitenessVerdict v);

struct DefinitenessOptions {
  double symmetry_tol = 1e-10;  // relative, on ‖P − Pᵀ‖_F / ‖P‖_F
  // Required margin: margin_abs + margin_rel · max|λ(S)|; S − margin·I must factor.
  double margin_rel = 1e-12;
  double margin_abs = 0.0;
};

struct DefinitenessCertificate {
  DefinitenessVerdict verdict = DefinitenessVerdict::kNonFinite;
  double asymmetry_abs = 0.0;  // ‖P − Pᵀ‖_F
  double asymmetry_rel = 0.0;  // ‖P − Pᵀ‖_F / ‖P‖_F
  double lambda_min = 0.0;     // of S = (P + Pᵀ)/2
  double lambda_max = 0.0;
  double margin = 0.0;         // effective margin used
  bool cholesky_ok = false;    // LLT of S − margin·I succeeded
  bool symmetric_part_positive_definite = false;  // λ_min(S) > margin and cholesky_ok
  DefinitenessOptions options;
  std::string message;
};

DefinitenessCertificate PositiveDefiniteCertificate(const Eigen::Ref<const Eigen::MatrixXd>& p,
                                                    const DefinitenessOptions& options = {});
// Shorthand: symmetry_tol = margin_rel = tol.
DefinitenessCertificate PositiveDefiniteCertificate(const Eigen::Ref<const Eigen::MatrixXd>& p,
                                                    double tol);

// ---- controllability and stabilisability ------------------------------------------------------

struct ControllabilityOptions {
  // A direction is kept when its singular value exceeds tol · max(‖A‖₂, ‖B‖₂).
  double tol = 1e-10;
};

// Rank of [B, AB, …, Aⁿ⁻¹B] computed without forming powers of A: an orthonormal Krylov basis
// V is grown from B, each block A·V_new orthogonalised against V and rank-decided by an SVD.
struct ControllabilityResult {
  int rank = 0;
  int n = 0;
  bool full_rank = false;
  double smallest_kept_rel = 0.0;    // smallest singular value kept, / max(‖A‖₂, ‖B‖₂)
  double largest_dropped_rel = 0.0;  // largest one dropped (0 if none): the gap is the margin
  Eigen::MatrixXd basis;             // n × rank, orthonormal basis of the controllable subspace
  // Eigenvalues of A on the quotient space (Kalman decomposition): the uncontrollable modes.
  Eigen::VectorXcd uncontrollable_eigenvalues;
  ControllabilityOptions options;
};
ControllabilityResult ControllabilityRank(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                          const Eigen::Ref<const Eigen::MatrixXd>& b,
                                          const ControllabilityOptions& options = {});

enum class StabilisabilityVerdict { kStabilisable, kNotStabilisable };
std::string ToString(StabilisabilityVerdict v);

struct StabilisabilityOptions {
  // [A − λI, B] is rank deficient when σ_n ≤ rank_tol · ‖[A, B]‖₂.
  double rank_tol = 1e-10;
  // Eigenvalues with Re λ ≥ −unstable_tol · ‖A‖₂ are tested (so roundoff on a marginal mode
  // cannot hide it).
  double unstable_tol = 1e-10;
};

struct PbhTest {
  std::complex<double> eigenvalue;
  double sigma_min = 0.0;      // σ_n([A − λI, B])
  double sigma_min_rel = 0.0;  // / ‖[A, B]‖₂
  bool passed = false;
};

// Popov–Belevitch–Hautus test on the eigenvalues of A that are not strictly stable.
struct StabilisabilityResult {
  StabilisabilityVerdict verdict = StabilisabilityVerdict::kNotStabilisable;
  std::vector<PbhTest> tests;  // one per tested eigenvalue (Im λ ≥ 0 of each pair), by Re λ desc.
  std::optional<std::complex<double>> failing_eigenvalue;  // the first failing test's λ
  double min_sigma_rel = 0.0;  // smallest sigma_min_rel over the tests (+inf when none tested)
  StabilisabilityOptions options;
  std::string message;
};
StabilisabilityResult IsStabilisable(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                     const Eigen::Ref<const Eigen::MatrixXd>& b,
                                     const StabilisabilityOptions& options = {});

}  // namespace concord::linalg
