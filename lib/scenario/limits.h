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

// Magnitudes of the physical values a scenario gives (masses, A and B, initial states, offsets,
// the leader's input, law parameters, fault terms, weights, Lyapunov gammas, thresholds): 0 or
// 2^-126 <= |v| <= 2^127. The right-hand side multiplies at most eight of them in one term (the
// adaptive laws' xi^T Gamma xi with xi a weighted sum of state differences, through P, B and
// 1 / m), so every such product lies within 2^-1008..2^1016, inside the normal doubles
// (2^-1022..2^1024): nothing overflows or divides by a subnormal from the values alone (what the
// dynamics make of them over the horizon is the run's own result).
inline constexpr double kMagnitudeMin = 0x1p-126;  // 1.1754943508222875e-38
inline constexpr double kMagnitudeMax = 0x1p127;   // 1.7014118346046923e+38

// Whether a dotted scenario field (as messages name it: "robots.2.mass", "law.r",
// "faults.signals[1].constant") holds such a physical value.
bool IsMagnitudeField(const std::string& field);
// "" when v is 0 or within the magnitudes, else what is wrong (the value and the limit).
std::string MagnitudeProblem(double v);

// The memory a request may take while its scenario is read, set by a command from --max-memory
// before it loads anything (studies/common/resources.h: half of the available memory by default);
// the checks made while loading (generated robots, edges) compare with it. Until set: +inf, so
// the library alone is bounded by the physical memory only.
struct LoadMemoryLimit {
  double bytes = std::numeric_limits<double>::infinity();
  std::string source;  // "--max-memory 4G", "half of the available memory (...)"
};
void SetLoadMemoryLimit(LoadMemoryLimit limit);
LoadMemoryLimit GetLoadMemoryLimit();

// The machine's physical memory in bytes (sysconf; UINT64_MAX when unknown): a request that
// needs more than all of it can never run, whatever else is free.
std::uint64_t PhysicalMemoryBytes();

}  // namespace concord
