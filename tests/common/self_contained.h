// A page concord writes is self-contained (README: "inline SVG, no request to any other file or
// host"): nothing it shows is fetched. So no attribute src= at all unless its value is a data: URL,
// no url(...) but url(#id) or url(data:...), no <link> or @import; and every href is a fragment
// (#id) or a relative path to a file that exists inside the page's folder (links to runs and
// reports are navigation, not fetches, but they must not dangle or leave the folder).
#pragma once

#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <string>

namespace concord_test {

// The attribute values of `attr="..."` (or '...') in html, in order.
inline std::vector<std::string> AttributeValues(const std::string& html, const std::string& attr) {
  std::vector<std::string> values;
  for (std::size_t at = html.find(attr); at != std::string::npos; at = html.find(attr, at + 1)) {
    const bool word_start = at == 0 || !(std::isalnum(static_cast<unsigned char>(html[at - 1])) || html[at - 1] == '-');
    std::size_t p = at + attr.size();
    if (!word_start || p >= html.size() || html[p] != '=') continue;
    ++p;
    if (p >= html.size()) break;
    const char quote = html[p];
    if (quote != '"' && quote != '\'') {  // unquoted: up to white space or '>'
      const std::size_t e = html.find_first_of(" \t\n>", p);
      values.push_back(html.substr(p, e - p));
      continue;
    }
    const std::size_t e = html.find(quote, p + 1);
    if (e == std::string::npos) break;
    values.push_back(html.substr(p + 1, e - p - 1));
  }
  return values;
}

inline void ExpectSelfContained(const std::string& html, const std::filesystem::path& folder) {
  namespace fs = std::filesystem;
  for (const std::string& v : AttributeValues(html, "src"))
    BOOST_TEST(v.rfind("data:", 0) == 0, "a src= that is fetched: " << v);
  for (std::size_t at = html.find("url("); at != std::string::npos; at = html.find("url(", at + 1)) {
    std::size_t p = at + 4;
    while (p < html.size() && (html[p] == '\'' || html[p] == '"' || html[p] == ' ')) ++p;
    BOOST_TEST((html.compare(p, 1, "#") == 0 || html.compare(p, 5, "data:") == 0),
               "a url() that is fetched: " << html.substr(at, 40));
  }
  for (const char* bad : {"<link", "@import", "<iframe", "<object", "<embed"})
    BOOST_TEST(html.find(bad) == std::string::npos, "found " << bad);
  const fs::path root = fs::weakly_canonical(folder);
  for (std::string v : AttributeValues(html, "href")) {
    if (v.empty() || v[0] == '#') continue;
    BOOST_TEST(v.find("://") == std::string::npos, "a link outside the folder: " << v);
    BOOST_TEST((v[0] != '/' && v.rfind("//", 0) != 0), "an absolute link: " << v);
    const std::size_t hash = v.find('#');
    if (hash != std::string::npos) v = v.substr(0, hash);
    const fs::path target = fs::weakly_canonical(root / v);
    const std::string t = target.string(), r = root.string() + "/";
    BOOST_TEST(t.rfind(r, 0) == 0, "a link that leaves the folder: " << v);
    BOOST_TEST(fs::exists(target), "a link to a file that is not there: " << v);
  }
}

}  // namespace concord_test
