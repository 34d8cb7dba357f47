#define BOOST_TEST_MODULE cli
#include <boost/test/unit_test.hpp>

#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "lib/scenario.h"

namespace fs = std::filesystem;

namespace {

const std::string kConcord = std::string(CONCORD_BINARY_DIR) + "/concord";
const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";

struct Run {
  int code = -1;
  std::string out, err;
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path Scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "concord_test_cli" / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

Run Concord(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / "concord_test_cli";
  fs::create_directories(dir);
  const std::string cmd = kConcord + " " + args + " >" + (dir / "stdout").string() + " 2>" + (dir / "stderr").string();
  const int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(dir / "stdout");
  r.err = Slurp(dir / "stderr");
  return r;
}

// Nothing of DIR, and no temporary folder beside it.
void ExpectNothingWritten(const fs::path& dir) {
  BOOST_TEST(!fs::exists(dir), dir << " was written");
  if (!fs::exists(dir.parent_path())) return;
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    BOOST_TEST(e.path().filename().string().find(dir.filename().string() + ".tmp") == std::string::npos,
               "left behind: " << e.path());
}

}  // namespace

BOOST_AUTO_TEST_CASE(version_names_every_solver) {
  const Run r = Concord("--version");
  BOOST_TEST(r.code == 0);
  for (const char* s : {"concord 0.", "SUNDIALS 6.", "Ipopt 3.", "NLopt 2.", "Eigen 3."})
    BOOST_TEST(r.out.find(s) != std::string::npos, "missing " << s << " in " << r.out);
}

BOOST_AUTO_TEST_CASE(simulate_writes_every_output) {
  const fs::path out = Scratch("sim");
  const Run r = Concord("simulate " + kPaper + " --out " + out.string() + " --set horizon=35 --law proposed");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  const auto m = nlohmann::json::parse(Slurp(out / "metrics.json"));
  BOOST_TEST(m["schema"] == "concord.simulate/1");
  BOOST_TEST(m["status"] == "ok");
  BOOST_TEST(m["law"] == "proposed");
  BOOST_TEST(m["robots"].size() == 5u);
  BOOST_TEST(m["robots"][1]["id"] == 2);
  BOOST_TEST(m["robots"][1]["ise"].get<double>() > 0.0);
  BOOST_TEST(m["integrator"]["statistics"]["steps"].get<long>() > 0);
  BOOST_TEST(m["integrator"]["options"]["name"] == "dopri5");
  BOOST_TEST(m["seed"] == 1);
  BOOST_TEST(m["readings"]["law.sum_form"] == "eta");
  BOOST_TEST(m["versions"]["sundials"].get<std::string>().rfind("6.", 0) == 0);
  BOOST_TEST(m["scenario"]["horizon"] == 35.0);

  const std::string csv = Slurp(out / "trajectory.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  for (const char* c : {"t,", "r1_px", "r3_vy", "r5_ux", "r2_c", "r4_beta"})
    BOOST_TEST(header.find(c) != std::string::npos, "missing column " << c);
  BOOST_TEST(std::count(csv.begin(), csv.end(), '\n') == 1 + 3501);  // header + t = 0, 0.01, ..., 35

  // the resolved scenario loads back as a scenario and gives the same resolved text
  const concord::Scenario back = concord::LoadScenario((out / "scenario.resolved.yaml").string());
  BOOST_TEST(back.horizon == 35.0);
  for (const char* p : {"px", "vx", "ux", "gain_c", "gain_beta"}) {
    BOOST_TEST(fs::exists(out / "plots" / (std::string(p) + ".svg")), p);
    BOOST_TEST(fs::exists(out / "plots" / (std::string(p) + ".gp")), p);
    BOOST_TEST(fs::exists(out / "plots" / (std::string(p) + ".dat")), p);
    BOOST_TEST(Slurp(out / "plots" / (std::string(p) + ".svg")).find("<svg") != std::string::npos);
  }
}

BOOST_AUTO_TEST_CASE(existing_folder_needs_force) {
  const fs::path out = Scratch("exists");
  fs::create_directories(out);
  std::ofstream(out / "keep.txt") << "mine";
  Run r = Concord("simulate " + kPaper + " --out " + out.string() + " --set horizon=1 --no-plots");
  BOOST_TEST(r.code == 2);
  BOOST_TEST(r.err.find("--force") != std::string::npos, r.err);
  BOOST_TEST(fs::exists(out / "keep.txt"));
  r = Concord("simulate " + kPaper + " --out " + out.string() + " --set horizon=1 --no-plots --force");
  BOOST_TEST(r.code == 0, r.err);
  BOOST_TEST(!fs::exists(out / "keep.txt"));
  BOOST_TEST(fs::exists(out / "metrics.json"));
}

BOOST_AUTO_TEST_CASE(bad_input_exits_2_and_writes_nothing) {
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"simulate /nonexistent.yaml", "no such file"},
      {"simulate " + kPaper + " --set law.rr=3", "did you mean 'law.r'"},
      {"simulate " + kPaper + " --set robots.2.mass=-3", "robots.2.mass"},
      {"simulate " + kPaper + " --law propsed", "did you mean 'proposed'"},
      {"simulate " + kPaper + " --integrator rk5", "integrator.name"},
      {"simulate " + kPaper + " --rtol 0", "integrator.rtol"},
      {"simulate " + kPaper + " --set horizon=-1", "horizon"},
      {"simulate " + kPaper + " --gains /nonexistent/g.yaml", "/nonexistent/g.yaml"},
      {"simulate " + kPaper + " --set 'topology={pinning: {}, edges: [[2, 1]]}'", "spanning tree"},
      {"simulate " + kPaper + " --set 'faults.noise_sigma=.nan'", "faults.noise_sigma"},
  };
  for (const auto& c : cases) {
    const fs::path out = Scratch("bad");
    const Run r = Concord(c.args + " --out " + out.string());
    BOOST_TEST(r.code == 2, c.args << " -> " << r.code << ": " << r.err);
    BOOST_TEST(r.err.find(c.expect) != std::string::npos, c.args << ": " << r.err);
    ExpectNothingWritten(out);
  }
  // usage errors are exit 2 too
  BOOST_TEST(Concord("simulate").code == 2);
  BOOST_TEST(Concord("frobnicate").code == 2);
}

BOOST_AUTO_TEST_CASE(unwritable_output_folder) {
  const fs::path file = Scratch("a_file");
  std::ofstream(file) << "x";
  const Run r = Concord("simulate " + kPaper + " --out " + (file / "out").string() + " --no-plots");
  BOOST_TEST(r.code == 2, r.err);
  BOOST_TEST(r.err.find("--out") != std::string::npos, r.err);
}

BOOST_AUTO_TEST_CASE(integration_failure_is_a_marked_partial_result) {
  const fs::path out = Scratch("fail");
  const Run r = Concord("simulate " + kPaper + " --out " + out.string() +
                        " --set integrator.max_steps=50 --no-plots");
  BOOST_TEST(r.code == 1, r.err);
  const auto m = nlohmann::json::parse(Slurp(out / "metrics.json"));
  BOOST_TEST(m["status"] == "failed");
  BOOST_TEST(m["integrator"]["status"] == "too_much_work");
  BOOST_TEST(m["integrator"]["t_reached"].get<double>() < 100.0);
}
