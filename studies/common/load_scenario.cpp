#include "studies/common/load_scenario.h"

#include <cstring>
#include <map>
#include <mutex>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "studies/common/common.h"
#include "studies/common/output_dir.h"
#include "synthesis/request.h"
#include "synthesis/synthesis.h"

namespace concord {

namespace {

struct Cache {
  std::mutex mutex;
  std::map<std::string, synthesis::AgentResult> answers;
  SynthesisCacheStats stats;
};

Cache& TheCache() {
  static Cache* cache = new Cache;  // never destroyed: outlives static teardown
  return *cache;
}

void AppendBytes(std::string& key, const Eigen::MatrixXd& M) {
  const long rows = M.rows(), cols = M.cols();
  key.append(reinterpret_cast<const char*>(&rows), sizeof rows);
  key.append(reinterpret_cast<const char*>(&cols), sizeof cols);
  key.append(reinterpret_cast<const char*>(M.data()), sizeof(double) * M.size());
}

// The request and the agent's matrices, bit for bit: equal keys give equal answers.
std::string CacheKey(const GainsSynthesis& g, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  std::string key = fmt::format("{}|{}|{:a}|{:a}|{}|{}|", g.form, g.objective, g.qmin, g.epsilon,
                                g.backend, g.algorithm);
  AppendBytes(key, A);
  AppendBytes(key, B);
  return key;
}

synthesis::AgentResult Solve(const std::string& key, int id, const Agent& a, const synthesis::SynthOptions& so) {
  Cache& c = TheCache();
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    auto it = c.answers.find(key);
    if (it != c.answers.end()) {
      ++c.stats.hits;
      return it->second;
    }
  }
  // Solved outside the lock: another thread may solve the same agent meanwhile, with the same answer.
  synthesis::AgentResult r = synthesis::SynthesizeAgent(id, a.A, a.B, so);
  std::lock_guard<std::mutex> lock(c.mutex);
  ++c.stats.solves;
  c.answers.emplace(key, r);
  return r;
}

// The request checked once; a refusal names the key as the file (or --set) wrote it.
synthesis::SynthOptions Resolve(const GainsSynthesis& g) {
  const std::string section = "gains.synthesise";
  try {
    return synthesis::ResolveRequest({g.form, g.objective, g.qmin, g.epsilon, false, g.backend, g.algorithm, "paper"},
                                     {"@", section})
        .options;
  } catch (const InputError& e) {
    const std::string field = e.field();
    const std::string key = field.rfind(section + ".", 0) == 0 ? field.substr(section.size() + 1) : field;
    const std::string prefix = "@: " + field + ": ";
    std::string what = e.what();
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    // The flags' messages name the value in their source ("--backend nope"); a file's must say it
    // (a name always: 'min-trac' is inside "min-trace"; a number when the message lacks it).
    const std::map<std::string, std::string> names = {
        {"form", g.form}, {"objective", g.objective}, {"backend", g.backend}, {"algorithm", g.algorithm}};
    const std::map<std::string, std::string> numbers = {{"qmin", fmt::format("{}", g.qmin)},
                                                        {"epsilon", fmt::format("{}", g.epsilon)}};
    if (auto n = names.find(key); n != names.end()) what = fmt::format("'{}': {}", n->second, what);
    if (auto n = numbers.find(key); n != numbers.end() && what.find(n->second) == std::string::npos)
      what = fmt::format("'{}': {}", n->second, what);
    auto it = g.where_by_key.find(key);
    throw InputError(it == g.where_by_key.end() ? g.where : it->second, field, what);
  }
}

}  // namespace

