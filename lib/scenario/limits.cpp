#include "lib/scenario/limits.h"

#include <filesystem>

#include <unistd.h>

#include <cmath>
#include <regex>

#include <fmt/format.h>

namespace concord {

bool IsSpecialFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // follows symbolic links
  return !ec && fs::exists(st) && !fs::is_regular_file(st) && !fs::is_directory(st);
}

bool IsMagnitudeField(const std::string& field) {
  static const std::regex physical(
      R"(((leader|robots\.\d+)\.(mass|x0|offset|u|A|B))|agents\.mass(\.(min|max))?|law\..*|lyapunov\..*|)"
      R"(faults\.(scale|noise_sigma|robot_scale(\..*)?)|faults\.signals\[\d+\]\.(constant|ramp|noise\.(sigma|mean))|)"
      R"(faults\.placement\[\d+\]\.(magnitude|slope)|topology\.weights(\.(min|max))?|isolation\.threshold(\..*)?)");
  return std::regex_match(field, physical);
}

std::string MagnitudeProblem(double v) {
  const double a = std::fabs(v);
  if (a == 0 || !std::isfinite(v) || (a >= kMagnitudeMin && a <= kMagnitudeMax)) return "";  // NaN, inf: refused elsewhere
  return fmt::format("{} is {} than the closed loop can multiply: expected 0 or a magnitude in 2^-126..2^127 "
                     "({:.17g}..{:.17g})",
                     v, a > kMagnitudeMax ? "larger" : "smaller", kMagnitudeMin, kMagnitudeMax);
}

namespace {
LoadMemoryLimit& TheLoadLimit() {
  static LoadMemoryLimit limit;
  return limit;
}
}  // namespace

void SetLoadMemoryLimit(LoadMemoryLimit limit) { TheLoadLimit() = std::move(limit); }
LoadMemoryLimit GetLoadMemoryLimit() { return TheLoadLimit(); }

std::uint64_t PhysicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || size <= 0) return std::numeric_limits<std::uint64_t>::max();
  return SaturatingProduct({static_cast<std::uint64_t>(pages), static_cast<std::uint64_t>(size)});
}

}  // namespace concord
