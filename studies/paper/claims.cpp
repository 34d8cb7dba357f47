#include "studies/paper/claims.h"

#include <fmt/format.h>

#include "solvers/common/errors.h"

namespace concord {

Decision DecisionOf(bool holds) { return holds ? Decision::kSupported : Decision::kNotSupported; }

std::string ToString(Decision d) {
  switch (d) {
    case Decision::kSupported: return "yes";
    case Decision::kNotSupported: return "no";
    case Decision::kNotDecided: return "undecided";
  }
  CONCORD_THROW_UNLESS(false, "unknown Decision");
}

nlohmann::json ToJson(Decision d) {
  return d == Decision::kNotDecided ? nlohmann::json(nullptr) : nlohmann::json(d == Decision::kSupported);
}

std::string SummaryText(Decision d) {
  switch (d) {
    case Decision::kSupported: return "supported";
    case Decision::kNotSupported: return "NOT supported";
    case Decision::kNotDecided: return "not decided";
  }
  CONCORD_THROW_UNLESS(false, "unknown Decision");
}

void Tally::Add(Decision d) {
  if (d == Decision::kNotDecided) open_ = true;
  else if (d == Decision::kNotSupported) no_ = true;
}

Decision Tally::Verdict() const {
  if (no_) return Decision::kNotSupported;
  if (open_) return Decision::kNotDecided;
  return Decision::kSupported;
}

Claim CheckClaim(const ClaimSpec& spec, const Study& study) {
  Claim c;
  c.id = spec.id;
  c.source = spec.source;
  c.statement = spec.statement;
  c.criterion = spec.criterion;
  ClaimRuns runs;
  for (const RunId& id : spec.needs) {
    const StudyRun* r = study.Find(id);
    if (!r) {
      c.evidence = "not decided: run '" + id.str() + "' is not part of this reproduction (use `reproduce all`)";
      return c;
    }
    if (!r->result.ok()) {
      c.evidence = "not decided: run '" + id.str() + "' failed before its horizon";
      return c;
    }
    runs.push_back(r);
  }
  ClaimOutcome o = spec.decide(runs);
  c.decision = o.decision;
  c.evidence = std::move(o.evidence);
  c.values = std::move(o.values);
  return c;
}

std::vector<Claim> CheckClaims(const Study& study) {
  std::vector<Claim> claims;
  for (const ClaimSpec& spec : ClaimTable()) claims.push_back(CheckClaim(spec, study));
  return claims;
}

namespace {

std::string CsvQuote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

}  // namespace

std::string ClaimsCsv(const std::vector<Claim>& claims) {
  std::string csv = "id,source,supported,statement,criterion,evidence\n";
  for (const auto& c : claims)
    csv += fmt::format("{},{},{},{},{},{}\n", c.id, CsvQuote(c.source), ToString(c.decision), CsvQuote(c.statement),
                       CsvQuote(c.criterion), CsvQuote(c.evidence));
  return csv;
}

nlohmann::json ClaimsJson(const std::vector<Claim>& claims) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : claims)
    a.push_back({{"id", c.id}, {"source", c.source}, {"statement", c.statement}, {"criterion", c.criterion},
                 {"supported", ToJson(c.decision)}, {"evidence", c.evidence}, {"values", c.values}});
  return a;
}

}  // namespace concord
