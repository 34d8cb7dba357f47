#include "studies/report/html.h"

#include <fstream>
#include <sstream>

namespace concord {

std::string HtmlEscape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string InlineSvg(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string svg = ss.str();
  const auto start = svg.find("<svg");
  if (start == std::string::npos) return "";
  svg = svg.substr(start);
  // Drop fixed pixel sizes so the figure scales with the page; the viewBox keeps its shape.
  for (const char* attr : {"width=\"", "height=\""}) {
    const auto a = svg.find(attr);
    const auto close = svg.find('>');
    if (a != std::string::npos && a < close) {
      const auto e = svg.find('"', a + std::string(attr).size());
      svg.erase(a, e - a + 1);
    }
  }
  return svg;
}

std::string HtmlHead(const std::string& title, const std::string& extra_css) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  h += "<title>" + HtmlEscape(title) + "</title>\n<style>\n";
  h += "body{font-family:sans-serif;max-width:60rem;margin:1rem auto;padding:0 1rem;color:#222;line-height:1.4}\n";
  h += "table{border-collapse:collapse;width:100%;table-layout:fixed;font-size:.9rem}\n";
  h += "td,th{border:1px solid #ccc;padding:.25rem .4rem;vertical-align:top;overflow-wrap:anywhere}\n";
  h += "th{background:#f0f0f0;text-align:left}\n.pass{background:#e3f4e3}.fail{background:#fbe3e3}"
       ".undecided{background:#f4f0dc}\n";
  h += "#verdict{padding:.6rem 1rem;border-radius:.3rem;font-size:1.1rem}\n";
  h += "figure{margin:1.5rem 0}figure svg{width:100%;height:auto}\ncode{font-size:.9em}\n";
  h += extra_css;
  h += "</style></head><body>\n";
  return h;
}

}  // namespace concord
