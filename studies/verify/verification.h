// The verification of one scenario (what `concord verify` writes), reusable by other commands.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lib/scenario/scenario.h"

namespace concord {

struct VerificationSummary {
  std::size_t checks = 0, holding = 0;
  std::vector<std::string> failing;  // "id (scope, reading)"
  std::vector<std::string> not_decided;  // "id (scope, reading)": evidence does not cover them
  bool simulation_ok = true;
  std::string failure;  // why the simulation decides nothing (RunFailureReason), empty when ok
};

// Runs every static and dynamic check of s and writes report.json, report.html, series.csv and
// plots/ into dir (which must exist). options are recorded in report.json; when table is given,
// one line per check is printed there.
VerificationSummary WriteVerification(const std::filesystem::path& dir, const Scenario& s,
                                      const nlohmann::json& options, std::ostream* table);

}  // namespace concord
