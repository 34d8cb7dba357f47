// No adaptation (the paper's Fig. 5): u_i = K_i eta_i.
#include <memory>
#include <vector>

#include "lib/laws/registry.h"
#include "lib/scenario/schema.h"

namespace concord {

namespace {

struct NoOptions {
  void Serialize(Archive&) {}
};

// The law over a whole network: u_i = K_i eta_i with each active robot's K packed.
template <int Nn, int Mm>
class NoAdaptationKernel final : public LawKernel {
 public:
  explicit NoAdaptationKernel(const NetworkStructure& net) : n_(net.n), m_(net.m) {
    for (int i : net.active) robots_.push_back({net.gains[i - 1]->K, i});
  }
  void Evaluate(const NetworkSignals& s) override {
    for (const Robot& rb : robots_) {
      const int k = rb.i - 1;
      Eigen::Map<const Eigen::Matrix<double, Nn, 1>> eta(s.eta + k * n_, n_);
      Eigen::Map<Eigen::Matrix<double, Mm, 1>> u(s.u + k * m_, m_);
      u.noalias() = rb.K * eta;
      PositiveZeros(s.u + k * m_, m_);
    }
  }

 private:
  struct Robot {
    Eigen::Matrix<double, Mm, Nn> K;
    int i;
  };
  int n_, m_;
  std::vector<Robot> robots_;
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
  std::unique_ptr<LawKernel> MakeKernel(const NetworkStructure& net) const override {
    if (net.n == 4 && net.m == 2) return std::make_unique<NoAdaptationKernel<4, 2>>(net);
    return std::make_unique<NoAdaptationKernel<Eigen::Dynamic, Eigen::Dynamic>>(net);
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
