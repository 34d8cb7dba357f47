// Backend registry, option checks and the helpers every backend shares.
#include "solvers/ode/integrator.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "solvers/ode/integrator_impl.h"

namespace concord::ode {

std::string ToString(IntegratorStatus s) {
  switch (s) {
    case IntegratorStatus::kOk:
      return "ok";
    case IntegratorStatus::kTooMuchWork:
      return "too_much_work";
    case IntegratorStatus::kErrorTestFailures:
      return "error_test_failures";
    case IntegratorStatus::kConvergenceFailures:
      return "convergence_failures";
    case IntegratorStatus::kNonFinite:
      return "non_finite";
    case IntegratorStatus::kFailed:
      return "failed";
  }
  return "failed";
}

const std::vector<std::string>& IntegratorNames() {
  static const std::vector<std::string> names = {"cvode-bdf", "cvode-adams", "dopri5", "euler",
                                                 "rk4"};
  return names;
}

namespace {

void RequirePositive(double value, const char* name) {
  // Written as !(v > 0) so that NaN is refused too.
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("integrator option '") + name +
                                "' must be a finite number > 0, got " +
                                detail::FormatTime(value));
  }
}

}  // namespace

std::unique_ptr<Integrator> MakeIntegrator(const IntegratorOptions& options) {
  const auto& names = IntegratorNames();
  if (std::find(names.begin(), names.end(), options.name) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("integrator option 'name': unknown integrator '" + options.name +
                                "' (expected one of " + list + ")");
  }
  RequirePositive(options.rtol, "rtol");
  RequirePositive(options.atol, "atol");
  RequirePositive(options.step, "step");
  RequirePositive(options.output_dt, "output_dt");
  if (options.max_steps <= 0) {
    throw std::invalid_argument("integrator option 'max_steps' must be > 0, got " +
                                std::to_string(options.max_steps));
  }
  if (!(options.max_step >= 0.0) || !std::isfinite(options.max_step)) {
    throw std::invalid_argument(
        "integrator option 'max_step' must be a finite number >= 0 (0: no limit), got " +
        detail::FormatTime(options.max_step));
  }
  if (std::isinf(options.output_origin)) {
    throw std::invalid_argument("integrator option 'output_origin' must be finite (or NaN: t0), got " +
                                detail::FormatTime(options.output_origin));
  }
  if (options.name == "cvode-bdf") {
    const auto& ls = options.linear_solver;
    if (ls != "dense" && ls != "klu" && ls != "spgmr") {
      throw std::invalid_argument("integrator option 'linear_solver': unknown linear solver '" +
                                  ls + "' for cvode-bdf (expected one of dense, klu, spgmr)");
    }
  }
  if (options.name == "cvode-bdf" || options.name == "cvode-adams") {
    return detail::MakeCvodesIntegrator(options);
  }
  if (options.name == "dopri5") return detail::MakeDopri5Integrator(options);
  return detail::MakeFixedStepIntegrator(options);
}

namespace detail {

std::string FormatTime(double t) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof(buf), t);
  return std::string(buf, r.ptr);
}

std::string NonFiniteMessage(const std::string& name, double t_fail, double t_reached) {
  return name + ": right-hand side or state not finite at t = " + FormatTime(t_fail) +
         " (last good state at t = " + FormatTime(t_reached) + ")";
}

std::string TooMuchWorkMessage(const std::string& name, long max_steps, double t1, double t_stop) {
  return name + ": more than max_steps = " + std::to_string(max_steps) + " steps before t = " +
         FormatTime(t1) + " (stopped at t = " + FormatTime(t_stop) + ")";
}

double TimeTolerance(double t0, double t1) {
  return 1e-12 * std::max({1.0, std::fabs(t0), std::fabs(t1)});
}

