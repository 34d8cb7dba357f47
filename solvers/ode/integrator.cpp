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

OutputGrid::OutputGrid(double t0, double t1, double dt) : t0_(t0), t1_(t1), dt_(dt) {
  const double tol = std::max(1e-9 * dt, TimeTolerance(t0, t1));
  const double last = t1 - tol;  // regular points lie strictly below this
  if (!(t0 < last)) {
    regular_ = 0;
    return;
  }
  const double estimate = std::floor((last - t0) / dt) + 1.0;
  if (estimate > 1e15) {
    throw std::invalid_argument("output grid too fine: output_dt " + FormatTime(dt) +
                                " over [" + FormatTime(t0) + ", " + FormatTime(t1) + "]");
  }
  regular_ = static_cast<long>(estimate);
  // The estimate can be off by one through rounding; settle it with the same formula Next() uses.
  while (regular_ > 1 && !(t0_ + static_cast<double>(regular_ - 1) * dt_ < last)) --regular_;
  while (t0_ + static_cast<double>(regular_) * dt_ < last) ++regular_;
}

}  // namespace detail
}  // namespace concord::ode
