#include "lib/theorem1/lyapunov.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <unsupported/Eigen/KroneckerProduct>

#include "lib/network/network.h"
#include "solvers/linalg/certificates.h"

namespace concord {

double FixedNetworkUntil(const SimulationResult& r) {
  double until = std::numeric_limits<double>::infinity();
  for (const auto& iso : r.events.isolations) until = std::min(until, iso.t);
  for (const auto& e : r.events.edits)
    if (!e.applied.empty()) until = std::min(until, e.t);
  return until;
}

LyapunovSeries LyapunovAlong(const Scenario& s, const SimulationResult& r) {
  const Platoon platoon = BuildPlatoon(s);
  auto law = MakeLaw(s.law, r.n, r.m);
  PlatoonSystem sys(platoon, *law);
  const int n = r.n, N = r.followers;
  const int ic = law->AdaptiveIndex(AdaptiveRole::kCouplingGain);
  const int ib = law->AdaptiveIndex(AdaptiveRole::kFeedbackGain);
  const Trajectory& tr = r.trajectory;
  LyapunovSeries out;
  std::vector<double> ydot(sys.StateSize());
  Eigen::VectorXd xi(n), xid(n);
  const double until = FixedNetworkUntil(r);
  for (std::size_t k = 0; k < tr.size() && tr.t[k] < until; ++k) {
    const double t = tr.t[k];
    const double* y = tr.y.data() + k * tr.state_size;
    const double h = 1e-9 * std::max(1.0, std::abs(t));
    sys.BeginSegment(t, t + h);  // the piece just after t
    sys.Rhs(t, y, ydot.data());
    double V = 0.0, Vd = 0.0;
    for (int i = 1; i <= N; ++i) {
      const Agent& a = platoon.followers[i - 1];
      const Eigen::MatrixXd& P = platoon.gains.robots.at(i).P;
      for (int j = 0; j < n; ++j) {
        xi(j) = y[sys.RobotOffset(i) + j] - y[j] - a.offset(j);
        xid(j) = ydot[sys.RobotOffset(i) + j] - ydot[j];
      }
      V += xi.dot(P * xi);
      Vd += xi.dot((P + P.transpose()) * xid);
      const double* z = y + sys.AdaptiveOffset(i);
      const double* zd = ydot.data() + sys.AdaptiveOffset(i);
      if (ic >= 0) {
        const double d = z[ic] - s.lyapunov.gamma1.at(i);
        V += d * d;
        Vd += 2.0 * d * zd[ic];
      }
      if (ib >= 0) {
        const double d = z[ib] - s.lyapunov.gamma2.at(i);
        V += d * d;
        Vd += 2.0 * d * zd[ib];
      }
    }
    out.t.push_back(t);
    out.V.push_back(V);
    out.Vdot.push_back(Vd);
  }
  return out;
}

BoundSeries BoundAlong(const Scenario& s, const SimulationResult& r, double qbar_min) {
  const Platoon platoon = BuildPlatoon(s);
  auto law = MakeLaw(s.law, r.n, r.m);
  PlatoonSystem sys(platoon, *law);
  const int n = r.n, m = r.m, N = r.followers;
  const int ic = law->AdaptiveIndex(AdaptiveRole::kCouplingGain);
  const int ib = law->AdaptiveIndex(AdaptiveRole::kFeedbackGain);
  // Time-invariant blocks.
  Eigen::MatrixXd Pbar = Eigen::MatrixXd::Zero(n * N, n * N), BBt = Eigen::MatrixXd::Zero(n * N, n * N);
  Eigen::MatrixXd Ad = Eigen::MatrixXd::Zero(n * N, n * N), B0 = Eigen::MatrixXd::Zero(n * N, m * N);
  for (int i = 0; i < N; ++i) {
    const Agent& a = platoon.followers[i];
    Pbar.block(n * i, n * i, n, n) = platoon.gains.robots.at(i + 1).P;
    BBt.block(n * i, n * i, n, n) = a.B * a.B.transpose();
    Ad.block(n * i, n * i, n, n) = a.A - platoon.leader.A;
    B0.block(n * i, m * i, n, m) = platoon.leader.B;
  }
  const Eigen::MatrixXd H = platoon.graph.H();
  const Eigen::MatrixXd rH = Eigen::kroneckerProduct(H * s.law.Robots("r").all, Eigen::MatrixXd::Identity(n, n));
  const double pa = linalg::SpectralNorm(Pbar * Ad), pb = linalg::SpectralNorm(Pbar * B0);
  double phi_min = INFINITY;
  const PerRobot phi = s.law.Robots("phi");
  for (int i = 1; i <= N; ++i) phi_min = std::min(phi_min, phi.at(i));
  BoundSeries out;
  std::vector<double> ydot(sys.StateSize());
  Eigen::VectorXd xi(n * N), x(n * N), f(n * N);
  Eigen::MatrixXd betaI = Eigen::MatrixXd::Identity(n * N, n * N), g2 = betaI;
  Eigen::MatrixXd cw = Eigen::MatrixXd::Zero(N, N), cg = cw;
  const Trajectory& tr = r.trajectory;
  const double until = FixedNetworkUntil(r);
  for (std::size_t k = 0; k < tr.size() && tr.t[k] < until; ++k) {
    const double t = tr.t[k];
    const double* y = tr.y.data() + k * tr.state_size;
    sys.BeginSegment(t, t + 1e-9 * std::max(1.0, std::abs(t)));
    sys.Rhs(t, y, ydot.data());
    double cg_f = 0.0, c1_f = 0.0;
    for (int i = 1; i <= N; ++i) {
      const Agent& a = platoon.followers[i - 1];
      for (int j = 0; j < n; ++j) {
        xi(n * (i - 1) + j) = y[sys.RobotOffset(i) + j] - y[j] - a.offset(j);
        x(n * (i - 1) + j) = y[sys.RobotOffset(i) + j];
      }
      // f_i: the state derivative less its fault-free part
      Eigen::VectorXd fi = Eigen::Map<const Eigen::VectorXd>(ydot.data() + sys.RobotOffset(i), n) -
                           a.A * Eigen::Map<const Eigen::VectorXd>(y + sys.RobotOffset(i), n) -
                           a.B * Eigen::Map<const Eigen::VectorXd>(r.trajectory.u.data() + k * tr.inputs + m * (i - 1), m);
      f.segment(n * (i - 1), n) = fi;
      const double* z = y + sys.AdaptiveOffset(i);
      const double c = ic >= 0 ? z[ic] : 1.0, beta = ib >= 0 ? z[ib] : 1.0;
      const Eigen::VectorXd xii = xi.segment(n * (i - 1), n);
      const double w = xii.dot(platoon.gains.robots.at(i).P * xii);
      cw(i - 1, i - 1) = c + w;
      cg(i - 1, i - 1) = c - s.lyapunov.gamma1.at(i);
      cg_f += cg(i - 1, i - 1) * cg(i - 1, i - 1);
      c1_f += (c - 1.0) * (c - 1.0);
      betaI.block(n * (i - 1), n * (i - 1), n, n).diagonal().setConstant(beta);
      g2.block(n * (i - 1), n * (i - 1), n, n).diagonal().setConstant(1.0 - s.lyapunov.gamma2.at(i) / beta);
    }
    const double xn = xi.norm();
    const Eigen::MatrixXd MR = betaI * Pbar * BBt * (rH * g2 - Eigen::MatrixXd::Identity(n * N, n * N));
    const double Rt = 2.0 * xn * linalg::SpectralNorm(MR) * x.norm();
    const double Ft = 2.0 * xn * (Pbar * f).norm();
    const double x0n2 = N * Eigen::Map<const Eigen::VectorXd>(y, n).squaredNorm();
    const double u0n2 = N * platoon.leader_u.squaredNorm();
    const double Pi0 = pa * pa * x0n2 + pb * pb * u0n2;
    const double qt = qbar_min * xn * xn;
    const double pt = 2.0 * phi_min * std::sqrt(cg_f) * c1_f;
    out.t.push_back(t);
    out.xi_norm2.push_back(xn * xn);
    out.q_term.push_back(qt);
    out.phi_term.push_back(pt);
    out.R.push_back(Rt);
    out.F.push_back(Ft);
    out.Pi0.push_back(Pi0);
    out.margin.push_back(-(-qt + 2.0 * xn * xn - pt - Rt + Ft + Pi0));
    out.step14.push_back(linalg::SpectralNorm(cw * H + cg * H * H));
  }
  return out;
}

}  // namespace concord
