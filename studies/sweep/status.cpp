#include "studies/sweep/status.h"

#include "solvers/common/errors.h"

namespace concord {

std::string ToString(PointStatus s) {
  switch (s) {
    case PointStatus::kOk: return "ok";
    case PointStatus::kDiverged: return "diverged";
    case PointStatus::kFailed: return "failed";
  }
  ThrowInternal("known PointStatus", __FILE__, __LINE__);
}

std::optional<PointStatus> ParsePointStatus(const std::string& text) {
  for (const PointStatus s : kPointStatuses)
    if (ToString(s) == text) return s;
  return std::nullopt;
}

PointStatus PointStatusOf(const std::string& text) {
  const auto s = ParsePointStatus(text);
  CONCORD_THROW_UNLESS(s.has_value(), "a sweep point's status is '" + text + "'");
  return *s;
}

nlohmann::json StatusCounts::ToJson() const {
  nlohmann::json j = nlohmann::json::object();
  for (const PointStatus s : kPointStatuses)
    if ((*this)[s]) j[ToString(s)] = (*this)[s];
  return j;
}

}  // namespace concord
