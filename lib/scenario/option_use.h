// Every option given is used or refused (issue 11): a scenario key that the effective scenario
// does not use — an integrator option its backend ignores, an option of another law, an
// isolation option with isolation off, a noise option without a noisy signal — is found here from
// the registries' capabilities (a new backend or law is covered by what it declares).
//
// The rule (docs/errors.md, "Results that say what they are"): a key given by a --set (the CLI's
// named flags, a sweep point's or a reproduce run's sets) that has no effect is an InputError
// (exit 2) naming the --set, the key and why. A file is a template for several runs (the paper's
// scenario sets both the tolerances of the adaptive methods and the step of the fixed-step ones,
// and the options of every law, so that --integrator and --law switch without editing it): its
// integrator and law keys are not checked; its other keys without effect become warnings
// (stderr and the outputs' warnings).
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "lib/scenario/scenario.h"

namespace concord {

// A key the scenario does not use, and why.
struct UnusedOption {
  std::string key;  // dotted: integrator.rtol, law.phi, isolation.reading, ...
  std::string why;
  bool template_key = false;  // an integrator or law key (a file may set it for other runs)
};

// The keys of root (the scenario's YAML with the overrides applied) that s does not use.
std::vector<UnusedOption> UnusedOptions(const Scenario& s, const YAML::Node& root);

// Applies the rule above: throws InputError for the first unused key an override gives (source
// "--set KEY=VALUE"), appends a warning to s.warnings for each unused non-template key of the file.
void CheckOptionUse(Scenario& s, const YAML::Node& root, const std::vector<std::string>& overrides);

}  // namespace concord
