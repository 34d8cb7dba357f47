// Hu's law [30] as interpreted in DESIGN.md: leader-dynamics feed-forward plus one adaptive gain.
#include <fmt/format.h>

#include "lib/laws/registry.h"
#include "lib/scenario/schema.h"

namespace concord {

namespace {

struct HuOptions {
  PerRobot c0 = 1.0;            // c_i(0): not given by the paper
  double hu_feedforward = 1.0;  // gain on the leader-dynamics feed-forward term
  void Serialize(Archive& a) {
    a.Robots("c0", c0);
    a.Number("hu_feedforward", hu_feedforward);
  }
};

class HuLaw final : public ControlLaw {
 public:
  HuLaw(const HuOptions& o, const LawOptions& all, int n, int m)
      : o_(o), gains_from_(all.gains_from), tn_(n), tm_(m) {}

  std::string name() const override { return "hu"; }
  std::vector<AdaptiveState> AdaptiveStates() const override {
    return {{"c", AdaptiveRole::kCouplingGain}};
  }

  void Prepare(const std::vector<Agent>& followers, const Agent& leader) override {
    // u_ff = B_i^+ ((A_0 - A_i) x_i + B_0 u_0): precompute B_i^+ (A_0 - A_i) and B_i^+ B_0.
    fx_.assign(followers.size() + 1, {});
    fu_.assign(followers.size() + 1, {});
    for (const auto& a : followers) {
      const Eigen::MatrixXd Bp = a.B.completeOrthogonalDecomposition().pseudoInverse();
      fx_[a.id] = Bp * (leader.A - a.A);
      fu_[a.id] = Bp * leader.B;
    }
  }

  void InitialAdaptive(int i, double* z) const override { z[0] = o_.c0.at(i); }

  void Evaluate(const RobotContext& ctx, const double* z, double* u_out, double* zdot) override {
    const int n = ctx.agent->n(), m = ctx.agent->m();
    Eigen::Map<const Eigen::VectorXd> x(ctx.x, n), eta(ctx.eta, n);
    Eigen::Map<const Eigen::VectorXd> u0(ctx.u0, ctx.leader->m());
    Eigen::Map<Eigen::VectorXd> u(u_out, m);
    const double c = z[0];
    tm_.noalias() = fx_[ctx.i] * x;
    tm_.noalias() += fu_[ctx.i] * u0;
    u.noalias() = o_.hu_feedforward * tm_;
    u.noalias() += c * (ctx.gains->K * eta);
    tn_.noalias() = ctx.gains->Gamma * eta;
    zdot[0] = eta.dot(tn_);
  }

  // du/dx = k_ff B^+ (A_0 - A_i), du/deta = c K, du/dc = K eta; dcdot/deta = eta^T (Gamma + Gamma^T).
  bool HasJacobian() const override { return true; }
  void JacobianStructure(const RobotContext& ctx, LawJacobian& mask) const override {
    const Eigen::MatrixXd SK = Structure(ctx.gains->K);
    const Eigen::MatrixXd& G = ctx.gains->Gamma;
    if (o_.hu_feedforward != 0.0) mask.du_dx = Structure(fx_[ctx.i]);
    mask.du_deta = SK;
    mask.du_dz.col(0) = SK.rowwise().sum();
    mask.dzdot_deta.row(0) = Structure(G + G.transpose()).colwise().sum();
  }
  void Jacobian(const RobotContext& ctx, const double* z, LawJacobian& J) override {
    const int n = ctx.agent->n();
    Eigen::Map<const Eigen::VectorXd> eta(ctx.eta, n);
    const Eigen::MatrixXd& K = ctx.gains->K;
    const Eigen::MatrixXd& G = ctx.gains->Gamma;
    J.du_dx = o_.hu_feedforward * fx_[ctx.i];
    J.du_deta = z[0] * K;
    J.du_dz.col(0).noalias() = K * eta;
    tn_.noalias() = G * eta;
    tn_.noalias() += G.transpose() * eta;
    J.dzdot_deta.row(0) = tn_.transpose();
  }

  std::vector<std::pair<std::string, std::string>> Readings() const override {
    return {{"law.c0", ToString(o_.c0)},
            {"law.hu_feedforward", fmt::format("{}", o_.hu_feedforward)},
            {"law.gains_from", gains_from_},
            {"interpretation",
             "u = k_ff B^+ ((A_0 - A_i) x_i + B_0 u_0) + c K eta, c' = eta^T Gamma eta"}};
  }

 private:
  HuOptions o_;
  std::string gains_from_;
  std::vector<Eigen::MatrixXd> fx_, fu_;
  Eigen::VectorXd tn_, tm_;
};

}  // namespace

LawPlugin HuLawPlugin() {
  LawPlugin p = MakeLawPlugin<HuLaw, HuOptions>(
      "hu", "Hu et al., as interpreted: leader-dynamics feed-forward plus c K eta with adaptive c");
  p.warn = [](const LawOptions& all, int followers, std::vector<std::string>& warnings) {
    WarnC0BelowOne(all.Of<HuOptions>("hu").c0, followers, warnings);
  };
  return p;
}

}  // namespace concord
