// The closed loop's states grouped by robot, for block preconditioners (OdeSystem::StateBlocks).
#include "lib/network/network.h"

namespace concord {

std::vector<int> PlatoonSystem::StateBlocks() const {
  const StateLayout l = layout();
  std::vector<int> block(l.size(), 0);
  for (int i = 0; i <= N_; ++i)
    for (int j = 0; j < n_; ++j) block[l.Robot(i, j)] = i;
  for (int i = 1; i <= N_; ++i)
    for (int a = 0; a < na_; ++a) block[l.Adaptive(i, a)] = i;
  return block;
}

}  // namespace concord
