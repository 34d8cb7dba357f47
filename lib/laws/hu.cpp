// Hu's law [30] as interpreted in DESIGN.md: leader-dynamics feed-forward plus one adaptive gain.
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "lib/laws/kernel.h"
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

// The law's part of a robot's record in the network's sweep (lib/laws/kernel.h): B_i^+ (A_0 -
// A_i), B_i^+ B_0, K and Gamma.
template <int Nn, int Mm>
class HuRecord {
 public:
  static constexpr int kAdaptive = 1;
  HuRecord(const NetworkStructure& net, double feedforward, const std::vector<Eigen::MatrixXd>& fx,
           const std::vector<Eigen::MatrixXd>& fu)
      : feedforward_(feedforward), n_(net.n), m_(net.m), u0_(net.u0), mu0_(net.leader->m()), gains_(net.gains),
        fx_(&fx), fu_(&fu) {
    tn_.resize(n_);
    tm_.resize(m_);
  }
  int Slots() const { return 2 * m_ * n_ + m_ * m_ + n_ * n_; }
  void Pack(int i, double* out) const {
    out = PackMatrix((*fx_)[i], out);
    out = PackMatrix((*fu_)[i], out);
    out = PackMatrix(gains_[i - 1]->K, out);
    PackMatrix(gains_[i - 1]->Gamma, out);
  }
  template <class MatB, class Vec, class Each>
  void Evaluate(const double* rec, double, const MatB&, const Vec& x, const Vec&, const Vec& eta, const double* z,
                double* u, double* zdot, Each&&) {
    const int mn = m_ * n_;
    const Eigen::Map<const Eigen::Matrix<double, Mm, Nn>> Fx(rec, m_, n_), K(rec + mn + m_ * m_, m_, n_);
    const Eigen::Map<const Eigen::Matrix<double, Mm, Mm>> Fu(rec + mn, m_, m_);
    const Eigen::Map<const Eigen::Matrix<double, Nn, Nn>> G(rec + 2 * mn + m_ * m_, n_, n_);
    const Eigen::Map<const Eigen::Matrix<double, Mm, 1>> u0(u0_, mu0_);
    HuCore(feedforward_, Fx, Fu, K, G, x, eta, u0, z, u, zdot, tn_, tm_);
  }
  // Two robots, one per lane (lib/laws/kernel.h), by HuCore's expressions in its order.
  bool PairsOk() const { return mu0_ == 2; }
  void EvaluatePair(const double* rec, const lanes::Lane*, const lanes::Lane* x, const lanes::Lane*,
                    const lanes::Lane* eta, const lanes::Lane* z, lanes::Lane* u, lanes::Lane* zdot) const {
    using lanes::Lane;
    const Lane u0[2] = {lanes::Set1(u0_[0]), lanes::Set1(u0_[1])}, ff = lanes::Set1(feedforward_);
    Lane tm[2], fu[2], tn[4];
    lanes::MatVecRec<2, 4>(rec, x, tm);  // Fx
    lanes::MatVecRec<2, 2>(rec + 2 * 8, u0, fu);  // Fu
    lanes::MatVecRec<2, 4>(rec + 2 * 12, eta, tn);  // K (tn[0..1] as scratch)
    for (int r = 0; r < 2; ++r) u[r] = ff * (tm[r] + fu[r]) + z[0] * tn[r];
    lanes::MatVecRec<4, 4>(rec + 2 * 20, eta, tn);  // Gamma
    zdot[0] = lanes::Dot4(eta, tn);
  }

 private:
  double feedforward_;
  int n_, m_;
  const double* u0_;
  int mu0_;
  std::span<const AgentGains* const> gains_;
  const std::vector<Eigen::MatrixXd>* fx_;  // the law's, indexed by robot; used while packing
  const std::vector<Eigen::MatrixXd>* fu_;
  Eigen::Matrix<double, Nn, 1> tn_;
  Eigen::Matrix<double, Mm, 1> tm_;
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
    return MakeFusedKernel<HuRecord>(net, o_.hu_feedforward, fx_, fu_);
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
