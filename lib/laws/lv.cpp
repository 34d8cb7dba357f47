// Lv, Li, Duan and Feng (2017), as far as the paper identifies it: one adaptive gain c_i.
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "lib/laws/kernel.h"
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

// Robot i's u = c K eta and c' = -phi (c - 1) + eta^T Gamma eta, for any Eigen sizes: the per-robot
// Evaluate and the kernel run this one code (tn, tm: n- and m-vectors of scratch).
// K eta goes through tm before the scaling: Eigen folds c * (K * eta) into (c K) eta at fixed sizes.
template <class Vec, class MatK, class MatG, class VecN, class VecM>
void LvCore(double phi, const MatK& K, const MatG& Gamma, const Vec& eta, const double* z, double* u_out,
            double* zdot, VecN& tn, VecM& tm) {
  const double c = z[0];
  Eigen::Map<VecM> u(u_out, tm.size());
  tm.noalias() = K * eta;
  u = c * tm;
  tn.noalias() = Gamma * eta;
  zdot[0] = -phi * (c - 1.0) + eta.dot(tn);
}

// The law's part of a robot's record in the network's sweep (lib/laws/kernel.h): K, Gamma, phi.
template <int Nn, int Mm>
class LvRecord {
 public:
  static constexpr int kAdaptive = 1;
  LvRecord(const NetworkStructure& net, const LvOptions& o) : o_(o), n_(net.n), m_(net.m), gains_(net.gains) {
    tn_.resize(n_);
    tm_.resize(m_);
  }
  int Slots() const { return m_ * n_ + n_ * n_ + 1; }
  void Pack(int i, double* out) const {
    out = PackMatrix(gains_[i - 1]->K, out);
    out = PackMatrix(gains_[i - 1]->Gamma, out);
    out[0] = o_.phi.at(i);
  }
  template <class MatB, class Vec, class Each>
  void Evaluate(const double* rec, double, const MatB&, const Vec&, const Vec&, const Vec& eta, const double* z,
                double* u, double* zdot, Each&&) {
    const Eigen::Map<const Eigen::Matrix<double, Mm, Nn>> K(rec, m_, n_);
    const Eigen::Map<const Eigen::Matrix<double, Nn, Nn>> G(rec + m_ * n_, n_, n_);
    LvCore(rec[m_ * n_ + n_ * n_], K, G, eta, z, u, zdot, tn_, tm_);
  }
  // Two robots, one per lane (lib/laws/kernel.h), by LvCore's expressions in its order.
  bool PairsOk() const { return true; }
  void EvaluatePair(const double* rec, const lanes::Lane*, const lanes::Lane*, const lanes::Lane*,
                    const lanes::Lane* eta, const lanes::Lane* z, lanes::Lane* u, lanes::Lane* zdot) const {
    using lanes::Lane;
    Lane tm[2], tn[4];
    lanes::MatVecRec<2, 4>(rec, eta, tm);  // K
    u[0] = z[0] * tm[0];
    u[1] = z[0] * tm[1];
    lanes::MatVecRec<4, 4>(rec + 2 * 8, eta, tn);  // Gamma
    zdot[0] = lanes::Neg(lanes::Load(rec + 2 * 24)) * (z[0] - lanes::Set1(1.0)) + lanes::Dot4(eta, tn);
  }

 private:
  LvOptions o_;
  int n_, m_;
  std::span<const AgentGains* const> gains_;
  Eigen::Matrix<double, Nn, 1> tn_;
  Eigen::Matrix<double, Mm, 1> tm_;
};

class LvLaw final : public ControlLaw {
 public:
  LvLaw(const LvOptions& o, const LawOptions& all, int n, int m)
      : o_(o), gains_from_(all.gains_from), tn_(n), tm_(m) {}

  std::string name() const override { return "lv"; }
  std::vector<AdaptiveState> AdaptiveStates() const override {
    return {{"c", AdaptiveRole::kCouplingGain}};
  }
  void InitialAdaptive(int i, double* z) const override { z[0] = o_.c0.at(i); }

  void Evaluate(const RobotContext& ctx, const double* z, double* u_out, double* zdot) override {
    Eigen::Map<const Eigen::VectorXd> eta(ctx.eta, ctx.agent->n());
    LvCore(o_.phi.at(ctx.i), ctx.gains->K, ctx.gains->Gamma, eta, z, u_out, zdot, tn_, tm_);
  }

  std::unique_ptr<LawKernel> MakeKernel(const NetworkStructure& net) const override {
    return MakeFusedKernel<LvRecord>(net, o_);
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
  Eigen::VectorXd tn_, tm_;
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
