// Theorem 1's static conditions as proofs (solvers/verified): each matrix formed in exact
// rationals from the decimal input the model means — the masses (A_i, B_i of equation (3)), the
// gains file's P_i, the weights a_ij and g_i, r — and its definiteness decided exactly up to
// verified::kExactUpTo rows, by Rump's verified Cholesky on an enclosure beyond.
// "The decimal input" is verified::DecimalOf of the double read: the literal as written for every
// literal of at most 15 significant digits (docs/theorem1.md, "Proofs").
#pragma once

#include <Eigen/Dense>

#include "lib/model/agent.h"
#include "lib/model/graph.h"
#include "solvers/verified/definiteness.h"

namespace concord {

// A_i and B_i exactly: from the mass (−1/m and 1/m as rationals) when the agent was built from
// one, otherwise the decimals of the given matrices.
verified::RationalMatrix ExactA(const Agent& a);
verified::RationalMatrix ExactB(const Agent& a);

enum class Eq8Form {
  kPrinted,  // A P + P Aᵀ − 2 B Bᵀ
  kProof,    // Aᵀ P + P A − 2 P B Bᵀ P
};

// The symmetric part of (8)'s left-hand side for the form, exactly.
verified::RationalMatrix ExactConditionMatrix(Eq8Form form, const verified::RationalMatrix& A,
                                              const verified::RationalMatrix& B, const verified::RationalMatrix& P);

// (P + Pᵀ)/2 ≻ 0 for P as given (its decimals).
verified::Proof ProvePPositiveDefinite(const Eigen::MatrixXd& P);
// sym(M(P)) + Q ≺ 0: the condition matrix below −Q (Q = q I when Q is empty).
verified::Proof ProveConditionBelow(Eq8Form form, const verified::RationalMatrix& A, const verified::RationalMatrix& B,
                                    const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q, double q = 0.0);
// r (L + G + (L + G)ᵀ)/2 − I ⪰ 0 (the symmetric-part reading of r(L + G) ≥ I). Up to kExactUpTo
// followers exactly; beyond, Rump's test on an outward-rounded enclosure, up to kRumpDenseUpTo.
verified::Proof ProveRLgSymmetricPart(const Graph& g, double r, double lambda_hint = 0.0);
// The dense enclosure and factor take 4 N^2 doubles (128 MB at 2,000) and N^3 / 6 products.
inline constexpr int kRumpDenseUpTo = 2000;

}  // namespace concord
