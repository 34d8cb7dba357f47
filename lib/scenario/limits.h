// Limits checked up front (issue 11): counts a request implies, multiplied without wrapping
// around, and the machine's memory, so a value that parses but cannot run is an InputError
// naming the field, the value and the limit, never a std::bad_alloc or a count that wrapped.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>

namespace concord {

// The product, or UINT64_MAX when it would not fit (a saturated count compares as too many).
inline std::uint64_t SaturatingProduct(std::initializer_list<std::uint64_t> factors) {
  std::uint64_t p = 1;
  for (std::uint64_t f : factors) {
    if (f == 0) return 0;
    if (p > std::numeric_limits<std::uint64_t>::max() / f) p = std::numeric_limits<std::uint64_t>::max();
    else p *= f;
  }
  return p;
}

// A path that exists but is neither a regular file nor a folder: a device (/dev/zero reads for
// ever, into all of memory), a pipe or a socket (a read waits for a writer). A file a YAML key
// names is refused at its key with kSpecialFile; LoadYamlFile refuses it for every other path.
bool IsSpecialFile(const std::string& path);
inline constexpr const char* kSpecialFile =
    "is not a regular file (a device, a pipe or a socket, which concord would read for ever): expected a YAML file";

// The machine's physical memory in bytes (sysconf; UINT64_MAX when unknown): a request that
// needs more than all of it can never run, whatever else is free.
std::uint64_t PhysicalMemoryBytes();

}  // namespace concord
