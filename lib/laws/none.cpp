// No adaptation (the paper's Fig. 5): u_i = K_i eta_i.
#include "lib/laws/registry.h"
#include "lib/scenario/schema.h"

namespace concord {

namespace {

struct NoOptions {
  void Serialize(Archive&) {}
};

class NoAdaptationLaw final : public ControlLaw {
 public:
  NoAdaptationLaw(const NoOptions&, const LawOptions& all, int, int) : gains_from_(all.gains_from) {}
  std::string name() const override { return "none"; }
  std::vector<AdaptiveState> AdaptiveStates() const override { return {}; }
  void InitialAdaptive(int, double*) const override {}
  void Evaluate(const RobotContext& ctx, const double*, double* u_out, double*) override {
    Eigen::Map<const Eigen::VectorXd> eta(ctx.eta, ctx.agent->n());
    Eigen::Map<Eigen::VectorXd> u(u_out, ctx.agent->m());
    u.noalias() = ctx.gains->K * eta;
  }
  // u = K eta: du/deta = K, constant.
  bool HasJacobian() const override { return true; }
  void JacobianStructure(const RobotContext& ctx, LawJacobian& mask) const override {
    mask.du_deta = Structure(ctx.gains->K);
  }
  void Jacobian(const RobotContext& ctx, const double*, LawJacobian& J) override {
    J.du_deta = ctx.gains->K;
  }
  std::vector<std::pair<std::string, std::string>> Readings() const override {
    return {{"law.gains_from", gains_from_}};
  }

 private:
  std::string gains_from_;
};

}  // namespace

LawPlugin NoAdaptationLawPlugin() {
  return MakeLawPlugin<NoAdaptationLaw, NoOptions>("none", "no adaptation (the paper's Fig. 5): u = K eta");
}

}  // namespace concord
