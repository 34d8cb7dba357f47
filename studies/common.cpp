#include "studies/common.h"

#include <cmath>

#include "solvers/versions.h"

namespace concord {

std::string ConcordVersion() { return CONCORD_VERSION; }
std::string SourceDir() { return CONCORD_SOURCE_DIR; }

nlohmann::json VersionsJson() {
  const SolverVersions v = GetSolverVersions();
  return {{"concord", ConcordVersion()}, {"sundials", v.sundials}, {"ipopt", v.ipopt},
          {"nlopt", v.nlopt}, {"eigen", v.eigen}};
}

nlohmann::json YamlToJson(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return nullptr;
  if (node.IsSequence()) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& e : node) a.push_back(YamlToJson(e));
    return a;
  }
  if (node.IsMap()) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& kv : node) o[kv.first.Scalar()] = YamlToJson(kv.second);
    return o;
  }
  const std::string& s = node.Scalar();
  if (s == "true") return true;
  if (s == "false") return false;
  // Integers stay integers (ids, seeds, streams); everything else numeric is a double.
  if (!s.empty() && s.find_first_not_of("0123456789-") == std::string::npos) {
    try {
      std::size_t used = 0;
      const long long v = std::stoll(s, &used);
      if (used == s.size()) return v;
    } catch (const std::exception&) {
    }
    try {
      std::size_t used = 0;
      const unsigned long long v = std::stoull(s, &used);
      if (used == s.size()) return v;
    } catch (const std::exception&) {
    }
  }
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  return s;
}

nlohmann::json IntegrationJson(const ode::IntegrationResult& r) {
  const auto& o = r.options;
  const auto& st = r.stats;
  return {{"status", ode::ToString(r.status)},
          {"message", r.message},
          {"t_reached", r.t_reached},
          {"options",
           {{"name", o.name}, {"rtol", o.rtol}, {"atol", o.atol}, {"step", o.step},
            {"output_dt", o.output_dt}, {"max_steps", o.max_steps}, {"linear_solver", o.linear_solver},
            {"quadrature_error_control", o.quadrature_error_control}, {"max_step", o.max_step}}},
          {"statistics",
           {{"steps", st.steps}, {"rhs_evals", st.rhs_evals}, {"jac_evals", st.jac_evals},
            {"linear_setups", st.linear_setups}, {"error_test_failures", st.error_test_failures},
            {"nonlinear_conv_failures", st.nonlinear_conv_failures}, {"restarts", st.restarts},
            {"wall_time_s", st.wall_time_s}}}};
}

nlohmann::json MetricsJson(const Scenario& s, const SimulationResult& r) {
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& m : r.robots) {
    nlohmann::json conv = nlohmann::json::array();
    for (const auto& c : m.convergence)
      conv.push_back({{"phase_start", c.start}, {"phase_end", c.end},
                      {"time", c.time ? nlohmann::json(*c.time) : nlohmann::json(nullptr)}});
    robots.push_back({{"id", m.id}, {"ise", m.ise}, {"iae", m.iae}, {"ise_position", m.ise_p},
                      {"iae_position", m.iae_p}, {"control_energy", m.energy},
                      {"peak_u", m.peak_u}, {"convergence", conv}});
  }
  nlohmann::json readings = nlohmann::json::object();
  for (const auto& [k, v] : r.readings) readings[k] = v;
  return {{"schema", "concord.simulate/1"},
          {"status", r.ok() ? "ok" : "failed"},
          {"law", s.law.name},
          {"readings", readings},
          {"integrator", IntegrationJson(r.integration)},
          {"seed", s.faults.seed},
          {"metrics_definition",
           {{"ise", "integral over [0, t_reached] of (v_xi - v_x0)^2, integrated with the state"},
            {"iae", "integral of |v_xi - v_x0|"},
            {"ise_position", "integral of (p_xi - p_x0 - d_xi)^2"},
            {"iae_position", "integral of |p_xi - p_x0 - d_xi|"},
            {"control_energy", "integral of ||u_i||^2"},
            {"peak_u", "max of ||u_i|| over accepted integrator steps and output times"},
            {"convergence", "per phase (t = 0 and each fault window close, to the next window "
                            "event): time until |v_xi - v_x0| <= band for good; null: not by the "
                            "phase's end"},
            {"band", s.metrics.band}}},
          {"robots", robots},
          {"warnings", s.warnings},
          {"scenario", YamlToJson(ToYaml(s))},
          {"overrides", s.overrides},
          {"versions", VersionsJson()}};
}

}  // namespace concord
