#include "lib/lyapunov.h"

#include <cmath>

#include "lib/network.h"

namespace concord {

LyapunovSeries LyapunovAlong(const Scenario& s, const SimulationResult& r) {
  const Platoon platoon = BuildPlatoon(s);
  auto law = MakeLaw(s.law, r.n, r.m);
  PlatoonSystem sys(platoon, *law);
  const int n = r.n, N = r.followers;
  const auto names = law->AdaptiveNames();
  int ic = -1, ib = -1;
  for (int k = 0; k < static_cast<int>(names.size()); ++k) {
    if (names[k] == "c") ic = k;
    if (names[k] == "beta") ib = k;
  }
  const Trajectory& tr = r.trajectory;
  LyapunovSeries out;
  std::vector<double> ydot(sys.StateSize());
  Eigen::VectorXd xi(n), xid(n);
  for (std::size_t k = 0; k < tr.size(); ++k) {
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

}  // namespace concord
