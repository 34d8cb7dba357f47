#include "lib/theorem1/eq20_bound.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include <unsupported/Eigen/KroneckerProduct>

#include "lib/theorem1/eq14_step_norm.h"
#include "lib/theorem1/norm_bracket.h"
#include "solvers/common/errors.h"
#include "solvers/linalg/certificates.h"

namespace concord {

namespace {

// The time-invariant blocks of (20): Pbar = diag(P_i), Bbar Bbar^T, r (L + G) ⊗ I, and the norms
// of Pi0's factors |Pbar (Abar - I ⊗ A_0)|, |Pbar (I ⊗ B_0)|. Up to kDenseBoundUpTo followers
// as dense nN x nN matrices (the paper's numbers, bit for bit); above, per robot blocks and the
// sparse H, every norm by Lanczos on products (block diagonal norms are the largest block's).
struct Blocks {
  bool dense = true;
  Eigen::MatrixXd Pbar, BBt, H, rH;      // dense path
  std::vector<double> PBBt, PBBtT;       // sparse path: P_i B_i B_i^T and its transpose, n x n each
  Eigen::VectorXd pbb_norm;              // sparse path: |P_i B_i B_i^T|
  SparseMatrix Hs, Hts, H2, H_on_union;  // sparse path: H, H^T, H H and H on the pattern of H + H H
  double r = 1.0, pa = 0.0, pb = 0.0, phi_min = INFINITY;
  Eigen::VectorXd warm_r, warm_14;       // the previous sample's singular vectors
};

void DenseBlocks(const Platoon& platoon, int n, int m, int N, Blocks& b) {
  b.Pbar = Eigen::MatrixXd::Zero(n * N, n * N);
  b.BBt = Eigen::MatrixXd::Zero(n * N, n * N);
  Eigen::MatrixXd Ad = Eigen::MatrixXd::Zero(n * N, n * N), B0 = Eigen::MatrixXd::Zero(n * N, m * N);
  for (int i = 0; i < N; ++i) {
    const Agent& a = platoon.followers[i];
    b.Pbar.block(n * i, n * i, n, n) = platoon.gains.robots.at(i + 1).P;
    b.BBt.block(n * i, n * i, n, n) = a.B * a.B.transpose();
    Ad.block(n * i, n * i, n, n) = a.A - platoon.leader.A;
    B0.block(n * i, m * i, n, m) = platoon.leader.B;
  }
  b.H = platoon.graph.H();
  b.rH = Eigen::kroneckerProduct(b.H * b.r, Eigen::MatrixXd::Identity(n, n));
  b.pa = linalg::SpectralNorm(b.Pbar * Ad);
  b.pb = linalg::SpectralNorm(b.Pbar * B0);
}

void SparseBlocks(const Platoon& platoon, int n, int N, Blocks& b) {
  b.dense = false;
  b.PBBt.resize(static_cast<std::size_t>(N) * n * n);
  b.PBBtT.resize(b.PBBt.size());
  b.pbb_norm.resize(N);
  for (int i = 0; i < N; ++i) {
    const Agent& a = platoon.followers[i];
    const Eigen::MatrixXd& P = platoon.gains.robots.at(i + 1).P;
    const Eigen::MatrixXd pbb = P * (a.B * a.B.transpose());
    Eigen::Map<Eigen::MatrixXd>(b.PBBt.data() + std::size_t(i) * n * n, n, n) = pbb;
    Eigen::Map<Eigen::MatrixXd>(b.PBBtT.data() + std::size_t(i) * n * n, n, n) = pbb.transpose();
    b.pbb_norm(i) = linalg::SpectralNorm(pbb);
    b.pa = std::max(b.pa, linalg::SpectralNorm(P * (a.A - platoon.leader.A)));
    b.pb = std::max(b.pb, linalg::SpectralNorm(P * platoon.leader.B));
  }
  b.Hs = SparseH(platoon.graph);
  b.Hts = b.Hs.transpose();
  // H and H H on one pattern (their union), for step (14)'s bound entry by entry.
  const SparseMatrix H2 = b.Hs * b.Hs;
  b.H_on_union = b.Hs + 0.0 * H2;
  b.H2 = H2 + 0.0 * b.Hs;
  b.H_on_union.makeCompressed();
  b.H2.makeCompressed();
  CONCORD_THROW_UNLESS(b.H_on_union.nonZeros() == b.H2.nonZeros() &&
                           std::equal(b.H2.innerIndexPtr(), b.H2.innerIndexPtr() + b.H2.nonZeros(),
                                      b.H_on_union.innerIndexPtr()) &&
                           std::equal(b.H2.outerIndexPtr(), b.H2.outerIndexPtr() + N + 1, b.H_on_union.outerIndexPtr()),
                       "BoundAlong: H and H H on one pattern");
}

Blocks MakeBlocks(const Scenario& s, const Platoon& platoon, int n, int m, int N, int dense_up_to) {
  Blocks b;
  b.r = s.law.Robots("r").all;
  if (N <= dense_up_to) DenseBlocks(platoon, n, m, N, b);
  else SparseBlocks(platoon, n, N, b);
  const PerRobot phi = s.law.Robots("phi");
  for (int i = 1; i <= N; ++i) b.phi_min = std::min(b.phi_min, phi.at(i));
  return b;
}

// y = M_R x and y = M_R^T x, M_R = (beta ⊗ I) Pbar Bbar Bbar^T (r (H ⊗ I) (g2 ⊗ I) - I), robot by
// robot over the columns of the sparse H^T (row i of H) and H: D = n fixed (4) or Dynamic.
template <int D>
struct MRProducts {
  using Vec = Eigen::Matrix<double, D, 1>;
  using Mat = Eigen::Matrix<double, D, D>;
  const Blocks& b;
  const Eigen::VectorXd &beta, &g2;
  int n;
  std::vector<double> w;  // M^T: the n x N blocks beta_i (P_i B_i B_i^T)^T z_i
  Eigen::Map<const Vec> In(const double* x, int i) const { return Eigen::Map<const Vec>(x + std::size_t(i) * n, n); }
  Eigen::Map<const Mat> Block(const std::vector<double>& v, int i) const {
    return Eigen::Map<const Mat>(v.data() + std::size_t(i) * n * n, n, n);
  }
  void M(const double* x, double* y) const {
    Vec u(n);
    for (int i = 0; i < b.Hts.outerSize(); ++i) {
      u.setZero();
      for (SparseMatrix::InnerIterator it(b.Hts, i); it; ++it) u.noalias() += (it.value() * g2(it.row())) * In(x, it.row());
      u = b.r * u - In(x, i);
      Eigen::Map<Vec>(y + std::size_t(i) * n, n).noalias() = beta(i) * (Block(b.PBBt, i) * u);
    }
  }
  void MT(const double* z, double* y) {
    w.resize(std::size_t(b.Hs.cols()) * n);
    for (int i = 0; i < b.Hs.cols(); ++i)
      Eigen::Map<Vec>(w.data() + std::size_t(i) * n, n).noalias() = beta(i) * (Block(b.PBBtT, i) * In(z, i));
    Vec u(n);
    for (int i = 0; i < b.Hs.outerSize(); ++i) {
      u.setZero();
      for (SparseMatrix::InnerIterator it(b.Hs, i); it; ++it) u.noalias() += it.value() * In(w.data(), it.row());
      Eigen::Map<Vec>(y + std::size_t(i) * n, n) = (b.r * g2(i)) * u - In(w.data(), i);
    }
  }
};

// A certified upper bound of |M_R|: |M_R| <= |T| with T_ij = |beta_i| |P_i B_i B_i^T| |r H_ij g2_j - delta_ij|
// (the norm of a block matrix is at most that of its blocks' norms); x from the right vector v.
// T^T T x from one pass over the columns of H for |A| x, one for |A|^T (w o w o |A| x).
double MRUpper(const Blocks& b, const Eigen::VectorXd& beta, const Eigen::VectorXd& g2, int n, const Eigen::VectorXd& v) {
  const int N = static_cast<int>(beta.size());
  const Eigen::VectorXd w = beta.cwiseAbs().cwiseProduct(b.pbb_norm);
  auto gram = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) {
    Eigen::VectorXd tx = Eigen::VectorXd::Zero(N);
    for (int j = 0; j < N; ++j) {  // column j of H: rows i with H_ij
      bool diagonal = false;
      for (SparseMatrix::InnerIterator it(b.Hs, j); it; ++it) {
        diagonal = diagonal || it.row() == j;
        tx(it.row()) += std::abs(b.r * it.value() * g2(j) - (it.row() == j ? 1.0 : 0.0)) * x(j);
      }
      if (!diagonal) tx(j) += x(j);
    }
    tx = w.cwiseProduct(w.cwiseProduct(tx));  // w o (T x): T^T u = |A|^T (w o u), T = diag(w) |A|
    y.setZero(N);
    for (int j = 0; j < N; ++j) {
      bool diagonal = false;
      for (SparseMatrix::InnerIterator it(b.Hs, j); it; ++it) {
        diagonal = diagonal || it.row() == j;
        y(j) += std::abs(b.r * it.value() * g2(j) - (it.row() == j ? 1.0 : 0.0)) * tx(it.row());
      }
      if (!diagonal) y(j) += tx(j);
    }
  };
  Eigen::VectorXd x(N);
  for (int i = 0; i < N; ++i) x(i) = v.segment(std::size_t(i) * n, n).norm();
  return NonnegativeNormBound(gram, x);
}

template <int D>
NormDecision MRNormOf(Blocks& b, const Eigen::VectorXd& beta, const Eigen::VectorXd& g2, int n,
                      const std::function<bool(double)>& decides, double loose) {
  const int N = static_cast<int>(beta.size());
  MRProducts<D> p{b, beta, g2, n, {}};
  return DecideNorm(
      n * N, n * N, [&](const double* x, double* y) { p.M(x, y); }, [&](const double* z, double* y) { p.MT(z, y); },
      [&](const Eigen::VectorXd& v) { return MRUpper(b, beta, g2, n, v); }, decides, &b.warm_r, loose);
}

// sigma_max(M_R) on the sparse path, decided for the sign of margin(t).
NormDecision SparseMRNorm(Blocks& b, const Eigen::VectorXd& beta, const Eigen::VectorXd& g2, int n,
                          const std::function<bool(double)>& decides, double loose) {
  return n == 4 ? MRNormOf<4>(b, beta, g2, n, decides, loose) : MRNormOf<Eigen::Dynamic>(b, beta, g2, n, decides, loose);
}

// The dense path's two network norms of one sample: sigma_max(M_R) and the norm of step (14).
std::pair<double, double> DenseNorms(const Blocks& b, const Eigen::VectorXd& beta, const Eigen::VectorXd& g2,
                                     const Eigen::VectorXd& cw, const Eigen::VectorXd& cg, int n) {
  const int nN = static_cast<int>(b.Pbar.rows());
  Eigen::MatrixXd betaI = Eigen::MatrixXd::Identity(nN, nN), g2I = betaI;
  for (int i = 0; i < beta.size(); ++i) {
    betaI.block(n * i, n * i, n, n).diagonal().setConstant(beta(i));
    g2I.block(n * i, n * i, n, n).diagonal().setConstant(g2(i));
  }
  const Eigen::MatrixXd MR = betaI * b.Pbar * b.BBt * (b.rH * g2I - Eigen::MatrixXd::Identity(nN, nN));
  return {linalg::SpectralNorm(MR), Step14Norm(cw, cg, b.H)};
}

// One sample's terms of (20) other than R (R = r_factor * sigma_max(M_R)).
struct SampleTerms {
  double qt, xn, pt, Ft, Pi0, r_factor;
  double Margin(double sigma) const {
    const double Rt = r_factor * sigma;
    return -(-qt + 2.0 * xn * xn - pt - Rt + Ft + Pi0);
  }
};

// How each norm was decided, counted.
void Count(const NormDecision& d, std::size_t& certified, std::size_t& lanczos, std::size_t& refined) {
  certified += d.stage != NormStage::kEstimate;
  lanczos += d.stage != NormStage::kBracket;
  refined += d.stage == NormStage::kStrictBracket || d.stage == NormStage::kEstimate;
}

// The sparse path's norms of one sample, each decided for its check (norm_bracket.h).
std::pair<double, double> SparseNorms(Blocks& b, const Eigen::VectorXd& beta, const Eigen::VectorXd& g2,
                                      const Eigen::VectorXd& cw, const Eigen::VectorXd& cg, int n,
                                      const SampleTerms& terms, double loose, BoundSeries& out) {
  const NormDecision mr = SparseMRNorm(b, beta, g2, n, [&](double sigma) { return terms.Margin(sigma) > 0; }, loose);
  const NormDecision s14 = Step14NormDecided(cw, cg, b.Hs, b.Hts, b.H_on_union, b.H2, &b.warm_14, loose);
  Count(mr, out.r_certified, out.r_lanczos, out.r_refined);
  Count(s14, out.step14_certified, out.step14_lanczos, out.step14_refined);
  out.products += mr.products + s14.products;
  return {mr.value, s14.value};
}

}  // namespace

