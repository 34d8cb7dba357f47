// The paper's law (4): two adaptive gains c_i and beta_i.
#include <fmt/format.h>

#include "lib/laws/registry.h"
#include "lib/scenario/schema.h"

namespace concord {

namespace {

// law.* keys of the proposed law. Readings of the paper's ambiguous forms are options (docs/laws.md).
struct ProposedOptions {
  PerRobot r = 5.0;                   // beta adaptation rate (Section IV)
  PerRobot phi = 1.0;                 // leakage of c (not given by the paper)
  PerRobot c0 = 2.0;                  // c_i(0) (Section IV)
  PerRobot beta0 = 1.0;               // beta_i(0) (Section IV)
  enum class SumForm { kEta, kPrinted } sum_form = SumForm::kEta;  // eta_i (the analysis) | the sums of (4)
  enum class WSource { kXi, kEta } w_source = WSource::kXi;         // w = xi^T P xi (printed) | from eta
  enum class Leakage { kQuadratic, kLinear } leakage = Leakage::kQuadratic;  // -phi (c-1)^2 | -phi (c-1)
  void Serialize(Archive& a) {
    a.Robots("r", r, Positive());
    a.Robots("phi", phi, [](double v) {
      return v >= 0 ? std::string() : fmt::format("the leakage rate is >= 0, found {}", v);
    });
    a.Robots("c0", c0);
    a.Robots("beta0", beta0);
    a.Enum("sum_form", sum_form, kSumForms);
    a.Enum("w_source", w_source, kWSources);
    a.Enum("leakage", leakage, kLeakages);
  }
  static constexpr std::initializer_list<std::pair<SumForm, const char*>> kSumForms = {{SumForm::kEta, "eta"},
                                                                                      {SumForm::kPrinted, "printed"}};
  static constexpr std::initializer_list<std::pair<WSource, const char*>> kWSources = {{WSource::kXi, "xi"},
                                                                                      {WSource::kEta, "eta"}};
  static constexpr std::initializer_list<std::pair<Leakage, const char*>> kLeakages = {
      {Leakage::kQuadratic, "quadratic"}, {Leakage::kLinear, "linear"}};
  template <class E>
  static std::string Name(E v, std::initializer_list<std::pair<E, const char*>> names) {
    for (const auto& [e, n] : names)
      if (e == v) return n;
    return "";
  }
};


class ProposedLaw final : public ControlLaw {
 public:
  ProposedLaw(const ProposedOptions& o, const LawOptions& all, int n, int m)
      : o_(o), gains_from_(all.gains_from), tn_(n), sn_(n), gn_(n), bx_(m), ke_(m), ks_(m) {}

