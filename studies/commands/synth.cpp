// concord synth: P_i, K_i, Gamma_i per robot by optimisation, certified, written as a gains file.
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "lib/scenario/scenario.h"
#include "solvers/linalg/certificates.h"
#include "solvers/nlp/solver.h"
#include "studies/commands/commands.h"
#include "studies/common/common.h"
#include "studies/common/output_dir.h"
#include "synthesis/network_r.h"
#include "synthesis/synthesis.h"

namespace concord {

namespace {

using synthesis::AgentResult;
using synthesis::SynthOptions;

nlohmann::json Mat(const Eigen::MatrixXd& M) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    a.push_back(row);
  }
  return a;
}

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(v > 0 ? "inf" : "-inf"); }

nlohmann::json ResultJson(const AgentResult& r) {
  const auto& c = r.certificate;
  nlohmann::json ev = nlohmann::json::array();
  for (int k = 0; k < c.p_eigenvalues.size(); ++k) ev.push_back(c.p_eigenvalues(k));
  return {{"robot", r.robot},
          {"status", r.status},
          {"backend", r.backend},
          {"objective", r.options.objective},
          {"objective_value", Num(r.objective)},
          {"supremum_qmin", r.supremum ? Num(*r.supremum) : nlohmann::json(nullptr)},
          {"evidence", r.evidence},
          {"message", r.message},
          {"certificate",
           {{"passed", c.passed},
            {"reason", c.reason},
            {"P_eigenvalues", ev},
            {"P_asymmetry", c.p_asymmetry},
            {"condition_max_eigenvalue", c.condition_max_eig},
            {"qmin_admitted", c.qmin_admitted},
            {"convergence_rate", c.rate},
            {"trace_P", c.trace},
            {"cond_P", Num(c.cond)},
            {"closed_loop_abscissa", std::isnan(c.closed_loop_abscissa) ? nlohmann::json(nullptr) : Num(c.closed_loop_abscissa)},
            {"riccati_residual", c.riccati_residual >= 0 ? nlohmann::json(c.riccati_residual) : nlohmann::json(nullptr)}}},
          {"P", r.P.size() ? Mat(r.P) : nlohmann::json(nullptr)},
          {"K", r.K.size() ? Mat(r.K) : nlohmann::json(nullptr)},
          {"Gamma", r.Gamma.size() ? Mat(r.Gamma) : nlohmann::json(nullptr)},
          {"Q", r.Q.size() ? Mat(r.Q) : nlohmann::json(nullptr)},
          {"iterations", r.iterations},
          // > 1: the axes decouple exactly and one block of size n / axis_copies was solved.
          {"axis_copies", r.axis_copies},
          {"solved_as", r.axis_copies > 1 ? fmt::format("{} copies of a {}x{} block", r.axis_copies,
                                                        r.P.rows() / r.axis_copies, r.P.rows() / r.axis_copies)
                                          : std::string("full problem")},
          {"solver_status", r.solver_status},
          {"wall_time_s", r.wall_time_s}};
}

}  // namespace

