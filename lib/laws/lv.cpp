// Lv, Li, Duan and Feng (2017), as far as the paper identifies it: one adaptive gain c_i.
#include <fmt/format.h>

#include "lib/laws/registry.h"
#include "lib/scenario/schema.h"

namespace concord {

namespace {

struct LvOptions {
  PerRobot phi = 1.0;  // leakage of c
  PerRobot c0 = 1.0;   // c_i(0): not given by the paper
  void Serialize(Archive& a) {
    a.Robots("phi", phi, [](double v) {
      return v >= 0 ? std::string() : fmt::format("the leakage rate is >= 0, found {}", v);
    });
    a.Robots("c0", c0);
  }
};

class LvLaw final : public ControlLaw {
 public:
  LvLaw(const LvOptions& o, const LawOptions& all, int n, int m) : o_(o), gains_from_(all.gains_from), tn_(n) {}

  std::string name() const override { return "lv"; }
  std::vector<AdaptiveState> AdaptiveStates() const override {
    return {{"c", AdaptiveRole::kCouplingGain}};
  }
  void InitialAdaptive(int i, double* z) const override { z[0] = o_.c0.at(i); }

  void Evaluate(const RobotContext& ctx, const double* z, double* u_out, double* zdot) override {
    const int n = ctx.agent->n(), m = ctx.agent->m();
    Eigen::Map<const Eigen::VectorXd> eta(ctx.eta, n);
    Eigen::Map<Eigen::VectorXd> u(u_out, m);
    const double c = z[0];
    u.noalias() = c * (ctx.gains->K * eta);
    tn_.noalias() = ctx.gains->Gamma * eta;
    zdot[0] = -o_.phi.at(ctx.i) * (c - 1.0) + eta.dot(tn_);
  }

  // du/deta = c K, du/dc = K eta; dcdot/deta = eta^T (Gamma + Gamma^T) (Gamma is not symmetric
  // in general), dcdot/dc = -phi.
  bool HasJacobian() const override { return true; }
  void JacobianStructure(const RobotContext& ctx, LawJacobian& mask) const override {
    const Eigen::MatrixXd SK = Structure(ctx.gains->K);
    const Eigen::MatrixXd& G = ctx.gains->Gamma;
    mask.du_deta = SK;
    mask.du_dz.col(0) = SK.rowwise().sum();
    mask.dzdot_deta.row(0) = Structure(G + G.transpose()).colwise().sum();
    mask.dzdot_dz(0, 0) = o_.phi.at(ctx.i) != 0.0;
  }
  void Jacobian(const RobotContext& ctx, const double* z, LawJacobian& J) override {
    const int n = ctx.agent->n();
    Eigen::Map<const Eigen::VectorXd> eta(ctx.eta, n);
    const Eigen::MatrixXd& K = ctx.gains->K;
    const Eigen::MatrixXd& G = ctx.gains->Gamma;
    J.du_deta = z[0] * K;
    J.du_dz.col(0).noalias() = K * eta;
    tn_.noalias() = G * eta;
    tn_.noalias() += G.transpose() * eta;
    J.dzdot_deta.row(0) = tn_.transpose();
    J.dzdot_dz(0, 0) = -o_.phi.at(ctx.i);
  }

  std::vector<std::pair<std::string, std::string>> Readings() const override {
    return {{"law.phi", ToString(o_.phi)},
            {"law.c0", ToString(o_.c0)},
            {"law.gains_from", gains_from_},
            {"interpretation", "u = c K eta, c' = -phi (c - 1) + eta^T Gamma eta"}};
  }

 private:
  LvOptions o_;
  std::string gains_from_;
  Eigen::VectorXd tn_;
};

}  // namespace

LawPlugin LvLawPlugin() {
  LawPlugin p = MakeLawPlugin<LvLaw, LvOptions>("lv", "Lv et al. (2017): u = c K eta with one adaptive gain c");
  p.warn = [](const LawOptions& all, int followers, std::vector<std::string>& warnings) {
    WarnC0BelowOne(all.Of<LvOptions>("lv").c0, followers, warnings);
  };
  return p;
}

}  // namespace concord
