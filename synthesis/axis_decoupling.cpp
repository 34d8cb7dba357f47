#include "synthesis/axis_decoupling.h"

#include "synthesis/symmetric.h"

namespace concord::synthesis {

// Why the reduction is exact. Let U be a k x k signed permutation matrix and T = I_d ⊗ U (U ⊗ I_d in
// the blocked ordering). T is orthogonal and commutes with A, B Bᵀ and Q; both condition matrices
// use B only through B Bᵀ, so M(T P Tᵀ) = T M(P) Tᵀ and T P Tᵀ has the spectra of P and of M(P) + Q,
// hence the same feasibility and objective value. Form (8) is convex in P: its constraints are
// LMIs, qa(P) = −λ_max(M(P)) is concave, the trace linear, and the level sets {sI <= P <= κ s I}
// of the condition number and {qa >= η λ_max(P)} of the rate are convex. The proof form is
// convex in Y = P⁻¹: congruence by Y turns M(P) + Q' <= 0 into A Y + Y Aᵀ − 2 B Bᵀ + Y Q' Y <= 0,
// an LMI by a Schur complement (jointly in (Y, 1/q) when Q' = q I); P >= εI and P <= I are
// Y <= I/ε and Y >= I, tr P = tr Y⁻¹ is convex and cond P = cond Y. So the mean of T P Tᵀ (of
// T Y Tᵀ) over the 2^k k! matrices U is feasible and at least as good. The mean commutes with every
// T, and only multiples of I commute with every signed permutation, so it is P1 ⊗ I_k (k x k
// blocks c I). For such P, M(P) = M1(P1) ⊗ I_k, the spectra are those of P1 and M1(P1) + Q1, and
// tr P = k tr P1: the n x n problem is the d x d one. Nothing holds without the exact structure:
// a Q that is not Q1 ⊗ I_k (e.g. a full Q) breaks the invariance, and the full problem is solved.
namespace {
int AxisIndex(bool interleaved, int k, int d, int j, int a) { return interleaved ? j * k + a : a * d + j; }

bool HasAxisStructure(const Eigen::MatrixXd& M, bool interleaved, int k, int d) {
  for (int j1 = 0; j1 < d; ++j1)
    for (int a1 = 0; a1 < k; ++a1)
      for (int j2 = 0; j2 < d; ++j2)
        for (int a2 = 0; a2 < k; ++a2) {
          const double want = a1 == a2 ? M(AxisIndex(interleaved, k, d, j1, 0), AxisIndex(interleaved, k, d, j2, 0)) : 0.0;
          if (M(AxisIndex(interleaved, k, d, j1, a1), AxisIndex(interleaved, k, d, j2, a2)) != want) return false;
        }
  return true;
}

AxisBlocks Blocks(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q, bool interleaved,
                  int k, int d) {
  AxisBlocks b;
  b.copies = k;
  b.interleaved = interleaved;
  b.A1.resize(d, d);
  b.Q1.resize(d, d);
  Eigen::MatrixXd G1(d, d);
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) {
      const int r = AxisIndex(interleaved, k, d, i, 0), c = AxisIndex(interleaved, k, d, j, 0);
      b.A1(i, j) = A(r, c);
      G1(i, j) = G(r, c);
      b.Q1(i, j) = Q(r, c);
    }
  // Any B1 with B1 B1ᵀ = G1 gives the same condition matrices.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Sym(G1));
  b.B1 = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  return b;
}
}  // namespace

Eigen::MatrixXd AxisBlocks::Expand(const Eigen::MatrixXd& P1) const {
  const int d = static_cast<int>(P1.rows()), k = copies;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(d * k, d * k);
  for (int a = 0; a < k; ++a)
    for (int i = 0; i < d; ++i)
      for (int j = 0; j < d; ++j) P(AxisIndex(interleaved, k, d, i, a), AxisIndex(interleaved, k, d, j, a)) = P1(i, j);
  return P;
}

std::optional<AxisBlocks> AxisDecoupling(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n) return std::nullopt;
  const Eigen::MatrixXd G = B * B.transpose();
  for (int k = n; k >= 2; --k) {
    if (n % k) continue;
    const int d = n / k;
    for (bool interleaved : {true, false})
      if (HasAxisStructure(A, interleaved, k, d) && HasAxisStructure(G, interleaved, k, d) &&
          HasAxisStructure(Q, interleaved, k, d))
        return Blocks(A, G, Q, interleaved, k, d);
  }
  return std::nullopt;
}

}  // namespace concord::synthesis
