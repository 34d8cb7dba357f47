// Hu's law [30] as interpreted in DESIGN.md: leader-dynamics feed-forward plus one adaptive gain.
#include <memory>
#include <vector>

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

// Robot i's u = k_ff (F_x x + F_u u_0) + c K eta and c' = eta^T Gamma eta, for any Eigen sizes: the
// per-robot Evaluate and the kernel run this one code (tn, tm: n- and m-vectors of scratch).
template <class Vec, class VecU0, class MatF, class MatFu, class MatK, class MatG, class VecN, class VecM>
void HuCore(double feedforward, const MatF& Fx, const MatFu& Fu, const MatK& K, const MatG& Gamma, const Vec& x,
            const Vec& eta, const VecU0& u0, const double* z, double* u_out, double* zdot, VecN& tn, VecM& tm) {
  Eigen::Map<VecM> u(u_out, tm.size());
  const double c = z[0];
  tm.noalias() = Fx * x;
  tm.noalias() += Fu * u0;
  u.noalias() = feedforward * tm;
  tm.noalias() = K * eta;  // before the scaling: Eigen folds c * (K * eta) into (c K) eta at fixed sizes
  u.noalias() += c * tm;
  tn.noalias() = Gamma * eta;
  zdot[0] = eta.dot(tn);
}

// The law over a whole network: each active robot's B_i^+ (A_0 - A_i), B_i^+ B_0, K and Gamma
// packed in evaluation order.
template <int Nn, int Mm>
class HuKernel final : public LawKernel {
 public:
  HuKernel(double feedforward, const std::vector<Eigen::MatrixXd>& fx, const std::vector<Eigen::MatrixXd>& fu,
           const NetworkStructure& net)
      : feedforward_(feedforward), n_(net.n), m_(net.m), u0_(net.u0), mu0_(net.leader->m()) {
    tn_.resize(n_);
    tm_.resize(m_);
    for (int i : net.active) robots_.push_back({fx[i], fu[i], net.gains[i - 1]->K, net.gains[i - 1]->Gamma, i});
  }
  void Evaluate(const NetworkSignals& s) override {
    using Vec = Eigen::Map<const Eigen::Matrix<double, Nn, 1>>;
    Eigen::Map<const Eigen::Matrix<double, Mm, 1>> u0(u0_, mu0_);
    for (const Robot& rb : robots_) {
      const int k = rb.i - 1;
      HuCore(feedforward_, rb.Fx, rb.Fu, rb.K, rb.Gamma, Vec(s.x + k * n_, n_), Vec(s.eta + k * n_, n_), u0, s.z + k,
             s.u + k * m_, s.zdot + k, tn_, tm_);
      PositiveZeros(s.u + k * m_, m_);
    }
  }

 private:
  struct Robot {
    Eigen::Matrix<double, Mm, Nn> Fx;
    Eigen::Matrix<double, Mm, Mm> Fu;
    Eigen::Matrix<double, Mm, Nn> K;
    Eigen::Matrix<double, Nn, Nn> Gamma;
    int i;
  };
  double feedforward_;
  int n_, m_;
  const double* u0_;
  int mu0_;
  Eigen::Matrix<double, Nn, 1> tn_;
  Eigen::Matrix<double, Mm, 1> tm_;
  std::vector<Robot> robots_;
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
    const int n = ctx.agent->n();
    Eigen::Map<const Eigen::VectorXd> x(ctx.x, n), eta(ctx.eta, n);
    Eigen::Map<const Eigen::VectorXd> u0(ctx.u0, ctx.leader->m());
    HuCore(o_.hu_feedforward, fx_[ctx.i], fu_[ctx.i], ctx.gains->K, ctx.gains->Gamma, x, eta, u0, z, u_out, zdot,
           tn_, tm_);
  }

  // The leader has the followers' m inputs (the network checks it), so B_i^+ B_0 is m x m.
  std::unique_ptr<LawKernel> MakeKernel(const NetworkStructure& net) const override {
    if (net.n == 4 && net.m == 2) return std::make_unique<HuKernel<4, 2>>(o_.hu_feedforward, fx_, fu_, net);
    return std::make_unique<HuKernel<Eigen::Dynamic, Eigen::Dynamic>>(o_.hu_feedforward, fx_, fu_, net);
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