int RunSynth(const SynthCommandOptions& o) {
  const Scenario s = LoadScenario(o.scenario, o.sets);
  // Validate the request before any output exists.
  auto bad = [](const std::string& flag, const std::string& what) { throw InputError(flag, "", what); };
  if (o.form != "form8" && o.form != "proof") bad("--form " + o.form, "expected form8 or proof");
  bool known = false;
  for (const auto& name : synthesis::ObjectiveNames()) known |= name == o.objective;
  if (!known) bad("--objective " + o.objective, "expected feasible, max-qmin, max-rate, min-trace or min-cond");
  if (!(o.qmin > 0) || !std::isfinite(o.qmin)) bad("--qmin", fmt::format("expected a positive number, found {}", o.qmin));
  if (!(o.epsilon > 0) || !std::isfinite(o.epsilon)) bad("--epsilon", fmt::format("expected a positive number, found {}", o.epsilon));
  if (o.gain_convention != "paper" && o.gain_convention != "inverse") bad("--gain-convention " + o.gain_convention, "expected paper or inverse");
  if (o.backend == "nlopt" || o.backend == "all") {
    bool ok = false;
    for (const auto& a : nlp::NloptAlgorithmNames()) ok |= a == o.algorithm;
    if (!ok) bad("--algorithm " + o.algorithm, "expected slsqp, mma or cobyla");
    if (o.algorithm == "mma")
      bad("--algorithm mma", "MMA takes no equality constraints (the Cholesky-slack form of the matrix inequalities) "
                             "and their eigenvalue form is not smooth: use slsqp, or ipopt");
  }
  std::vector<std::string> backends;
  // Supports() tells NLopt's algorithms apart (COBYLA takes fewer objectives).
  auto key = [&](const std::string& b) { return b == "nlopt" ? "nlopt/" + o.algorithm : b; };
  if (o.backend == "all") {
    for (const auto& b : synthesis::BackendNames())
      if (synthesis::Supports(key(b), o.form, o.objective)) backends.push_back(b);
  } else {
    bool ok = false;
    for (const auto& b : synthesis::BackendNames()) ok |= b == o.backend;
    if (!ok) bad("--backend " + o.backend, "expected ipopt, nlopt, care or all");
    if (!synthesis::Supports(key(o.backend), o.form, o.objective))
      bad("--backend " + o.backend, fmt::format("the {} backend cannot solve objective {} of form {}{}", key(o.backend),
                                               o.objective, o.form, o.backend == "care" ? " (care: form proof; feasible, min-trace, max-qmin)"
                                               : key(o.backend) == "nlopt/cobyla" ? synthesis::CobylaScope() : synthesis::SlsqpScope()));
    backends.push_back(o.backend);
  }
  for (const auto& b : backends) {
    if (b == "care") continue;
    try {
      auto solver = nlp::MakeSolver(b);
      if (!solver->enabled()) bad("--backend " + b, "this backend is not usable in this build");
    } catch (const std::invalid_argument& e) {
      bad("--backend " + b, e.what());
    }
  }
  std::vector<int> robots = o.robots;
  if (robots.empty())
    for (const auto& [id, a] : s.robots) robots.push_back(id);
  for (int id : robots) {
    if (!s.robots.count(id)) bad(fmt::format("--robots {}", id), fmt::format("the scenario has robots 1..{}", s.followers()));
    const Agent& a = s.robots.at(id);
    const auto ctrb = linalg::ControllabilityRank(a.A, a.B);
    if (!ctrb.full_rank) {
      std::string modes;
      for (int k = 0; k < ctrb.uncontrollable_eigenvalues.size(); ++k)
        modes += fmt::format("{}{:.6g}{:+.6g}i", k ? ", " : "", ctrb.uncontrollable_eigenvalues(k).real(),
                             ctrb.uncontrollable_eigenvalues(k).imag());
      throw InputError(o.scenario, fmt::format("robots.{}", id),
                       fmt::format("(A, B) of robot {} is not controllable (Assumption 2): the controllability matrix "
                                   "has rank {} < {}; uncontrollable modes {}", id, ctrb.rank, ctrb.n, modes));
    }
    const auto stab = linalg::IsStabilisable(a.A, a.B);
    if (stab.verdict != linalg::StabilisabilityVerdict::kStabilisable)
      throw InputError(o.scenario, fmt::format("robots.{}", id),
                       fmt::format("(A, B) of robot {} is not stabilisable: {}", id, stab.message));
  }
  OutputDir out(o.out, o.force);

  SynthOptions so;
  so.form = o.form;
  so.objective = o.objective;
  so.qmin = o.qmin;
  so.epsilon = o.epsilon;
  so.normalise = o.normalise;
  so.algorithm = o.algorithm;
  so.gain_convention = o.gain_convention;

  GainSet gains = s.gains;  // robots not synthesised keep the scenario's gains
  gains.convention = o.gain_convention;
  std::map<int, std::string> notes;
  for (const auto& [id, g] : gains.robots) notes[id] = "from the scenario's gains file " + s.gains_file;
  nlohmann::json robots_json = nlohmann::json::array();
  int failed = 0;
  std::cout << fmt::format("synth: form {}, objective {}{}, backend {}\n", o.form, o.objective,
                           o.objective == "max-qmin" ? "" : fmt::format(" (qmin {})", o.qmin), o.backend);
  for (int id : robots) {
    const Agent& a = s.robots.at(id);
    std::vector<AgentResult> results;
    for (const auto& b : backends) {
      so.backend = b;
      results.push_back(synthesis::SynthesizeAgent(id, a.A, a.B, so));
    }
    const AgentResult& main = results.front();
    nlohmann::json rj = ResultJson(main);
    if (results.size() > 1) {
      nlohmann::json cmp = nlohmann::json::array();
      for (const auto& r : results) {
        const double d = std::abs(r.objective - main.objective) / std::max(std::abs(main.objective), 1e-300);
        cmp.push_back({{"backend", r.backend}, {"status", r.status}, {"objective_value", Num(r.objective)},
                       {"relative_difference", std::isfinite(d) ? nlohmann::json(d) : nlohmann::json(nullptr)},
                       {"certificate_passed", r.certificate.passed}});
      }
      rj["backends"] = cmp;
    }
    robots_json.push_back(rj);
    const bool usable = main.certificate.passed && (main.status == "optimal" || main.status == "feasible");
    if (usable) {
      AgentGains g;
      g.P = main.P;
      g.K = main.K;
      g.Gamma = main.Gamma;
      g.Q = main.Q;
      gains.robots[id] = g;
      notes[id] = fmt::format("synthesised: {} {} by {}, {}", o.form, o.objective, main.backend, main.status);
    } else {
      notes[id] = fmt::format("synthesis {} ({}); kept the scenario's gains", main.status, main.backend);
    }
    if (main.status == "failed") ++failed;
    std::string line = fmt::format("  robot {}: {:<10} {:<12} objective {:<14.9g}", id, main.status, main.backend, main.objective);
    line += fmt::format(" lambda(P) [{:.4g}, {:.4g}]", main.certificate.p_eigenvalues.size() ? main.certificate.p_eigenvalues(0) : NAN,
                        main.certificate.p_eigenvalues.size() ? main.certificate.p_eigenvalues.maxCoeff() : NAN);
    if (main.supremum) line += fmt::format(" sup lambda_min(Q) {:.9g}", *main.supremum);
    for (std::size_t k = 1; k < results.size(); ++k)
      line += fmt::format("  | {} {} {:.9g}", results[k].backend, results[k].status, results[k].objective);
    std::cout << line << "\n";
  }
  nlohmann::json network = nlohmann::json::array();
  for (const std::string reading : {"eigenvalues", "symmetric_part"}) {
    const auto rr = synthesis::MinimalR(s.graph, reading);
    network.push_back({{"reading", reading}, {"r_min", rr.r ? nlohmann::json(*rr.r) : nlohmann::json(nullptr)},
                       {"lambda", rr.lambda}, {"detail", rr.detail}, {"scenario_r", s.law.Robots("r").all}});
    std::cout << fmt::format("  network: r (L + G) >= I, {} reading: {}\n", reading, rr.detail);
  }
  const nlohmann::json doc = {
      {"schema", "concord.synth/1"},
      {"options",
       {{"form", o.form}, {"objective", o.objective}, {"qmin", o.qmin}, {"epsilon", o.epsilon},
        {"normalise", o.normalise}, {"backend", o.backend}, {"algorithm", o.algorithm},
        {"gain_convention", o.gain_convention}, {"robots", robots}}},
      {"robots", robots_json},
      {"network", network},
      {"scenario", ToJson(s)},
      {"overrides", o.sets},
      {"versions", VersionsJson()}};
  WriteText(out / "synth.json", doc.dump(2) + "\n");
  WriteText(out / "gains.yaml",
            GainsToYaml(gains, fmt::format("Gains written by concord synth {}: form {}, objective {}, backend {}.\n"
                                           "K = -B^T P and Gamma = P B B^T P under convention '{}' (inverse: with P^-1).",
                                           ConcordVersion(), o.form, o.objective, o.backend, o.gain_convention),
                        notes));
  out.Commit();
  std::cout << "outputs: " << out.final_path().string() << "\n";
  return failed ? 1 : 0;
}

}  // namespace concord