void CheckProblem(const OdeSystem& system, double t0, double t1, const std::vector<double>& y0) {
  if (!std::isfinite(t0) || !std::isfinite(t1) || t1 < t0) {
    throw std::invalid_argument("integration window must be finite with t1 >= t0, got [" +
                                FormatTime(t0) + ", " + FormatTime(t1) + "]");
  }
  const int n = system.StateSize();
  if (n <= 0) {
    throw std::invalid_argument("ODE system state size must be > 0, got " + std::to_string(n));
  }
  if (system.QuadratureSize() < 0) {
    throw std::invalid_argument("ODE system quadrature size must be >= 0, got " +
                                std::to_string(system.QuadratureSize()));
  }
  if (y0.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument("initial state has " + std::to_string(y0.size()) +
                                " entries, the ODE system has " + std::to_string(n) + " states");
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
    throw std::invalid_argument("output grid too fine: output_dt " + FormatTime(dt) +
                                " over [" + FormatTime(t0) + ", " + FormatTime(t1) + "]");
  }
  auto at = [&](long k) { return origin_ + static_cast<double>(k) * dt_; };
  // Estimates can be off by one through rounding; settle them with the formula Next() uses.
  long k0 = static_cast<long>(std::ceil((first - origin) / dt));
  // At t0 inclusive; above a restart's boundary strictly (the run before gave points up to it).
  auto inside = [&](long k) { return at_t0 ? at(k) >= first : at(k) > first; };
  while (inside(k0 - 1)) --k0;
  while (!inside(k0)) ++k0;
  // With at_t1 the regular points stop below t1 - tol and t1 follows; without, they run up to
  // t1 + BoundaryTolerance, where a restart at t1 takes over.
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

RootTracker::RootTracker(OdeSystem& system) : system_(system), count_(system.RootCount()) {
  if (count_ < 0) {
    throw std::invalid_argument("ODE system root count must be >= 0, got " +
                                std::to_string(count_));
  }
  dir_.resize(count_);
  for (int k = 0; k < count_; ++k) {
    const int d = system.RootDirection(k);
    dir_[k] = d > 0 ? 1 : (d < 0 ? -1 : 0);
  }
  ref_sign_.assign(count_, 0);
  g_ref_.assign(count_, 0.0);
  g_now_ = g_lo_ = g_hi_ = g_mid_ = g_ref_;
}

bool RootTracker::Eval(double t, const double* y, std::vector<double>& g) {
  ++evaluations_;
  return system_.Roots(t, y, g.data()) && AllFinite(g.data(), count_);
}

bool RootTracker::Reset(double t, const double* y) {
  if (count_ == 0) return true;
  if (!Eval(t, y, g_ref_)) return false;
  for (int k = 0; k < count_; ++k) ref_sign_[k] = g_ref_[k] > 0 ? 1 : (g_ref_[k] < 0 ? -1 : 0);
  return true;
}

int RootTracker::Crossing(int k, double g) const {
  if (ref_sign_[k] == 0) return 0;
  const int s = g > 0 ? 1 : (g < 0 ? -1 : 0);
  if (s == ref_sign_[k]) return 0;
  const int d = s > ref_sign_[k] ? 1 : -1;
  return (dir_[k] == 0 || dir_[k] == d) ? d : 0;
}

RootTracker::Check RootTracker::Step(double t, const double* y) {
  if (count_ == 0) return Check::kNone;
  if (!Eval(t, y, g_now_)) return Check::kNonFinite;
  for (int k = 0; k < count_; ++k)
    if (Crossing(k, g_now_[k]) != 0) return Check::kCrossed;
  // No event: this point is the new reference (wrong-direction changes move it along).
  for (int k = 0; k < count_; ++k) {
    const int s = g_now_[k] > 0 ? 1 : (g_now_[k] < 0 ? -1 : 0);
    if (s != 0) ref_sign_[k] = s;
    g_ref_[k] = g_now_[k];
  }
  return Check::kNone;
}

}  // namespace detail
}  // namespace concord::ode
