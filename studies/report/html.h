// Pieces of the self-contained HTML pages (verify's report, reproduce's index, sweep's summary):
// nothing is fetched from any other host or file.
#pragma once

#include <filesystem>
#include <string>

namespace concord {

std::string HtmlEscape(const std::string& s);
// The SVG element of a file gnuplot wrote, without its XML prologue, sized by its container;
// empty when the file is missing.
std::string InlineSvg(const std::filesystem::path& file);
// <!DOCTYPE html> ... <body>, with the shared style sheet and extra CSS rules.
std::string HtmlHead(const std::string& title, const std::string& extra_css = "");

}  // namespace concord
