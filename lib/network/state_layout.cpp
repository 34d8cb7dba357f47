#include "lib/network/state_layout.h"

#include "lib/network/simulation.h"

namespace concord {

StateLayout StateLayoutOf(const SimulationResult& r) {
  return StateLayout(r.n, r.followers, static_cast<int>(r.adaptive_names.size()));
}

}  // namespace concord
