#include "lib/scenario/limits.h"

#include <filesystem>

#include <unistd.h>

namespace concord {

bool IsSpecialFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // follows symbolic links
  return !ec && fs::exists(st) && !fs::is_regular_file(st) && !fs::is_directory(st);
}

std::uint64_t PhysicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || size <= 0) return std::numeric_limits<std::uint64_t>::max();
  return SaturatingProduct({static_cast<std::uint64_t>(pages), static_cast<std::uint64_t>(size)});
}

}  // namespace concord
