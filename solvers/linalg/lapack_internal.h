// Private to solvers/linalg: thin wrappers over the few LAPACK routines used, called through their
// Fortran symbols (Debian 12 ships no lapacke.h here), and shared input checks. Not installed API.
#pragma once

#include <Eigen/Core>

#include <complex>
#include <string>

namespace concord::linalg::detail {

// A = U T Uᵀ, T upper quasi-triangular in Schur canonical form (LAPACK dgees).
struct RealSchurResult {
  Eigen::MatrixXd t;
  Eigen::MatrixXd u;               // empty unless vectors were asked for
  Eigen::VectorXcd eigenvalues;    // in the order of T's diagonal
  int selected = 0;                // with kOpenLeftFirst: how many have Re λ < 0 (leading block)
  int info = 0;                    // dgees INFO: 0 ok; 1..n QR failed; n+1, n+2 reordering failed
};

enum class SchurOrder { kNone, kOpenLeftFirst };

RealSchurResult RealSchur(const Eigen::Ref<const Eigen::MatrixXd>& a, SchurOrder order,
                          bool want_vectors);

// op(T1) Y + Y op(T2) = scale · C for T1 (m×m), T2 (n×n) in Schur canonical form (LAPACK dtrsyl,
// ISGN = +1). op is 'N' or 'T'. Returns Y (already divided by scale), with scale and INFO.
struct SylvesterResult {
  Eigen::MatrixXd y;
  double scale = 1.0;
  int info = 0;  // 0 ok; 1: T1 and −T2 have (nearly) common eigenvalues, perturbed values used
};
SylvesterResult TriangularSylvester(char op1, char op2, const Eigen::MatrixXd& t1,
                                    const Eigen::MatrixXd& t2, const Eigen::MatrixXd& c);

// Eigenvalues of a general real matrix (dgees without vectors).
Eigen::VectorXcd Eigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& a);

// DimensionError (RequireSquare, RequireShape) or InputError (RequireFinite) naming the routine
// and the argument.
void RequireSquare(const char* routine, const char* name, const Eigen::Ref<const Eigen::MatrixXd>& m);
void RequireShape(const char* routine, const char* name, const Eigen::Ref<const Eigen::MatrixXd>& m,
                  Eigen::Index rows, Eigen::Index cols);
void RequireFinite(const char* routine, const char* name, const Eigen::Ref<const Eigen::MatrixXd>& m);

// "%.3g" of x, for messages (std::to_string prints 1e-17 as 0.000000).
std::string Sci(double x);

// ‖M − Mᵀ‖_F / ‖M‖_F (0 for the zero matrix).
double RelativeAsymmetry(const Eigen::Ref<const Eigen::MatrixXd>& m);

}  // namespace concord::linalg::detail
