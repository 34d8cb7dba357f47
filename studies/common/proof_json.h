// A definiteness proof (solvers/verified) as written into synth.json and report.json.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "solvers/verified/definiteness.h"

namespace concord {

// {"proven", "verdict": holds|fails|undecided, "method": exact-ldlt|rump-cholesky|none, "margin",
// "why"}; margin is null when no method ran.
nlohmann::json ProofJson(const verified::Proof& p);

// One line for HTML and messages: "proven (exact-ldlt): holds" or "not proven: why".
std::string ProofText(const verified::Proof& p);

}  // namespace concord
