// reproduce's index.html: tables, claims, figures, assumptions, runs and (for `all`) a link to the
// verification report, in one self-contained page.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/paper/claims.h"
#include "studies/paper/study.h"
#include "studies/verify/verification.h"

namespace concord {

struct ReproduceIndex {
  const Study* study = nullptr;
  std::vector<StudyTable> tables;
  std::vector<Claim> claims;
  std::vector<StudyFigure> figures;
  nlohmann::json assumptions;
  std::optional<VerificationSummary> verify;
  std::filesystem::path root;  // the output folder (figures are inlined from root/figures)
};

std::string IndexHtml(const ReproduceIndex& index);

}  // namespace concord
