#include "solvers/ode/output_grid.h"

#include <string>

#include "solvers/common/errors.h"
#include "solvers/ode/backend_support.h"

namespace concord::ode::detail {

double TimeTolerance(double t0, double t1) {
  return 1e-12 * std::max({1.0, std::fabs(t0), std::fabs(t1)});
}

void CheckProblem(const OdeSystem& system, double t0, double t1, const std::vector<double>& y0) {
  if (!std::isfinite(t0) || !std::isfinite(t1) || t1 < t0) {
    throw InputError(kRunSource, "[t0, t1]", "expected a finite window with t1 >= t0, got [" +
                                                 FormatTime(t0) + ", " + FormatTime(t1) + "]");
  }
  const int n = system.StateSize();
  if (n <= 0) throw InputError(kRunSource, "system.StateSize()", "must be > 0, got " + std::to_string(n));
  if (system.QuadratureSize() < 0) {
    throw InputError(kRunSource, "system.QuadratureSize()",
                     "must be >= 0, got " + std::to_string(system.QuadratureSize()));
  }
  if (y0.size() != static_cast<std::size_t>(n))
    throw DimensionError(kRunSource, "", "y0", static_cast<long>(y0.size()), 1, n, 1);
  if (system.RootCount() < 0) {
    throw InputError(kRunSource, "system.RootCount()",
                     "must be >= 0, got " + std::to_string(system.RootCount()));
  }
}

std::vector<double> SegmentEnds(const OdeSystem& system, double t0, double t1) {
  std::vector<double> ends{t0};
  if (t1 == t0) return ends;
  const double tol = TimeTolerance(t0, t1);
  std::vector<double> bp = system.Breakpoints(t0, t1);
  std::sort(bp.begin(), bp.end());  // NaNs are removed below; sorting them is harmless here
  for (double t : bp) {
    if (!std::isfinite(t) || t <= t0 + tol || t >= t1 - tol) continue;
    if (t - ends.back() <= tol) continue;
    ends.push_back(t);
  }
  ends.push_back(t1);
  return ends;
}

OutputGrid::OutputGrid(double origin, double t0, double t1, double dt, bool at_t0, bool at_t1)
    : origin_(origin), dt_(dt) {
  const double tol = std::max(1e-9 * dt, TimeTolerance(t0, t1));
  const double last = t1 - tol;  // regular points lie strictly below this
  const double first = at_t0 ? t0 - tol : t0 + BoundaryTolerance(dt, t0);  // and at or above this
  const double span = (std::max(std::fabs(t0 - origin), std::fabs(t1 - origin))) / dt;
  if (span > 1e15) {
    throw InputError(kRunSource, "integrator.output_dt",
                     FormatTime(dt) + " is too fine for the window [" + FormatTime(t0) + ", " +
                         FormatTime(t1) + "]: more than 1e15 grid points");
  }
  auto at = [&](long k) { return origin_ + static_cast<double>(k) * dt_; };
  // Estimates can be off by one through rounding; settle them with the formula Next() uses.
  long k0 = static_cast<long>(std::ceil((first - origin) / dt));
  // At t0 inclusive; above a restart's boundary strictly (the piece before gave points up to it).
  auto inside = [&](long k) { return at_t0 ? at(k) >= first : at(k) > first; };
  while (inside(k0 - 1)) --k0;
  while (!inside(k0)) ++k0;
  // With at_t1 the regular points stop below t1 - tol and t1 follows; without, they run up to
  // t1 + BoundaryTolerance, where the next piece takes over.
  const double stop = at_t1 ? last : t1 + BoundaryTolerance(dt, t1);
  auto before_stop = [&](long k) { return at_t1 ? at(k) < stop : at(k) <= stop; };
  long k1 = static_cast<long>(std::floor((stop - origin) / dt)) + 1;
  while (k1 > k0 && !before_stop(k1 - 1)) --k1;
  while (before_stop(k1)) ++k1;
  if (k1 < k0) k1 = k0;
  k_ = k0;
  end_ = k1;
  if (at_t1) {
    has_final_ = at_t0 || t1 > t0 + tol;
    final_ = t1;
  }
}

}  // namespace concord::ode::detail
