#include "studies/common/proof_json.h"

#include <cmath>

#include <fmt/format.h>

namespace concord {

nlohmann::json ProofJson(const verified::Proof& p) {
  const bool ran = p.method != verified::Method::kNone && std::isfinite(p.margin);
  return {{"proven", p.proven},
          {"verdict", verified::ToString(p.verdict)},
          {"method", verified::ToString(p.method)},
          {"margin", ran ? nlohmann::json(p.margin) : nlohmann::json(nullptr)},
          {"why", p.why}};
}

std::string ProofText(const verified::Proof& p) {
  if (p.proven) return fmt::format("proven ({}): {}; {}", verified::ToString(p.method), verified::ToString(p.verdict), p.why);
  return fmt::format("not proven ({}): {}", verified::ToString(p.method), p.why);
}

}  // namespace concord
