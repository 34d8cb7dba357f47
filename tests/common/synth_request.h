// A synthesis request in a line, and relative differences: shared by the synthesis tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "synthesis/enums.h"
#include "synthesis/options.h"

namespace concord_test {

inline double Rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

inline concord::synthesis::SynthOptions Opt(const std::string& backend, const std::string& form,
                                            const std::string& objective, double qmin = 1.0) {
  concord::synthesis::SynthOptions o;
  o.backend = backend;
  o.form = concord::synthesis::ParseForm(form);
  o.objective = concord::synthesis::ParseObjective(objective);
  o.qmin = qmin;
  return o;
}

}  // namespace concord_test
