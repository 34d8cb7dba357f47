// No adaptation (the paper's Fig. 5): u_i = K_i eta_i.
#include <memory>
#include <vector>

#include "lib/laws/kernel.h"
#include "lib/laws/registry.h"
#include "lib/scenario/schema.h"

namespace concord {

namespace {

struct NoOptions {
  void Serialize(Archive&) {}
};

// The law's part of a robot's record in the network's sweep (lib/laws/kernel.h): K.
template <int Nn, int Mm>
class NoAdaptationRecord {
 public:
  static constexpr int kAdaptive = 0;
  explicit NoAdaptationRecord(const NetworkStructure& net) : n_(net.n), m_(net.m), gains_(net.gains) {}
  int Slots() const { return m_ * n_; }
  void Pack(int i, double* out) const { PackMatrix(gains_[i - 1]->K, out); }
  template <class MatB, class Vec, class Each>
  void Evaluate(const double* rec, double, const MatB&, const Vec&, const Vec&, const Vec& eta, const double*,
                double* u_out, double*, Each&&) {
    const Eigen::Map<const Eigen::Matrix<double, Mm, Nn>> K(rec, m_, n_);
    Eigen::Map<Eigen::Matrix<double, Mm, 1>> u(u_out, m_);
    u.noalias() = K * eta;
  }
  // Two robots, one per lane (lib/laws/kernel.h): u = K eta in Eigen's order.
  bool PairsOk() const { return true; }
  void EvaluatePair(const double* rec, const lanes::Lane*, const lanes::Lane*, const lanes::Lane*,
                    const lanes::Lane* eta, const lanes::Lane*, lanes::Lane* u, lanes::Lane*) const {
    lanes::MatVecRec<2, 4>(rec, eta, u);
  }

 private:
  int n_, m_;
  std::span<const AgentGains* const> gains_;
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
    return MakeFusedKernel<NoAdaptationRecord>(net);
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
