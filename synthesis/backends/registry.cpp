#include "synthesis/backends/backend.h"

namespace concord::synthesis {

void RegisterBuiltinSynthBackends(Registry<SynthBackend>& registry) {
  registry.Add(IpoptBackend());
  registry.Add(NloptBackend("slsqp"));
  registry.Add(NloptBackend("mma"));
  registry.Add(NloptBackend("cobyla"));
  registry.Add(CareBackend());
  registry.Add(SdpaBackend());
}

Registry<SynthBackend>& SynthBackends() {
  static Registry<SynthBackend> registry("synthesis backend");
  static const bool registered = (RegisterBuiltinSynthBackends(registry), true);
  (void)registered;
  return registry;
}

std::string BackendName(const std::string& family, const std::string& algorithm) {
  return family == "nlopt" ? family + "/" + algorithm : family;
}

bool Supports(const std::string& backend, Form form, Objective objective) {
  const SynthBackend* b = SynthBackends().Find(backend);
  return b && b->supports && b->supports(form, objective);
}

}  // namespace concord::synthesis
