// The paper's law (4): two adaptive gains c_i and beta_i.
#include <memory>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "lib/laws/kernel.h"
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

// The law's part of a robot's record in the network's sweep (lib/laws/kernel.h): P, Gamma, K, r
// and phi. B is the network's (it drives the drift too).
template <int Nn, int Mm>
class ProposedRecord {
 public:
  static constexpr int kAdaptive = 2;
  ProposedRecord(const NetworkStructure& net, const ProposedOptions& o) : o_(o), net_(net), s_(net.n, net.m) {}
  int Slots() const { return 2 * net_.n * net_.n + net_.m * net_.n + 2; }
  void Pack(int i, double* out) const {
    const AgentGains& gains = *net_.gains[i - 1];
    for (const Eigen::MatrixXd* M : {&gains.P, &gains.Gamma}) {
      const Eigen::MatrixXd& S = M->size() ? *M : Eigen::MatrixXd::Zero(net_.n, net_.n).eval();
      out = PackMatrix(S, out);
    }
    out = PackMatrix(gains.K, out);
    out[0] = o_.r.at(i);
    out[1] = o_.phi.at(i);
  }
  template <class MatB, class Vec, class Each>
  void Evaluate(const double* rec, double g, const MatB& B, const Vec& x, const Vec& xi, const Vec& eta,
                const double* z, double* u, double* zdot, Each&& each) {
    const int n = net_.n, m = net_.m;
    const Eigen::Map<const Eigen::Matrix<double, Nn, Nn>> P(rec, n, n), G(rec + n * n, n, n);
    const Eigen::Map<const Eigen::Matrix<double, Mm, Nn>> K(rec + 2 * n * n, m, n);
    rec += 2 * n * n + m * n;
    if constexpr (Nn == Eigen::Dynamic) {
      ProposedCore(o_, rec[0], rec[1], g, net_.followers, P, K, G, B, x, xi, eta, z, u, zdot, s_, each);
    } else {  // on the stack, where the compiler keeps it in registers
      ProposedScratch<Nn, Mm> s(n, m);
      ProposedCore(o_, rec[0], rec[1], g, net_.followers, P, K, G, B, x, xi, eta, z, u, zdot, s, each);
    }
  }

  // Two robots, one per lane (lib/laws/kernel.h), by ProposedCore's expressions in its order.
  bool PairsOk() const { return o_.sum_form == ProposedOptions::SumForm::kEta; }
  void EvaluatePair(const double* rec, const lanes::Lane* B, const lanes::Lane* x, const lanes::Lane* xi,
                    const lanes::Lane* eta, const lanes::Lane* z, lanes::Lane* u, lanes::Lane* zdot) const {
    using lanes::Lane;
    const Lane c = z[0], beta = z[1];
    const Lane* v = o_.w_source == ProposedOptions::WSource::kEta ? eta : xi;
    Lane tn[4], bx[2], ke[2];
    lanes::MatVecRec<4, 4>(rec, v, tn);  // P
    const Lane w = lanes::Dot4(v, tn);
    lanes::TransposedMatVec42(B, x, bx);
    lanes::MatVecRec<2, 4>(rec + 2 * 32, eta, ke);  // K
    const Lane cw = c + w;
    u[0] = beta * bx[0] + cw * ke[0];
    u[1] = beta * bx[1] + cw * ke[1];
    const Lane r = lanes::Load(rec + 2 * 40), phi = lanes::Load(rec + 2 * 41), c1 = c - lanes::Set1(1.0);
    const Lane leak = o_.leakage == ProposedOptions::Leakage::kLinear ? lanes::Neg(phi) * c1 : (lanes::Neg(phi) * c1) * c1;
    lanes::MatVecRec<4, 4>(rec + 2 * 16, eta, tn);  // Gamma
    zdot[0] = leak + lanes::Dot4(eta, tn);
    zdot[1] = r * lanes::Dot2(bx, ke);
  }

 private:
  ProposedOptions o_;
  NetworkStructure net_;
  ProposedScratch<Nn, Mm> s_;  // dynamic sizes: allocated once
};

class ProposedLaw final : public ControlLaw {
 public:
  ProposedLaw(const ProposedOptions& o, const LawOptions& all, int n, int m)
      : o_(o), gains_from_(all.gains_from), s_(n, m), js_(n, m) {}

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
    return MakeFusedKernel<ProposedRecord>(net, o_);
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
    if (ctx.agent->n() == 4 && ctx.agent->m() == 2) {
      ProposedScratch<4, 2> s(4, 2);  // on the stack: fixed-size code, registers
      Partials<4, 2>(ctx, z, J, s);
    } else {
      Partials<Eigen::Dynamic, Eigen::Dynamic>(ctx, z, J, js_);
    }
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