void SynthesiseScenarioGains(Scenario& s) {
  if (!s.gains_synthesis || s.gains_synthesis->resolved) return;
  const GainsSynthesis& g = *s.gains_synthesis;
  const synthesis::SynthOptions so = Resolve(g);
  GainSet gains;
  gains.source = "";
  gains.convention = "paper";
  for (const auto& [id, a] : s.robots) {
    const synthesis::AgentResult r = Solve(CacheKey(g, a.A, a.B), id, a, so);
    if (!synthesis::Usable(r))
      throw InputError(g.where, "gains.synthesise",
                       fmt::format("robot {}: synthesis {} {} by {}: {}{}", id, g.form, g.objective, r.backend,
                                   r.status, r.message.empty() ? "" : " (" + r.message + ")"));
    AgentGains& out = gains.robots[id];
    out.P = r.P;
    out.K_file = r.K;
    out.Gamma_file = r.Gamma;
    out.Q = r.Q;
  }
  CompleteGains(gains, s.robots, s.law.gains_from);
  s.gains = std::move(gains);
  s.gains_synthesis->resolved = true;
}

Scenario LoadCommandScenario(const std::string& path, const std::vector<std::string>& sets,
                             const std::string& gains_override, bool gains_optional) {
  return LoadCommandScenario(path, sets, LoadOptions{gains_override, gains_optional});
}

Scenario LoadCommandScenario(const std::string& path, const std::vector<std::string>& sets,
                             const LoadOptions& options) {
  Scenario s = LoadScenario(path, sets, options);
  if (!options.gains_optional) SynthesiseScenarioGains(s);
  return s;
}

Scenario ParseCommandScenario(const YAML::Node& root, const std::string& file, const std::vector<std::string>& sets,
                              const LoadOptions& options) {
  Scenario s = ParseScenario(root, file, sets, options);
  SynthesiseScenarioGains(s);
  return s;
}

namespace {

// gains.family: the gains drawn, each robot's design named above it.
void WriteDrawnGains(const std::filesystem::path& dir, const Scenario& s) {
  const GainsFamily& f = *s.gains_family;
  std::map<int, std::string> notes;
  for (const auto& [id, g] : s.gains.robots) {
    const int k = f.drawn.at(id - 1);
    notes[id] = fmt::format("design {} (robots.{} of the family file)", k + 1, f.design_ids[k]);
  }
  const std::string perturbed =
      f.perturb_relative ? fmt::format("K perturbed: each entry times 1 + {} (2u - 1), seed {}; P and Gamma as drawn.\n"
                                       "K is not -B^T P: read this file back with law.gains_from: file.",
                                       *f.perturb_relative, f.perturb_seed)
                         : fmt::format("K and Gamma {} under convention '{}'.",
                                       s.law.gains_from == "file" ? "as the designs give them"
                                                                  : "computed from P and each robot's B",
                                       s.gains.convention);
  WriteText(dir / "gains.yaml",
            GainsToYaml(s.gains,
                        fmt::format("Gains drawn from a family (gains.family) when the scenario was loaded, concord {}:\n"
                                    "{} designs of {}, draw {}{}.\n{}",
                                    ConcordVersion(), f.design_ids.size(), f.file, ToString(f.draw),
                                    f.draw == FamilyDraw::kSeeded ? fmt::format(", seed {}", f.seed) : "", perturbed),
                        notes));
}

}  // namespace

void WriteDesignedGains(const std::filesystem::path& dir, const Scenario& s) {
  if (s.gains_family) return WriteDrawnGains(dir, s);
  if (!s.gains_synthesis || !s.gains_synthesis->resolved) return;
  const GainsSynthesis& g = *s.gains_synthesis;
  WriteText(dir / "gains.yaml",
            GainsToYaml(s.gains, fmt::format("Gains designed when the scenario was loaded (gains.synthesise), concord {}:\n"
                                             "form {}, objective {}, qmin {}, backend {}; identical agents share one "
                                             "solve.\nK = -B^T P and Gamma = P B B^T P under convention 'paper'.",
                                             ConcordVersion(), g.form, g.objective, g.qmin, g.backend)));
}

SynthesisCacheStats GainsCacheStats() {
  Cache& c = TheCache();
  std::lock_guard<std::mutex> lock(c.mutex);
  return c.stats;
}

}  // namespace concord
