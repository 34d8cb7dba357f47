#include "lib/theorem1/eq20_bound.h"

#include <algorithm>
#include <cmath>

#include <unsupported/Eigen/KroneckerProduct>

#include "lib/theorem1/eq14_step_norm.h"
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
  std::vector<Eigen::MatrixXd> PBBt;     // sparse path: P_i B_i B_i^T
  SparseMatrix Hs, Hts;                 // sparse path: H, H^T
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

void SparseBlocks(const Platoon& platoon, int N, Blocks& b) {
  b.dense = false;
  b.PBBt.resize(N);
  for (int i = 0; i < N; ++i) {
    const Agent& a = platoon.followers[i];
    const Eigen::MatrixXd& P = platoon.gains.robots.at(i + 1).P;
    b.PBBt[i] = P * (a.B * a.B.transpose());
    b.pa = std::max(b.pa, linalg::SpectralNorm(P * (a.A - platoon.leader.A)));
    b.pb = std::max(b.pb, linalg::SpectralNorm(P * platoon.leader.B));
  }
  b.Hs = SparseH(platoon.graph);
  b.Hts = b.Hs.transpose();
}

Blocks MakeBlocks(const Scenario& s, const Platoon& platoon, int n, int m, int N, int dense_up_to) {
  Blocks b;
  b.r = s.law.Robots("r").all;
  if (N <= dense_up_to) DenseBlocks(platoon, n, m, N, b);
  else SparseBlocks(platoon, N, b);
  const PerRobot phi = s.law.Robots("phi");
  for (int i = 1; i <= N; ++i) b.phi_min = std::min(b.phi_min, phi.at(i));
  return b;
}

// sigma_max(M_R), M_R = (beta ⊗ I) Pbar Bbar Bbar^T (r (H ⊗ I) (g2 ⊗ I) - I), from products:
// with x = vec(X), X n x N, (H ⊗ I) x = vec(X H^T).
double SparseMRNorm(Blocks& b, const Eigen::VectorXd& beta, const Eigen::VectorXd& g2, int n) {
  const int N = static_cast<int>(beta.size());
  Eigen::MatrixXd W(n, N), U(n, N);
  auto m = [&](const double* x, double* y) {
    const Eigen::Map<const Eigen::MatrixXd> X(x, n, N);
    W = X * g2.asDiagonal();
    U.noalias() = b.r * (W * b.Hts);
    U -= X;
    Eigen::Map<Eigen::MatrixXd> Y(y, n, N);
    for (int i = 0; i < N; ++i) Y.col(i).noalias() = beta(i) * (b.PBBt[i] * U.col(i));
  };
  auto mt = [&](const double* z, double* y) {
    const Eigen::Map<const Eigen::MatrixXd> Z(z, n, N);
    for (int i = 0; i < N; ++i) W.col(i).noalias() = beta(i) * (b.PBBt[i].transpose() * Z.col(i));
    U.noalias() = b.r * (W * b.Hs);
    Eigen::Map<Eigen::MatrixXd>(y, n, N) = U * g2.asDiagonal() - W;
  };
  return linalg::SpectralNormOf(n * N, n * N, m, mt, &b.warm_r).value;
}

// The two network norms of one sample: sigma_max(M_R) and the norm of step (14).
std::pair<double, double> SampleNorms(Blocks& b, const Eigen::VectorXd& beta, const Eigen::VectorXd& g2,
                                      const Eigen::VectorXd& cw, const Eigen::VectorXd& cg, int n) {
  if (!b.dense) return {SparseMRNorm(b, beta, g2, n), Step14NormSparse(cw, cg, b.Hs, b.Hts, &b.warm_14).value};
  const int nN = static_cast<int>(b.Pbar.rows());
  Eigen::MatrixXd betaI = Eigen::MatrixXd::Identity(nN, nN), g2I = betaI;
  for (int i = 0; i < beta.size(); ++i) {
    betaI.block(n * i, n * i, n, n).diagonal().setConstant(beta(i));
    g2I.block(n * i, n * i, n, n).diagonal().setConstant(g2(i));
  }
  const Eigen::MatrixXd MR = betaI * b.Pbar * b.BBt * (b.rH * g2I - Eigen::MatrixXd::Identity(nN, nN));
  return {linalg::SpectralNorm(MR), Step14Norm(cw, cg, b.H)};
}

}  // namespace

BoundSeries BoundAlong(const Scenario& s, const SimulationResult& r, double qbar_min, int dense_up_to) {
  ClosedLoopSamples at(s, r);
  const Platoon& platoon = at.platoon();
  const StateLayout& layout = at.layout();
  const int n = r.n, m = r.m, N = r.followers;
  const int ic = at.coupling(), ib = at.feedback();
  Blocks b = MakeBlocks(s, platoon, n, m, N, dense_up_to);
  BoundSeries out;
  Eigen::VectorXd xi(n * N), x(n * N), f(n * N), cw(N), cg(N), beta(N), g2(N);
  for (std::size_t k = 0; k < at.count(); ++k) {
    at.At(k);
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
    const auto [mr, step14] = SampleNorms(b, beta, g2, cw, cg, n);
    const double Rt = 2.0 * xn * mr * x.norm();
    const double Ft = 2.0 * xn * (b.dense ? (b.Pbar * f).norm() : std::sqrt(pf2));
    const double x0n2 = N * Eigen::Map<const Eigen::VectorXd>(y + layout.Leader(0), n).squaredNorm();
    const double u0n2 = N * platoon.leader_u.squaredNorm();
    const double Pi0 = b.pa * b.pa * x0n2 + b.pb * b.pb * u0n2;
    const double qt = qbar_min * xn * xn;
    const double pt = 2.0 * b.phi_min * std::sqrt(cg_f) * c1_f;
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
  return out;
}

}  // namespace concord
