#include "lib/theorem1/eq20_bound.h"

#include <algorithm>
#include <cmath>

#include <unsupported/Eigen/KroneckerProduct>

#include "lib/theorem1/eq14_step_norm.h"
#include "solvers/linalg/certificates.h"

namespace concord {

namespace {

// The time-invariant blocks of (20): Pbar = diag(P_i), Bbar Bbar^T, r (L + G) ⊗ I, and the norms
// of Pi0's factors |Pbar (Abar - I ⊗ A_0)|, |Pbar (I ⊗ B_0)|.
struct Blocks {
  Eigen::MatrixXd Pbar, BBt, H, rH;
  double pa = 0.0, pb = 0.0, phi_min = INFINITY;
};

Blocks MakeBlocks(const Scenario& s, const Platoon& platoon, int n, int m, int N) {
  Blocks b;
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
  b.rH = Eigen::kroneckerProduct(b.H * s.law.Robots("r").all, Eigen::MatrixXd::Identity(n, n));
  b.pa = linalg::SpectralNorm(b.Pbar * Ad);
  b.pb = linalg::SpectralNorm(b.Pbar * B0);
  const PerRobot phi = s.law.Robots("phi");
  for (int i = 1; i <= N; ++i) b.phi_min = std::min(b.phi_min, phi.at(i));
  return b;
}

}  // namespace

BoundSeries BoundAlong(const Scenario& s, const SimulationResult& r, double qbar_min) {
  ClosedLoopSamples at(s, r);
  const Platoon& platoon = at.platoon();
  const StateLayout& layout = at.layout();
  const int n = r.n, m = r.m, N = r.followers;
  const int ic = at.coupling(), ib = at.feedback();
  const Blocks b = MakeBlocks(s, platoon, n, m, N);
  BoundSeries out;
  Eigen::VectorXd xi(n * N), x(n * N), f(n * N), cw(N), cg(N);
  Eigen::MatrixXd betaI = Eigen::MatrixXd::Identity(n * N, n * N), g2 = betaI;
  for (std::size_t k = 0; k < at.count(); ++k) {
    at.At(k);
    const double* y = at.y();
    double cg_f = 0.0, c1_f = 0.0;
    for (int i = 1; i <= N; ++i) {
      const Agent& a = platoon.followers[i - 1];
      for (int j = 0; j < n; ++j) {
        xi(n * (i - 1) + j) = at.Xi(i, j);
        x(n * (i - 1) + j) = y[layout.Robot(i, j)];
      }
      // f_i: the state derivative less its fault-free part
      Eigen::VectorXd fi = Eigen::Map<const Eigen::VectorXd>(at.ydot() + layout.RobotOffset(i), n) -
                           a.A * Eigen::Map<const Eigen::VectorXd>(y + layout.RobotOffset(i), n) -
                           a.B * Eigen::Map<const Eigen::VectorXd>(at.u() + m * (i - 1), m);
      f.segment(n * (i - 1), n) = fi;
      const double* z = y + layout.AdaptiveOffset(i);
      const double c = ic >= 0 ? z[ic] : 1.0, beta = ib >= 0 ? z[ib] : 1.0;
      const Eigen::VectorXd xii = xi.segment(n * (i - 1), n);
      const double w = xii.dot(platoon.gains.robots.at(i).P * xii);
      cw(i - 1) = c + w;
      cg(i - 1) = c - s.lyapunov.gamma1.at(i);
      cg_f += cg(i - 1) * cg(i - 1);
      c1_f += (c - 1.0) * (c - 1.0);
      betaI.block(n * (i - 1), n * (i - 1), n, n).diagonal().setConstant(beta);
      g2.block(n * (i - 1), n * (i - 1), n, n).diagonal().setConstant(1.0 - s.lyapunov.gamma2.at(i) / beta);
    }
    const double xn = xi.norm();
    const Eigen::MatrixXd MR = betaI * b.Pbar * b.BBt * (b.rH * g2 - Eigen::MatrixXd::Identity(n * N, n * N));
    const double Rt = 2.0 * xn * linalg::SpectralNorm(MR) * x.norm();
    const double Ft = 2.0 * xn * (b.Pbar * f).norm();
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
    out.step14.push_back(Step14Norm(cw, cg, b.H));
  }
  return out;
}

}  // namespace concord