  std::string name() const override { return "proposed"; }
  std::vector<AdaptiveState> AdaptiveStates() const override {
    return {{"c", AdaptiveRole::kCouplingGain}, {"beta", AdaptiveRole::kFeedbackGain}};
  }
  void InitialAdaptive(int i, double* z) const override {
    z[0] = o_.c0.at(i);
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
    if (o_.w_source == ProposedOptions::WSource::kEta) {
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
    const double leak = o_.leakage == ProposedOptions::Leakage::kLinear ? -phi * (c - 1.0) : -phi * (c - 1.0) * (c - 1.0);
    double quad = 0.0, bdot = 0.0;
    if (o_.sum_form == ProposedOptions::SumForm::kPrinted) {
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

  // The partials of Evaluate's forms, with w = v^T P v (v = xi or eta), dw/dv = v^T (P + P^T) and
  // d(e^T Gamma e)/de = e^T (Gamma + Gamma^T): P and Gamma are not symmetric in general.
  bool HasJacobian() const override { return true; }

  void JacobianStructure(const RobotContext& ctx, LawJacobian& mask) const override {
    const int i = ctx.i;
    const Eigen::MatrixXd& B = ctx.agent->B;
    const Eigen::MatrixXd& P = ctx.gains->P;
    const Eigen::MatrixXd& G = ctx.gains->Gamma;
    const Eigen::MatrixXd SK = Structure(ctx.gains->K);
    const Eigen::MatrixXd SBt = Structure(B.transpose());
    const Eigen::MatrixXd SBK = Structure(B) * SK;
    const Eigen::VectorXd k_rows = SK.rowwise().sum();                             // K v, v generic
    const Eigen::RowVectorXd w_cols = Structure(P + P.transpose()).colwise().sum();  // dw/dv
    const Eigen::RowVectorXd q_cols = Structure(G + G.transpose()).colwise().sum();  // d(e'Ge)/de
    mask.du_dx = SBt;
    mask.du_deta = SK;
    if (o_.w_source == ProposedOptions::WSource::kEta) {
      mask.du_deta += k_rows * w_cols;
    } else {
      mask.du_dxi = k_rows * w_cols;
    }
    mask.du_dz.col(kC) = k_rows;
    mask.du_dz.col(kBeta) = SBt.rowwise().sum();
    mask.dzdot_dz(kC, kC) = o_.phi.at(i) != 0.0;
    const bool printed = o_.sum_form == ProposedOptions::SumForm::kPrinted;
    if (printed) {
      // e_ij = rel_ij + g_i xi_i
      const auto& nbs = ctx.graph->InNeighbours(i);
      if (!nbs.empty() && ctx.graph->g(i) != 0.0) mask.dzdot_dxi.row(kC) = q_cols;
      for (std::size_t k = 0; k < nbs.size(); ++k) mask.dzdot_drel[k].row(kC) = q_cols;
    } else {
      mask.dzdot_deta.row(kC) = q_cols;
    }
    if (o_.r.at(i) != 0.0) {
      mask.dzdot_dx.row(kBeta) = SBK.rowwise().sum().transpose();
      mask.dzdot_deta.row(kBeta) = SBK.colwise().sum();
      if (printed && ctx.graph->g(i) != 0.0 && ctx.followers != 2)
        mask.dzdot_dxi.row(kBeta) = SBK.colwise().sum();
    }
  }

  void Jacobian(const RobotContext& ctx, const double* z, LawJacobian& J) override {
    const int n = ctx.agent->n();
    const int i = ctx.i;
    Eigen::Map<const Eigen::VectorXd> x(ctx.x, n), eta(ctx.eta, n);
    Eigen::Map<const Eigen::VectorXd> xi(ctx.xi_all + (i - 1) * n, n);
    const Eigen::MatrixXd& B = ctx.agent->B;
    const Eigen::MatrixXd& P = ctx.gains->P;
    const Eigen::MatrixXd& K = ctx.gains->K;
    const Eigen::MatrixXd& Gamma = ctx.gains->Gamma;
    const double c = z[kC], beta = z[kBeta];

    // u = beta B^T x + (c + w) K eta
    const bool w_eta = o_.w_source == ProposedOptions::WSource::kEta;
    const auto& v = w_eta ? eta : xi;
    tn_.noalias() = P * v;
    const double w = v.dot(tn_);
    tn_.noalias() += P.transpose() * v;  // (dw/dv)^T
    bx_.noalias() = B.transpose() * x;
    ke_.noalias() = K * eta;
    J.du_dx = beta * B.transpose();
    J.du_deta = (c + w) * K;
    if (w_eta) {
      J.du_deta.noalias() += ke_ * tn_.transpose();
    } else {
      J.du_dxi.noalias() = ke_ * tn_.transpose();
    }
    J.du_dz.col(kC) = ke_;
    J.du_dz.col(kBeta) = bx_;

    // cdot = L(c) + S_c; betadot = r x^T B K s_beta
    const double phi = o_.phi.at(i), r = o_.r.at(i);
    J.dzdot_dz(kC, kC) = o_.leakage == ProposedOptions::Leakage::kLinear ? -phi : -2.0 * phi * (c - 1.0);
    gn_.noalias() = K.transpose() * bx_;  // (d(bx^T K s)/ds)^T
    J.dzdot_deta.row(kBeta) = r * gn_.transpose();
    if (o_.sum_form == ProposedOptions::SumForm::kPrinted) {
      const double g = ctx.graph->g(i);
      int k = 0;
      for (const auto& nb : ctx.graph->InNeighbours(i)) {
        Eigen::Map<const Eigen::VectorXd> xj(ctx.xi_all + (nb.j - 1) * n, n);
        sn_ = (xi - xj) + g * xi;  // e_ij = rel_ij + g_i xi_i
        tn_.noalias() = Gamma * sn_;
        tn_.noalias() += Gamma.transpose() * sn_;
        J.dzdot_drel[k++].row(kC) = nb.w * tn_.transpose();
        J.dzdot_dxi.row(kC) += (nb.w * g) * tn_.transpose();
      }
      J.dzdot_dxi.row(kBeta) = (r * (ctx.followers - 2) * g) * gn_.transpose();
      sn_ = eta + (ctx.followers - 2) * g * xi;
      ks_.noalias() = K * sn_;
    } else {
      tn_.noalias() = Gamma * eta;
      tn_.noalias() += Gamma.transpose() * eta;
      J.dzdot_deta.row(kC) = tn_.transpose();
      ks_ = ke_;
    }
    tn_.noalias() = B * ks_;
    J.dzdot_dx.row(kBeta) = r * tn_.transpose();
  }

  std::vector<std::pair<std::string, std::string>> Readings() const override {
    return {{"law.r", ToString(o_.r)},
            {"law.phi", ToString(o_.phi)},
            {"law.c0", ToString(o_.c0)},
            {"law.beta0", ToString(o_.beta0)},
            {"law.sum_form", ProposedOptions::Name(o_.sum_form, ProposedOptions::kSumForms)},
            {"law.w_source", ProposedOptions::Name(o_.w_source, ProposedOptions::kWSources)},
            {"law.leakage", ProposedOptions::Name(o_.leakage, ProposedOptions::kLeakages)},
            {"law.gains_from", gains_from_}};
  }

 private:
  ProposedOptions o_;
  std::string gains_from_;
  static constexpr int kC = 0, kBeta = 1;  // z = [c, beta]
  Eigen::VectorXd tn_, sn_, gn_, bx_, ke_, ks_;
  double w_ = 0.0;
};

}  // namespace

LawPlugin ProposedLawPlugin() {
  LawPlugin p = MakeLawPlugin<ProposedLaw, ProposedOptions>(
      "proposed", "the paper's law (4): u = beta B^T x + (c + w) K eta with adaptive c and beta");
  p.warn = [](const LawOptions& all, int followers, std::vector<std::string>& warnings) {
    const auto& o = all.Of<ProposedOptions>("proposed");
    for (int i = 1; i <= followers; ++i)
      if (o.c0.at(i) < 1 || o.beta0.at(i) < 1)
        warnings.push_back(fmt::format("law: robot {} starts with c0 = {}, beta0 = {}; the paper asks c_i(0), "
                                       "beta_i(0) >= 1", i, o.c0.at(i), o.beta0.at(i)));
  };
  return p;
}

}  // namespace concord
