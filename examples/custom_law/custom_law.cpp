// A control law defined outside concord: the fixed-gain consensus law u_i = k K_i eta_i, with k
// read from the scenario's law section (law.k, default 1). It registers the law, loads a scenario
// with law.name set to it, simulates the closed loop and writes the metrics.json that
// `concord simulate` writes.
//
//   custom_law SCENARIO METRICS_JSON [KEY=VALUE ...]     e.g. custom_law scenario.yaml m.json law.k=2
//
// Exit codes as concord's: 0 done, 1 the simulation stopped early, 2 bad input, 3 internal error.
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lib/laws/registry.h"
#include "lib/network/simulation.h"
#include "lib/scenario/scenario.h"
#include "lib/scenario/schema.h"
#include "solvers/common/errors.h"
#include "studies/common/common.h"

namespace {

// The law's keys under `law:`, their defaults and their checks, declared once: reading, the
// resolved YAML, the JSON in outputs and the unknown-key messages all come from this.
struct FixedGainOptions {
  double k = 1.0;
  void Serialize(concord::Archive& a) { a.Number("k", k, concord::Positive()); }
};

class FixedGainLaw final : public concord::ControlLaw {
 public:
  FixedGainLaw(const FixedGainOptions& own, const concord::LawOptions& all, int /*n*/, int /*m*/)
      : k_(own.k), gains_from_(all.gains_from) {}

  std::string name() const override { return "fixed_gain"; }
  std::vector<concord::AdaptiveState> AdaptiveStates() const override { return {}; }  // no adaptation
  void InitialAdaptive(int, double*) const override {}

  void Evaluate(const concord::RobotContext& ctx, const double*, double* u_out, double*) override {
    Eigen::Map<const Eigen::VectorXd> eta(ctx.eta, ctx.agent->n());
    Eigen::Map<Eigen::VectorXd> u(u_out, ctx.agent->m());
    u.noalias() = ctx.gains->K * eta;  // as the built-in `none` law, then scaled: k = 1 is `none`
    u *= k_;
  }

  // du/deta = k K, constant: implicit integrators with sparse solvers (klu) can use it.
  bool HasJacobian() const override { return true; }
  void JacobianStructure(const concord::RobotContext& ctx, concord::LawJacobian& mask) const override {
    mask.du_deta = concord::Structure(k_ * ctx.gains->K);
  }
  void Jacobian(const concord::RobotContext& ctx, const double*, concord::LawJacobian& J) override {
    J.du_deta = k_ * ctx.gains->K;
  }

  std::vector<std::pair<std::string, std::string>> Readings() const override {
    return {{"law.k", fmt::format("{}", k_)}, {"law.gains_from", gains_from_}};
  }

 private:
  double k_;
  std::string gains_from_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: custom_law SCENARIO METRICS_JSON [KEY=VALUE ...]\n";
    return 2;
  }
  try {
    // Before any scenario is read: law.name and the law.* keys are checked against the registry.
    concord::Laws().Add(concord::MakeLawPlugin<FixedGainLaw, FixedGainOptions>(
        "fixed_gain", "fixed-gain consensus: u = k K eta (law.k)"));

    std::vector<std::string> sets{"law.name=fixed_gain"};
    for (int i = 3; i < argc; ++i) sets.emplace_back(argv[i]);
    const concord::Scenario scenario = concord::LoadScenario(argv[1], sets);
    for (const auto& w : scenario.warnings) std::cerr << "custom_law: warning: " << w << "\n";

    const concord::SimulationResult result = concord::Simulate(scenario);
    std::ofstream(argv[2]) << concord::MetricsJson(scenario, result).dump(2) << "\n";

    std::cout << fmt::format("custom_law: law {} (k = {}), {} at t = {}\n", scenario.law.name,
                             scenario.law.Of<FixedGainOptions>("fixed_gain").k,
                             concord::ode::ToString(result.integration.status), result.integration.t_reached);
    for (const auto& m : result.robots)
      std::cout << fmt::format("  robot {}: ISE {:.6g}, IAE {:.6g}, energy {:.6g}\n", m.id, m.ise, m.iae, m.energy);
    return result.ok() ? 0 : 1;
  } catch (const std::exception& e) {
    const int code = concord::ExitCode(e);
    std::cerr << (code == 2 ? "custom_law: error: " : "custom_law: internal error: ") << e.what() << "\n";
    return code;
  }
}
