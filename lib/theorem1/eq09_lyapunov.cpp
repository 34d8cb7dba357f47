#include "lib/theorem1/eq09_lyapunov.h"

#include <Eigen/Dense>

namespace concord {

namespace {

// (z - gamma)^2 and its derivative 2 (z - gamma) z'.
void AddAdaptiveTerm(double z, double zdot, double gamma, double& V, double& Vdot) {
  const double d = z - gamma;
  V += d * d;
  Vdot += 2.0 * d * zdot;
}

}  // namespace

void AppendLyapunov(const Scenario& s, const ClosedLoopSamples& at, LyapunovSeries& out) {
  const StateLayout& layout = at.layout();
  const int n = layout.n(), N = layout.followers();
  const int ic = at.coupling(), ib = at.feedback();
  Eigen::VectorXd xi(n), xid(n);
  const double* y = at.y();
  const double* ydot = at.ydot();
  double V = 0.0, Vd = 0.0;
  for (int i = 1; i <= N; ++i) {
    const Eigen::MatrixXd& P = at.platoon().gains.robots.at(i).P;
    for (int j = 0; j < n; ++j) {
      xi(j) = at.Xi(i, j);
      xid(j) = ydot[layout.Robot(i, j)] - ydot[layout.Leader(j)];
    }
    V += xi.dot(P * xi);
    Vd += xi.dot((P + P.transpose()) * xid);
    const double* z = y + layout.AdaptiveOffset(i);
    const double* zd = ydot + layout.AdaptiveOffset(i);
    if (ic >= 0) AddAdaptiveTerm(z[ic], zd[ic], s.lyapunov.gamma1.at(i), V, Vd);
    if (ib >= 0) AddAdaptiveTerm(z[ib], zd[ib], s.lyapunov.gamma2.at(i), V, Vd);
  }
  out.t.push_back(at.t());
  out.V.push_back(V);
  out.Vdot.push_back(Vd);
}

LyapunovSeries LyapunovAlong(const Scenario& s, const SimulationResult& r) {
  ClosedLoopSamples at(s, r);
  LyapunovSeries out;
  for (std::size_t k = 0; k < at.count(); ++k) {
    at.At(k);
    AppendLyapunov(s, at, out);
  }
  return out;
}

}  // namespace concord
