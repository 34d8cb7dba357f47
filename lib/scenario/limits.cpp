#include "lib/scenario/limits.h"

#include <unistd.h>

namespace concord {

std::uint64_t PhysicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || size <= 0) return std::numeric_limits<std::uint64_t>::max();
  return SaturatingProduct({static_cast<std::uint64_t>(pages), static_cast<std::uint64_t>(size)});
}

}  // namespace concord