struct BoundStream::State {
  const Scenario& s;
  double qbar_min, loose_tolerance;
  Blocks b;
  BoundSeries out;
  Eigen::VectorXd xi, x, f, cw, cg, beta, g2;
};

BoundStream::BoundStream(const Scenario& s, const ClosedLoopSamples& at, double qbar_min, int dense_up_to,
                         double loose_tolerance) {
  const int n = at.layout().n(), N = at.layout().followers();
  const int m = at.inputs();
  state_ = std::unique_ptr<State>(new State{s, qbar_min, loose_tolerance, MakeBlocks(s, at.platoon(), n, m, N, dense_up_to),
                                            {}, Eigen::VectorXd(n * N), Eigen::VectorXd(n * N), Eigen::VectorXd(n * N),
                                            Eigen::VectorXd(N), Eigen::VectorXd(N), Eigen::VectorXd(N), Eigen::VectorXd(N)});
  state_->out.iterative = !state_->b.dense;
  state_->out.loose_tolerance = state_->b.dense ? 0.0 : loose_tolerance;
}

BoundStream::~BoundStream() = default;

BoundSeries& BoundStream::series() { return state_->out; }

void BoundStream::Add(const ClosedLoopSamples& at) {
  const Scenario& s = state_->s;
  Blocks& b = state_->b;
  BoundSeries& out = state_->out;
  const double qbar_min = state_->qbar_min, loose_tolerance = state_->loose_tolerance;
  Eigen::VectorXd &xi = state_->xi, &x = state_->x, &f = state_->f, &cw = state_->cw, &cg = state_->cg,
                  &beta = state_->beta, &g2 = state_->g2;
  const Platoon& platoon = at.platoon();
  const StateLayout& layout = at.layout();
  const int n = layout.n(), N = layout.followers();
  const int m = at.inputs();
  const int ic = at.coupling(), ib = at.feedback();
  const double* y = at.y();
  double cg_f = 0.0, c1_f = 0.0, pf2 = 0.0;  // pf2: |Pbar f|^2 on the sparse path
  for (int i = 1; i <= N; ++i) {
    const Agent& a = platoon.followers[i - 1];
    const Eigen::MatrixXd& P = platoon.gains.robots.at(i).P;
    for (int j = 0; j < n; ++j) {
      xi(n * (i - 1) + j) = at.Xi(i, j);
      x(n * (i - 1) + j) = y[layout.Robot(i, j)];
    }
    // f_i: the state derivative less its fault-free part
    const Eigen::VectorXd fi = Eigen::Map<const Eigen::VectorXd>(at.ydot() + layout.RobotOffset(i), n) -
                               a.A * Eigen::Map<const Eigen::VectorXd>(y + layout.RobotOffset(i), n) -
                               a.B * Eigen::Map<const Eigen::VectorXd>(at.u() + m * (i - 1), m);
    f.segment(n * (i - 1), n) = fi;
    if (!b.dense) pf2 += (P * fi).squaredNorm();
    const double* z = y + layout.AdaptiveOffset(i);
    const double c = ic >= 0 ? z[ic] : 1.0;
    beta(i - 1) = ib >= 0 ? z[ib] : 1.0;
    const Eigen::VectorXd xii = xi.segment(n * (i - 1), n);
    cw(i - 1) = c + xii.dot(P * xii);
    cg(i - 1) = c - s.lyapunov.gamma1.at(i);
    cg_f += cg(i - 1) * cg(i - 1);
    c1_f += (c - 1.0) * (c - 1.0);
    g2(i - 1) = 1.0 - s.lyapunov.gamma2.at(i) / beta(i - 1);
  }
  const double xn = xi.norm();
  const double Ft = 2.0 * xn * (b.dense ? (b.Pbar * f).norm() : std::sqrt(pf2));
  const double x0n2 = N * Eigen::Map<const Eigen::VectorXd>(y + layout.Leader(0), n).squaredNorm();
  const double u0n2 = N * platoon.leader_u.squaredNorm();
  const double Pi0 = b.pa * b.pa * x0n2 + b.pb * b.pb * u0n2;
  const double qt = qbar_min * xn * xn;
  const double pt = 2.0 * b.phi_min * std::sqrt(cg_f) * c1_f;
  const SampleTerms terms{qt, xn, pt, Ft, Pi0, 2.0 * xn * x.norm()};
  const auto [mr, step14] = b.dense ? DenseNorms(b, beta, g2, cw, cg, n)
                                    : SparseNorms(b, beta, g2, cw, cg, n, terms, loose_tolerance, out);
  const double Rt = 2.0 * xn * mr * x.norm();
  out.t.push_back(at.t());
  out.xi_norm2.push_back(xn * xn);
  out.q_term.push_back(qt);
  out.phi_term.push_back(pt);
  out.R.push_back(Rt);
  out.F.push_back(Ft);
  out.Pi0.push_back(Pi0);
  out.margin.push_back(-(-qt + 2.0 * xn * xn - pt - Rt + Ft + Pi0));
  out.step14.push_back(step14);
}

BoundSeries BoundAlong(const Scenario& s, const SimulationResult& r, double qbar_min, int dense_up_to,
                       double loose_tolerance) {
  ClosedLoopSamples at(s, r);
  BoundStream stream(s, at, qbar_min, dense_up_to, loose_tolerance);
  for (std::size_t k = 0; k < at.count(); ++k) {
    at.At(k);
    stream.Add(at);
  }
  return std::move(stream.series());
}

}  // namespace concord
