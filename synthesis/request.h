// A request as a user writes it (synth's flags, a sweep spec's `synthesis` section), resolved
// into SynthOptions once, here: every name checked against the enums and the backend registry,
// with an InputError naming the field as the user wrote it and the allowed values.
#pragma once

#include <string>
#include <vector>

#include "solvers/common/errors.h"
#include "synthesis/options.h"

namespace concord::synthesis {

struct SynthRequestText {
  std::string form = "proof";
  std::string objective = "feasible";
  double qmin = 1.0;
  double epsilon = 1e-6;
  bool normalise = false;
  std::string backend = "ipopt";    // a family (ipopt | nlopt | care), or all
  std::string algorithm = "slsqp";  // with nlopt: slsqp | mma | cobyla
  std::string gain_convention = "paper";
};

// Where the text was written, for the refusals: command-line flags when file is empty
// ("--form nope: expected form8 or proof"), else a file and the section of its keys
// ("spec.yaml: synthesis.form: expected form8 or proof").
struct RequestSource {
  std::string file;
  std::string section;
  InputError Error(const std::string& field, const std::string& value, const std::string& what) const;
};

struct ResolvedRequest {
  SynthOptions options;  // with backend = backends.front()
  // The registered backends to run, in registration order: one, or with `all` every one that
  // supports the form and objective (of NLopt's, the chosen algorithm only).
  std::vector<std::string> backends;
};

// Checks in this order, the first failure thrown: form, objective, qmin, epsilon, gain
// convention, the NLopt algorithm (with nlopt or all), the backend and whether it supports the
// request, whether each backend is usable in this build.
ResolvedRequest ResolveRequest(const SynthRequestText& text, const RequestSource& source);

// The command line's --backend values (every registered family, then all) and NLopt's algorithms.
std::vector<std::string> BackendFamilies();
std::vector<std::string> NloptAlgorithms();

}  // namespace concord::synthesis