  // The partials of (4) at (ctx, z), with n and m at compile time where they are (Nn, Mm): one
  // code for the 4-state agents and every other size. s: n- and m-vectors of scratch.
  template <int Nn, int Mm>
  void Partials(const RobotContext& ctx, const double* z, LawJacobian& Jd, ProposedScratch<Nn, Mm>& s) const {
    using Vec = Eigen::Map<const Eigen::Matrix<double, Nn, 1>>;
    const int n = ctx.agent->n(), m = ctx.agent->m();
    const int i = ctx.i;
    LawJacobianView<Nn, Mm, Nn == Eigen::Dynamic ? Eigen::Dynamic : 2> J(Jd);
    const Vec x(ctx.x, n), eta(ctx.eta, n), xi(ctx.xi_all + (i - 1) * n, n);
    const Eigen::Map<const Eigen::Matrix<double, Nn, Mm>> B(ctx.agent->B.data(), n, m);
    const Eigen::Map<const Eigen::Matrix<double, Nn, Nn>> P(ctx.gains->P.data(), n, n);
    const Eigen::Map<const Eigen::Matrix<double, Mm, Nn>> K(ctx.gains->K.data(), m, n);
    const Eigen::Map<const Eigen::Matrix<double, Nn, Nn>> Gamma(ctx.gains->Gamma.data(), n, n);
    const double c = z[kC], beta = z[kBeta];
    auto& tn = s.tn;
    auto& sn = s.sn;
    auto& bx = s.bx;
    auto& ke = s.ke;
    auto& ks = s.ks;

    // u = beta B^T x + (c + w) K eta
    const bool w_eta = o_.w_source == ProposedOptions::WSource::kEta;
    const Vec& v = w_eta ? eta : xi;
    tn.noalias() = P * v;
    const double w = v.dot(tn);
    tn.noalias() += P.transpose() * v;  // (dw/dv)^T
    bx.noalias() = B.transpose() * x;
    ke.noalias() = K * eta;
    J.du_dx = beta * B.transpose();
    J.du_deta = (c + w) * K;
    if (w_eta) {
      J.du_deta.noalias() += ke * tn.transpose();
    } else {
      J.du_dxi.noalias() = ke * tn.transpose();
    }
    J.du_dz.col(kC) = ke;
    J.du_dz.col(kBeta) = bx;

    // cdot = L(c) + S_c; betadot = r x^T B K s_beta
    const double phi = o_.phi.at(i), r = o_.r.at(i);
    J.dzdot_dz(kC, kC) = o_.leakage == ProposedOptions::Leakage::kLinear ? -phi : -2.0 * phi * (c - 1.0);
    auto& gn = s.sn;  // (d(bx^T K s)/ds)^T, in sn until the printed form's sums need it
    gn.noalias() = K.transpose() * bx;
    J.dzdot_deta.row(kBeta) = r * gn.transpose();
    if (o_.sum_form == ProposedOptions::SumForm::kPrinted) {
      const double g = ctx.graph->g(i);
      const double rg = r * (ctx.followers - 2) * g;
      J.dzdot_dxi.row(kBeta) = rg * gn.transpose();
      int k = 0;
      for (const auto& nb : ctx.graph->InNeighbours(i)) {
        const Vec xj(ctx.xi_all + (nb.j - 1) * n, n);
        sn = (xi - xj) + g * xi;  // e_ij = rel_ij + g_i xi_i
        tn.noalias() = Gamma * sn;
        tn.noalias() += Gamma.transpose() * sn;
        J.dzdot_drel(k++).row(kC) = nb.w * tn.transpose();
        J.dzdot_dxi.row(kC) += (nb.w * g) * tn.transpose();
      }
      sn = eta + (ctx.followers - 2) * g * xi;
      ks.noalias() = K * sn;
    } else {
      tn.noalias() = Gamma * eta;
      tn.noalias() += Gamma.transpose() * eta;
      J.dzdot_deta.row(kC) = tn.transpose();
      ks = ke;
    }
    tn.noalias() = B * ks;
    J.dzdot_dx.row(kBeta) = r * tn.transpose();
  }

 private:
  ProposedOptions o_;
  std::string gains_from_;
  static constexpr int kC = 0, kBeta = 1;  // z = [c, beta]
  ProposedScratch<Eigen::Dynamic, Eigen::Dynamic> s_;   // Evaluate's
  ProposedScratch<Eigen::Dynamic, Eigen::Dynamic> js_;  // Jacobian's (dynamic sizes)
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
