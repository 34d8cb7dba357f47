// Network level: the smallest r with r (L + G) >= I (Theorem 1's step before (20)), under the two
// readings of a matrix inequality for a non-symmetric L + G (lib/theorem1/r_lg.h: from the
// strongly connected blocks, by Lanczos above kDenseReadingsUpTo).
#pragma once

#include <optional>
#include <string>

#include "lib/model/graph.h"
#include "lib/theorem1/r_lg.h"

namespace concord::synthesis {

struct RequiredR {
  std::string reading;       // eigenvalues | symmetric_part
  std::optional<double> r;   // empty: no r > 0 satisfies it
  double lambda = 0.0;       // min Re λ(L + G), or λ_min of its symmetric part
  std::string detail;
  RLgLambda how;             // blocks, and the certificate of an iterative solve
};

// eigenvalues: r Re λ_i(L + G) >= 1 for every i, so r = 1 / min Re λ_i.
// symmetric_part: r (L + G + (L + G)ᵀ)/2 − I >= 0, so r = 1 / λ_min of the symmetric part.
RequiredR MinimalR(const Graph& g, const std::string& reading);

}  // namespace concord::synthesis
