// Every option given is used or refused (issue 11): a scenario key that the effective scenario
// does not use — an integrator option its backend ignores, an option of another law, an
// isolation option with isolation off, a noise option without a noisy signal — is found here from
// the registries' capabilities and the laws' declared options (a new backend or law is covered by
// what it declares).
//
// The rule (docs/errors.md, "Every option given is used or refused"):
// - a key given by a --set (the CLI's named flags are --sets) that has no effect is an InputError
//   (exit 2) naming the --set, the key and why;
// - a set given once for several runs (reproduce's --set, a sweep spec's set and axes: "shared")
//   is refused only when no run uses it: each run records its unused shared sets and the caller
//   refuses those that every run lists (SetUnusedByEveryRun);
// - a file is a template for several runs (the paper's scenario sets both the tolerances of the
//   adaptive methods and the step of the fixed-step ones, and the options of several laws, so that
//   --integrator and --law switch without editing it): its integrator and law keys are never
//   refused; its other keys without effect become warnings (stderr and the outputs' warnings).
#pragma once

#include <optional>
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

// Applies the rule above: throws InputError for the first unused key an override at index >=
// shared_sets gives (source "--set KEY=VALUE"); an unused key of an override before shared_sets
// goes to s.unused_shared_sets; a warning goes to s.warnings for each unused non-template key of
// the file that no override gives.
void CheckOptionUse(Scenario& s, const YAML::Node& root, const std::vector<std::string>& overrides,
                    std::size_t shared_sets = 0);

// Of sets (shared by runs), the first that every run of runs lists as unused, with the first
// run's reason; nullopt when each is used somewhere (or runs is empty).
std::optional<UnusedSet> SetUnusedByEveryRun(const std::vector<std::string>& sets,
                                             const std::vector<const Scenario*>& runs);

// The keys whose values decide which other keys a scenario uses (the backend, the law, isolation
// on or off, the fault signals): two runs that agree on these and give the same keys use the same
// keys. Dotted; a set of one of them, or of a map above one, may change what is used.
bool DecidesOptionUse(const std::string& set_key);

}  // namespace concord
