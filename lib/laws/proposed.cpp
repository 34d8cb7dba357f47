// The paper's law (4): two adaptive gains c_i and beta_i.
#include <memory>
#include <type_traits>
#include <vector>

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


// What one evaluation of (4) needs besides the inputs (members or stack: no allocation).
template <int Nn, int Mm>
struct ProposedScratch {
  ProposedScratch(int n, int m) {
    tn.resize(n);
    sn.resize(n);
    bx.resize(m);
    ke.resize(m);
    ks.resize(m);
  }
  Eigen::Matrix<double, Nn, 1> tn, sn;
  Eigen::Matrix<double, Mm, 1> bx, ke, ks;
};

// Robot i's u and zdot by (4), for any Eigen sizes: the per-robot Evaluate (dynamic sizes) and the
// kernel (fixed sizes where they allow) run this one code. each(f) calls f(xi_j, a_ij) for every
// in-neighbour j in the graph's order.
template <class Vec, class MatP, class MatK, class MatB, class Scratch, class Each>
void ProposedCore(const ProposedOptions& o, double r, double phi, double g, int followers, const MatP& P,
                  const MatK& K, const MatP& Gamma, const MatB& B, const Vec& x, const Vec& xi, const Vec& eta,
                  const double* z, double* u_out, double* zdot, Scratch& s, Each&& each) {
  const double c = z[0], beta = z[1];
  // w_i = xi_i^T P_i xi_i as printed (needs the leader's state), or from eta_i (local only).
  double w;
  if (o.w_source == ProposedOptions::WSource::kEta) {
    s.tn.noalias() = P * eta;
    w = eta.dot(s.tn);
  } else {
    s.tn.noalias() = P * xi;
    w = xi.dot(s.tn);
  }
  s.bx.noalias() = B.transpose() * x;
  s.ke.noalias() = K * eta;
  Eigen::Map<std::remove_reference_t<decltype(s.bx)>> u(u_out, s.bx.size());
  u = beta * s.bx + (c + w) * s.ke;

  const double leak = o.leakage == ProposedOptions::Leakage::kLinear ? -phi * (c - 1.0) : -phi * (c - 1.0) * (c - 1.0);
  double quad = 0.0, bdot = 0.0;
  if (o.sum_form == ProposedOptions::SumForm::kPrinted) {
    // (4) as printed: sums over j = 1..N, j != i, with g_i xi_i inside every term.
    each([&](const Vec& xj, double a) {
      s.sn = (xi - xj) + g * xi;
      s.tn.noalias() = Gamma * s.sn;
      quad += a * s.sn.dot(s.tn);
    });
    s.sn = eta + (followers - 2) * g * xi;  // eta holds one g_i xi_i; the sum has N - 1
    s.ks.noalias() = K * s.sn;
    bdot = r * s.bx.dot(s.ks);
  } else {
    s.tn.noalias() = Gamma * eta;
    quad = eta.dot(s.tn);
    bdot = r * s.bx.dot(s.ke);
  }
  zdot[0] = leak + quad;
  zdot[1] = bdot;
}

// The law over a whole network: each active robot's P, K, Gamma, B, r, phi and g packed in the
// order the robots are evaluated, with sizes fixed at compile time when they are (Nn, Mm).
template <int Nn, int Mm>
class ProposedKernel final : public LawKernel {
 public:
  ProposedKernel(const ProposedOptions& o, const NetworkStructure& net) : o_(o), net_(net), s_(net.n, net.m) {
    robots_.reserve(net.active.size());
    for (int i : net.active) {
      const AgentGains& gains = *net.gains[i - 1];
      robots_.push_back({gains.P, gains.Gamma, gains.K, net.agents[i - 1]->B, o.r.at(i), o.phi.at(i), net.g[i - 1], i});
    }
  }

  void Evaluate(const NetworkSignals& s) override {
    using Vec = Eigen::Map<const Eigen::Matrix<double, Nn, 1>>;
    const int n = net_.n, m = net_.m;
    for (const Robot& rb : robots_) {
      const int k = rb.i - 1;
      auto each = [&](auto&& f) {
        for (int e = net_.in_ptr[k]; e < net_.in_ptr[k + 1]; ++e) f(Vec(s.xi + net_.in_j[e] * n, n), net_.in_w[e]);
      };
      ProposedCore(o_, rb.r, rb.phi, rb.g, net_.followers, rb.P, rb.K, rb.Gamma, rb.B, Vec(s.x + k * n, n),
                   Vec(s.xi + k * n, n), Vec(s.eta + k * n, n), s.z + k * 2, s.u + k * m, s.zdot + k * 2, s_, each);
      PositiveZeros(s.u + k * m, m);
    }
  }

 private:
  struct Robot {
    Eigen::Matrix<double, Nn, Nn> P, Gamma;
    Eigen::Matrix<double, Mm, Nn> K;
    Eigen::Matrix<double, Nn, Mm> B;
    double r, phi, g;
    int i;
  };
  ProposedOptions o_;
  NetworkStructure net_;
  ProposedScratch<Nn, Mm> s_;
  std::vector<Robot> robots_;
};

class ProposedLaw final : public ControlLaw {
 public:
  ProposedLaw(const ProposedOptions& o, const LawOptions& all, int n, int m)
      : o_(o), gains_from_(all.gains_from), s_(n, m), tn_(n), sn_(n), gn_(n), bx_(m), ke_(m), ks_(m) {}

  std::string name() const override { return "proposed"; }
  std::vector<AdaptiveState> AdaptiveStates() const override {
    return {{"c", AdaptiveRole::kCouplingGain}, {"beta", AdaptiveRole::kFeedbackGain}};
  }
  void InitialAdaptive(int i, double* z) const override {
    z[0] = o_.c0.at(i);
    z[1] = o_.beta0.at(i);
  }

  void Evaluate(const RobotContext& ctx, const double* z, double* u_out, double* zdot) override {
    using Vec = Eigen::Map<const Eigen::VectorXd>;
    const int n = ctx.agent->n(), i = ctx.i;
    auto each = [&](auto&& f) {
      for (const auto& nb : ctx.graph->InNeighbours(i)) f(Vec(ctx.xi_all + (nb.j - 1) * n, n), nb.w);
    };
    ProposedCore(o_, o_.r.at(i), o_.phi.at(i), ctx.graph->g(i), ctx.followers, ctx.gains->P, ctx.gains->K,
                 ctx.gains->Gamma, ctx.agent->B, Vec(ctx.x, n), Vec(ctx.xi_all + (i - 1) * n, n), Vec(ctx.eta, n), z,
                 u_out, zdot, s_, each);
  }

  std::unique_ptr<LawKernel> MakeKernel(const NetworkStructure& net) const override {
    if (net.n == 4 && net.m == 2) return std::make_unique<ProposedKernel<4, 2>>(o_, net);
    return std::make_unique<ProposedKernel<Eigen::Dynamic, Eigen::Dynamic>>(o_, net);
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
  ProposedScratch<Eigen::Dynamic, Eigen::Dynamic> s_;  // Evaluate's
  Eigen::VectorXd tn_, sn_, gn_, bx_, ke_, ks_;            // Jacobian's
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
