// The paper's law (4): two adaptive gains c_i and beta_i.
#include <fmt/format.h>

#include "lib/laws.h"

namespace concord {

namespace {

std::string Str(const PerRobot& p) {
  std::string s = fmt::format("{}", p.all);
  for (const auto& [i, v] : p.by_robot) s += fmt::format(", robot {}: {}", i, v);
  return s;
}

class ProposedLaw final : public ControlLaw {
 public:
  ProposedLaw(const LawOptions& o, int n, int m)
      : o_(o), c0_(o.c0.value_or(PerRobot(2.0))), tn_(n), sn_(n), bx_(m), ke_(m), ks_(m) {}

  std::string name() const override { return "proposed"; }
  std::vector<std::string> AdaptiveNames() const override { return {"c", "beta"}; }
  void InitialAdaptive(int i, double* z) const override {
    z[0] = c0_.at(i);
    z[1] = o_.beta0.at(i);
  }

  void Evaluate(const RobotContext& ctx, const double* z, double* u_out, double* zdot) override {
    const int n = ctx.agent->n(), m = ctx.agent->m();
    const int i = ctx.i;
    Eigen::Map<const Eigen::VectorXd> x(ctx.x, n), eta(ctx.eta, n);
    Eigen::Map<const Eigen::VectorXd> xi(ctx.xi_all + (i - 1) * n, n);
    Eigen::Map<Eigen::VectorXd> u(u_out, m);
    const Eigen::MatrixXd& P = ctx.gains->P;
    const Eigen::MatrixXd& K = ctx.gains->K;
    const Eigen::MatrixXd& Gamma = ctx.gains->Gamma;
    const double c = z[0], beta = z[1];

    // w_i = xi_i^T P_i xi_i as printed (needs the leader's state), or from eta_i (local only).
    if (o_.w_source == "eta") {
      tn_.noalias() = P * eta;
      w_ = eta.dot(tn_);
    } else {
      tn_.noalias() = P * xi;
      w_ = xi.dot(tn_);
    }
    bx_.noalias() = ctx.agent->B.transpose() * x;
    ke_.noalias() = K * eta;
    u = beta * bx_ + (c + w_) * ke_;

    const double phi = o_.phi.at(i);
    const double leak = o_.leakage == "linear" ? -phi * (c - 1.0) : -phi * (c - 1.0) * (c - 1.0);
    double quad = 0.0, bdot = 0.0;
    if (o_.sum_form == "printed") {
      // (4) as printed: sums over j = 1..N, j != i, with g_i xi_i inside every term.
      const double g = ctx.graph->g(i);
      for (const auto& nb : ctx.graph->InNeighbours(i)) {
        Eigen::Map<const Eigen::VectorXd> xj(ctx.xi_all + (nb.j - 1) * n, n);
        sn_ = (xi - xj) + g * xi;
        tn_.noalias() = Gamma * sn_;
        quad += nb.w * sn_.dot(tn_);
      }
      sn_ = eta + (ctx.followers - 2) * g * xi;  // eta holds one g_i xi_i; the sum has N - 1
      ks_.noalias() = K * sn_;
      bdot = o_.r.at(i) * bx_.dot(ks_);
    } else {
      tn_.noalias() = Gamma * eta;
      quad = eta.dot(tn_);
      bdot = o_.r.at(i) * bx_.dot(ke_);
    }
    zdot[0] = leak + quad;
    zdot[1] = bdot;
  }

  std::vector<std::pair<std::string, std::string>> Readings() const override {
    return {{"law.r", Str(o_.r)},
            {"law.phi", Str(o_.phi)},
            {"law.c0", Str(c0_)},
            {"law.beta0", Str(o_.beta0)},
            {"law.sum_form", o_.sum_form},
            {"law.w_source", o_.w_source},
            {"law.leakage", o_.leakage},
            {"law.gains_from", o_.gains_from}};
  }

 private:
  LawOptions o_;
  PerRobot c0_;
  Eigen::VectorXd tn_, sn_, bx_, ke_, ks_;
  double w_ = 0.0;
};

}  // namespace

std::unique_ptr<ControlLaw> MakeProposedLaw(const LawOptions& options, int n, int m) {
  return std::make_unique<ProposedLaw>(options, n, m);
}

}  // namespace concord
