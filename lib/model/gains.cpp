#include "lib/model/gains.h"

#include <sstream>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "lib/scenario/limits.h"
#include "lib/scenario/yaml_reader.h"

namespace concord {

Eigen::MatrixXd GainK(const Eigen::MatrixXd& P, const Eigen::MatrixXd& B, const std::string& convention) {
  if (convention == "inverse") return -B.transpose() * P.inverse();
  return -B.transpose() * P;
}

Eigen::MatrixXd GainGamma(const Eigen::MatrixXd& P, const Eigen::MatrixXd& B,
                          const std::string& convention) {
  if (convention == "inverse") {
    const Eigen::MatrixXd Pi = P.inverse();
    return Pi * B * B.transpose() * Pi;
  }
  return P * B * B.transpose() * P;
}

namespace {

// Every entry within the magnitudes the closed loop can multiply (lib/scenario/limits.h).
Eigen::MatrixXd BoundedMatrix(YamlReader& r, const std::string& key) {
  Eigen::MatrixXd M = r.Matrix(key, -1, -1);
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      if (const std::string what = MagnitudeProblem(M(i, j)); !what.empty())
        r.Fail(key, fmt::format("entry ({}, {}): {}", i + 1, j + 1, what));
  return M;
}

}  // namespace

GainSet LoadGains(const std::string& path) {
  auto source = std::make_shared<YamlSource>();
  source->file = path;
  YamlReader top(LoadYamlFile(path), source, "");
  GainSet set;
  set.source = path;
  ReadSchemaVersion(top, "concord.gains", 1);
  top.String("source", "");
  top.String("note", "");
  set.convention = top.Choice("convention", "paper", {"paper", "inverse"});
  if (!top.Has("robots")) top.Fail("robots", "required map of robot id -> {P, K, Gamma} is missing");
  YamlReader robots = top.Map("robots");
  for (const auto& key : robots.Keys()) {
    const int id = ParseRobotId(key);
    if (id < 1) robots.Fail(key, "robot ids are integers 1..N (written without sign or leading zero)");
    YamlReader r = robots.Map(key);
    AgentGains g;
    g.P = BoundedMatrix(r, "P");
    if (g.P.rows() != g.P.cols())
      r.Fail("P", fmt::format("expected a square matrix, found {}x{}", g.P.rows(), g.P.cols()));
    // Sizes against the robot are checked by CompleteGains, P first.
    if (r.Has("K")) g.K_file = BoundedMatrix(r, "K");
    if (r.Has("Gamma")) g.Gamma_file = BoundedMatrix(r, "Gamma");
    if (r.Has("Q")) g.Q = BoundedMatrix(r, "Q");
    r.Finish();
    set.robots[id] = std::move(g);
  }
  robots.Finish();
  top.Finish();
  return set;
}

void CompleteGains(GainSet& gains, const std::map<int, Agent>& agents, const std::string& from) {
  const std::string file = gains.source.empty() ? "gains" : gains.source;
  for (const auto& entry : agents) {
    // Not a structured binding: the lambda below uses the id, which clang 14 (the fuzz build)
    // cannot capture from one.
    const int id = entry.first;
    const Agent& agent = entry.second;
    auto it = gains.robots.find(id);
    if (it == gains.robots.end())
      throw InputError(file, fmt::format("robots.{}", id),
                       fmt::format("no gains for robot {} (the scenario has robots 1..{})", id,
                                   agents.rbegin()->first));
    AgentGains& g = it->second;
    const int n = agent.n(), m = agent.m();
    if (g.P.rows() != n || g.P.cols() != n)
      throw InputError(file, fmt::format("robots.{}.P", id),
                       fmt::format("robot {} has {} states: expected a {}x{} P, found {}x{}", id, n, n,
                                   n, g.P.rows(), g.P.cols()));
    auto check = [&](const Eigen::MatrixXd& M, const char* name, int rows, int cols) {
      if (M.size() && (M.rows() != rows || M.cols() != cols))
        throw InputError(file, fmt::format("robots.{}.{}", id, name),
                         fmt::format("robot {} has {} states and {} inputs: expected a {}x{} {}, found {}x{}", id, n, m,
                                     rows, cols, name, M.rows(), M.cols()));
    };
    check(g.K_file, "K", m, n);
    check(g.Gamma_file, "Gamma", n, n);
    check(g.Q, "Q", n, n);
    if (gains.convention == "inverse" && std::abs(g.P.determinant()) < 1e-300)
      throw InputError(file, fmt::format("robots.{}.P", id), "singular P with the inverse convention");
    if (from == "file") {
      if (g.K_file.size() == 0 || g.Gamma_file.size() == 0)
        throw InputError(file, fmt::format("robots.{}", id),
                         "law.gains_from=file needs K and Gamma for every robot");
      if (g.K_file.rows() != m)
        throw InputError(file, fmt::format("robots.{}.K", id),
                         fmt::format("expected a {}x{} K, found {}x{}", m, n, g.K_file.rows(), g.K_file.cols()));
      g.K = g.K_file;
      g.Gamma = g.Gamma_file;
    } else {
      g.K = GainK(g.P, agent.B, gains.convention);
      g.Gamma = GainGamma(g.P, agent.B, gains.convention);
    }
  }
  for (const auto& [id, g] : gains.robots)
    if (!agents.count(id))
      throw InputError(file, fmt::format("robots.{}", id),
                       fmt::format("gains for robot {}, but the scenario has robots 1..{}", id,
                                   agents.empty() ? 0 : agents.rbegin()->first));
}

}  // namespace concord

namespace concord {

namespace {

std::string MatrixText(const Eigen::MatrixXd& M, int indent) {
  std::string out = "[";
  for (int i = 0; i < M.rows(); ++i) {
    if (i) out += ",\n" + std::string(indent + 1, ' ');
    out += "[";
    for (int j = 0; j < M.cols(); ++j) out += fmt::format("{}{}", j ? ", " : "", M(i, j) + 0.0);  // no -0
    out += "]";
  }
  return out + "]";
}

}  // namespace

std::string GainsToYaml(const GainSet& gains, const std::string& header, const std::map<int, std::string>& notes) {
  std::string out;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) out += "# " + line + "\n";
  out += "schema: concord.gains/1\n";
  out += fmt::format("convention: {}\n", gains.convention);
  out += "robots:\n";
  for (const auto& [id, g] : gains.robots) {
    auto it = notes.find(id);
    if (it != notes.end()) out += "  # " + it->second + "\n";
    out += fmt::format("  {}:\n", id);
    out += "    P: " + MatrixText(g.P, 7) + "\n";
    if (g.K.size()) out += "    K: " + MatrixText(g.K, 7) + "\n";
    if (g.Gamma.size()) out += "    Gamma: " + MatrixText(g.Gamma, 11) + "\n";
    if (g.Q.size()) out += "    Q: " + MatrixText(g.Q, 7) + "\n";
  }
  return out;
}

}  // namespace concord
