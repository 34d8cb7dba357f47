// The qualitative claims of the paper's Section IV as a table: each claim with the runs it needs
// and the function that decides it on them. A claim whose runs are not part of the reproduction,
// or failed before their horizon, stays not decided.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/paper/study.h"

namespace concord {

enum class Decision { kSupported, kNotSupported, kNotDecided };
Decision DecisionOf(bool holds);
std::string ToString(Decision d);        // claims.csv: yes | no | undecided
nlohmann::json ToJson(Decision d);       // claims.json: true | false | null
std::string SummaryText(Decision d);     // stdout: supported | NOT supported | not decided

// Per robot (or pair) a claim's check says yes, no, or cannot tell: the claim is supported when
// every one says yes, not supported when one says no, and not decided otherwise.
class Tally {
 public:
  void Add(Decision d);
  Decision Verdict() const;

 private:
  bool no_ = false, open_ = false;
};

// What a claim's decide function finds on its runs.
struct ClaimOutcome {
  Decision decision = Decision::kNotDecided;
  std::string evidence;   // the numbers behind the decision
  nlohmann::json values;  // the same, for claims.json
};

// The runs a claim needs, in the order its spec lists them (each present and ok).
using ClaimRuns = std::vector<const StudyRun*>;

struct ClaimSpec {
  std::string id;
  std::string source;     // where the paper makes it
  std::string statement;  // the claim, in the paper's words where possible
  std::string criterion;  // how concord decides it, exactly
  std::vector<RunId> needs;
  std::function<ClaimOutcome(const ClaimRuns&)> decide;
};

// The 16 claims of Section IV, in the order of the outputs (studies/paper/claim_table.cpp).
const std::vector<ClaimSpec>& ClaimTable();

// One claim decided on a study.
struct Claim {
  std::string id, source, statement, criterion;
  Decision decision = Decision::kNotDecided;
  std::string evidence;
  nlohmann::json values;
};
Claim CheckClaim(const ClaimSpec& spec, const Study& study);
std::vector<Claim> CheckClaims(const Study& study);

std::string ClaimsCsv(const std::vector<Claim>& claims);
nlohmann::json ClaimsJson(const std::vector<Claim>& claims);

}  // namespace concord
