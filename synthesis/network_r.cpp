#include "synthesis/network_r.h"

#include <fmt/format.h>

#include "solvers/common/errors.h"

namespace concord::synthesis {

RequiredR MinimalR(const Graph& g, const std::string& reading) {
  RequiredR out;
  out.reading = reading;
  if (reading == "eigenvalues") {
    out.how = EigenvalueReading(g);
  } else if (reading == "symmetric_part") {
    out.how = SymmetricPartReading(g);
  } else {
    throw InputError("MinimalR", "reading", "expected eigenvalues or symmetric_part, found '" + reading + "'");
  }
  out.lambda = out.how.lambda;
  if (out.lambda > 0) {
    out.r = 1.0 / out.lambda;
    out.detail = fmt::format("r >= 1 / {:.9g} = {:.9g}", out.lambda, *out.r);
  } else {
    out.detail = fmt::format("{} of L + G reach {:.9g} <= 0: no r > 0 gives r (L + G) >= I",
                             reading == "eigenvalues" ? "the real parts of the eigenvalues" : "the eigenvalues of the symmetric part",
                             out.lambda);
  }
  return out;
}

}  // namespace concord::synthesis
