// A sweep point's status: ok, diverged (blow-up or integrator failure during the run) or failed
// (its setup could not run: a bad value, a failed synthesis). Parsed once from a point's result
// or a journal line; ToString gives the word every output writes.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace concord {

enum class PointStatus { kOk, kDiverged, kFailed };
inline constexpr std::array<PointStatus, 3> kPointStatuses = {PointStatus::kOk, PointStatus::kDiverged,
                                                              PointStatus::kFailed};
std::string ToString(PointStatus s);  // ok | diverged | failed
// Empty for anything else.
std::optional<PointStatus> ParsePointStatus(const std::string& text);
// For a status concord itself wrote: InternalError for anything else.
PointStatus PointStatusOf(const std::string& text);

// How many points have each status.
class StatusCounts {
 public:
  void Add(PointStatus s) { ++n_[static_cast<std::size_t>(s)]; }
  int operator[](PointStatus s) const { return n_[static_cast<std::size_t>(s)]; }
  // {"diverged": 2, "ok": 7}: only the statuses that occur (sweep.json's status_counts).
  nlohmann::json ToJson() const;

 private:
  std::array<int, 3> n_{};
};

}  // namespace concord
