// The network step of Theorem 1's proof, r (L + G) >= I, under the two readings of a matrix
// inequality for a non-symmetric L + G (eigenvalues: r Re lambda_i(L + G) >= 1; symmetric_part:
// r sym(L + G) - I >= 0), and Lemma 1's claim that L + G is symmetric positive definite.
#pragma once

#include <string>

#include "lib/model/graph.h"
#include "studies/verify/checks/check.h"

namespace concord {

constexpr const char* kRLgReadings[] = {"eigenvalues", "symmetric_part"};  // the report's order

// The r_LG_ge_I row for the graph, r and one reading (a sweep re-evaluates it per point's law.r).
// prove: attach the symmetric-part reading's proof (a sweep writes no proofs and skips it).
ConditionCheck RLgCheck(const Graph& graph, double r, const std::string& reading, bool prove = true);

CheckEntry Lemma1Check();  // the network
CheckEntry RLgGeICheck();  // the network: a row per reading

}  // namespace concord
