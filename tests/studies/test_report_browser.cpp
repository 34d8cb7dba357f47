#define BOOST_TEST_MODULE report_browser
#include <boost/test/unit_test.hpp>

#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

const std::string kConcord = std::string(CONCORD_BINARY_DIR) + "/concord";
const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int Shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Headless Chromium with the network closed: no request can leave (and none is needed).
std::string Chromium(const std::string& args) {
  const fs::path profile = fs::temp_directory_path() / "concord_test_chromium_profile";
  fs::remove_all(profile);
  return "timeout 90 chromium --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run "
         "--disable-background-networking --disable-component-update --disable-sync "
         "--host-resolver-rules='MAP * ~NOTFOUND' --proxy-server='127.0.0.1:9' --user-data-dir=" +
         profile.string() + " " + args;
}

}  // namespace

BOOST_AUTO_TEST_CASE(report_renders_in_a_real_browser) {
  const fs::path out = fs::temp_directory_path() / "concord_test_report";
  fs::remove_all(out);
  BOOST_REQUIRE_EQUAL(Shell(kConcord + " verify " + kPaper + " --out " + out.string() + " --set horizon=60 >/dev/null"), 0);
  const std::string html = Slurp(out / "report.html");
  // Self-contained: nothing to fetch (namespace URIs in the inline SVG are not requests).
  BOOST_TEST(html.find("src=") == std::string::npos);
  BOOST_TEST(html.find("<link") == std::string::npos);
  BOOST_TEST(html.find("url(") == std::string::npos);
  BOOST_TEST(html.find("href=\"http") == std::string::npos);

  const fs::path dom = out.parent_path() / "concord_test_report_dom.html";
  BOOST_REQUIRE_EQUAL(Shell(Chromium("--dump-dom file://" + (out / "report.html").string() + " >" + dom.string() +
                                     " 2>/dev/null")),
                      0);
  const std::string d = Slurp(dom);
  BOOST_TEST(d.find("id=\"verdict\"") != std::string::npos);
  BOOST_TEST(d.find("Verdict:") != std::string::npos);
  // every check of report.json is a row of the rendered table
  const auto report = nlohmann::json::parse(Slurp(out / "report.json"));
  std::size_t rows = 0;
  for (std::size_t p = d.find("class=\"check "); p != std::string::npos; p = d.find("class=\"check ", p + 1)) ++rows;
  BOOST_TEST(rows == report["conditions"].size());
  for (const auto& c : report["conditions"])
    BOOST_TEST(d.find("data-id=\"" + c["id"].get<std::string>() + "\"") != std::string::npos, c["id"]);
  // the plots: V, V-dot, the (20) terms, |xi|, c and beta, each an inline SVG with drawn paths
  for (const char* id : {"plot-V", "plot-Vdot", "plot-bound20", "plot-xi", "plot-gain_c", "plot-gain_beta"})
    BOOST_TEST(d.find(std::string("id=\"") + id + "\"") != std::string::npos, id);
  std::size_t svgs = 0;
  for (std::size_t p = d.find("<svg"); p != std::string::npos; p = d.find("<svg", p + 1)) ++svgs;
  BOOST_TEST(svgs >= 6u);
  BOOST_TEST(d.find("<path") != std::string::npos);

  // A screenshot that is not blank: a blank page compresses to a few kB, the report to far more.
  const fs::path shot = out.parent_path() / "concord_test_report.png";
  const fs::path blank = out.parent_path() / "concord_test_blank.png";
  fs::remove(shot);
  fs::remove(blank);
  std::ofstream(out.parent_path() / "concord_test_blank.html") << "<!DOCTYPE html><html><body></body></html>";
  BOOST_REQUIRE_EQUAL(Shell(Chromium("--window-size=1200,1600 --screenshot=" + shot.string() + " file://" +
                                     (out / "report.html").string() + " >/dev/null 2>&1")),
                      0);
  BOOST_REQUIRE_EQUAL(Shell(Chromium("--window-size=1200,1600 --screenshot=" + blank.string() + " file://" +
                                     (out.parent_path() / "concord_test_blank.html").string() + " >/dev/null 2>&1")),
                      0);
  BOOST_REQUIRE(fs::exists(shot));
  BOOST_REQUIRE(fs::exists(blank));
  BOOST_TEST(fs::file_size(shot) > 20 * fs::file_size(blank), fs::file_size(shot) << " vs blank " << fs::file_size(blank));
}
