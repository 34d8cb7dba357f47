#include "lib/simulation.h"

#include <algorithm>
#include <cmath>

#include "lib/network.h"

namespace concord {

std::vector<PhaseConvergence> ConvergenceTimes(const std::vector<double>& t,
                                               const std::vector<double>& e, double band,
                                               const std::vector<double>& phase_starts,
                                               const std::vector<double>& phase_ends) {
  std::vector<PhaseConvergence> out;
  for (std::size_t p = 0; p < phase_starts.size(); ++p) {
    PhaseConvergence c;
    c.start = phase_starts[p];
    c.end = phase_ends[p];
    // Last sample in the phase outside the band; convergence is where the error re-enters.
    std::optional<std::size_t> last_out;
    std::optional<std::size_t> last_in_phase;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] < c.start - 1e-12 || t[k] > c.end + 1e-12) continue;
      last_in_phase = k;
      if (!(std::abs(e[k]) <= band)) last_out = k;
    }
    if (!last_in_phase) {
      out.push_back(c);
      continue;
    }
    if (!last_out) {
      c.time = 0.0;
    } else if (*last_out != *last_in_phase) {
      const std::size_t k = *last_out;
      const double a = std::abs(e[k]), b = std::abs(e[k + 1]);
      // |e| crosses the band between samples k and k + 1.
      const double frac = (std::isfinite(a) && a != b) ? std::clamp((a - band) / (a - b), 0.0, 1.0) : 1.0;
      c.time = t[k] + frac * (t[k + 1] - t[k]) - c.start;
    }
    out.push_back(c);
  }
  return out;
}

SimulationResult Simulate(const Scenario& s) {
  const Platoon platoon = BuildPlatoon(s);
  const int n = platoon.leader.n(), m = platoon.leader.m();
  auto law = MakeLaw(s.law, n, m);
  PlatoonSystem system(platoon, *law);
  const int N = system.followers();

  SimulationResult r;
  r.n = n;
  r.m = m;
  r.followers = N;
  r.adaptive_names = law->AdaptiveNames();
  r.readings = law->Readings();
  Trajectory& tr = r.trajectory;
  tr.state_size = system.StateSize();
  tr.inputs = N * m;
  tr.quadratures = system.QuadratureSize();
  const std::size_t expected = static_cast<std::size_t>(s.horizon / s.integrator.output_dt) + 2;
  tr.t.reserve(expected);
  tr.y.reserve(expected * tr.state_size);
  tr.u.reserve(expected * tr.inputs);
  tr.q.reserve(expected * tr.quadratures);

  auto integrator = ode::MakeIntegrator(s.integrator);
  const std::vector<double> y0 = system.InitialState();
  // The observer evaluates the controls on its own copy so it never disturbs the integrator's
  // (controls do not depend on the faults, so it needs no segment).
  PlatoonSystem observer(platoon, *law);
  r.integration = integrator->Integrate(
      system, 0.0, s.horizon, y0, [&](double t, const double* y, const double* q) {
        tr.t.push_back(t);
        tr.y.insert(tr.y.end(), y, y + tr.state_size);
        tr.q.insert(tr.q.end(), q, q + tr.quadratures);
        const double* u = observer.Controls(t, y);
        tr.u.insert(tr.u.end(), u, u + tr.inputs);
      });

  // Phases: t = 0 and every window close; each ends at the next window event or the horizon.
  const double t_end = tr.t.empty() ? 0.0 : tr.t.back();
  std::vector<double> events = platoon.faults.WindowOpenTimes(0.0, s.horizon);
  const auto closes = platoon.faults.WindowCloseTimes(0.0, s.horizon);
  events.insert(events.end(), closes.begin(), closes.end());
  events.push_back(s.horizon);
  std::sort(events.begin(), events.end());
  std::vector<double> starts{0.0}, ends;
  for (double c : closes)
    if (c < s.horizon) starts.push_back(c);
  starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
  for (double st : starts) {
    auto it = std::upper_bound(events.begin(), events.end(), st + 1e-12);
    ends.push_back(std::min(it == events.end() ? s.horizon : *it, t_end));
  }

  const std::size_t K = tr.size();
  std::vector<double> e(K);
  for (int i = 1; i <= N; ++i) {
    const Agent& a = platoon.followers[i - 1];
    RobotMetrics rm;
    rm.id = i;
    if (K > 0) {
      const double* q = tr.q.data() + (K - 1) * tr.quadratures + kMetricCount * (i - 1);
      rm.ise = q[kIseV];
      rm.iae = q[kIaeV];
      rm.ise_p = q[kIseP];
      rm.iae_p = q[kIaeP];
      rm.energy = q[kEnergy];
    }
    rm.peak_u = system.peak_u()[i - 1];
    for (std::size_t k = 0; k < K; ++k) {
      double uu = 0.0;
      for (int j = 0; j < m; ++j) uu += tr.U(k, (i - 1) * m + j) * tr.U(k, (i - 1) * m + j);
      rm.peak_u = std::max(rm.peak_u, std::sqrt(uu));  // the output grid counts as steps too
      e[k] = tr.Y(k, system.RobotOffset(i) + a.vx_index) - tr.Y(k, a.vx_index);
    }
    rm.convergence = ConvergenceTimes(tr.t, e, s.metrics.band, starts, ends);
    r.robots.push_back(rm);
  }
  return r;
}

}  // namespace concord
