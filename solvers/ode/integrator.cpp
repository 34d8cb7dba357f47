// The integrator registry, the option checks, and the short entry point Integrate.
#include "solvers/ode/integrator.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include "solvers/common/errors.h"
#include "solvers/ode/backend.h"
#include "solvers/ode/backend_support.h"
#include "solvers/ode/driver.h"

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
    case IntegratorStatus::kCancelled:
      return "cancelled";
  }
  return "failed";
}

Registry<IntegratorEntry>& Integrators() {
  static Registry<IntegratorEntry> registry("integrator");
  static const bool registered = [] {
    // One line per built-in backend file (solvers/ode/backends/), in the order names are listed.
    RegisterCvodesIntegrators(registry);
    RegisterDopri5Integrator(registry);
    RegisterFixedStepIntegrators(registry);
    return true;
  }();
  (void)registered;
  return registry;
}

std::vector<std::string> IntegratorNames() { return Integrators().Names(); }

namespace {

// Option errors name the option as the scenario does ("integrator.rtol").
InputError OptionError(const char* name, const std::string& what) {
  return InputError("", std::string("integrator.") + name, what);
}

void RequirePositive(double value, const char* name) {
  // Written as !(v > 0) so that NaN is refused too.
  if (!(value > 0.0) || !std::isfinite(value))
    throw OptionError(name, "must be a finite number > 0, got " + FormatTime(value));
}

}  // namespace

std::string ToString(Preconditioner p) {
  switch (p) {
    case Preconditioner::kNone:
      return "none";
    case Preconditioner::kBlockJacobi:
      return "block-jacobi";
  }
  return "none";
}

void CheckIntegratorOptions(const IntegratorOptions& options) {
  const IntegratorEntry& entry = Integrators().Get(options.name, "", "integrator.name");
  RequirePositive(options.rtol, "rtol");
  RequirePositive(options.atol, "atol");
  RequirePositive(options.step, "step");
  RequirePositive(options.output_dt, "output_dt");
  if (options.max_steps <= 0)
    throw OptionError("max_steps", "must be > 0, got " + std::to_string(options.max_steps));
  if (!(options.max_step >= 0.0) || !std::isfinite(options.max_step))
    throw OptionError("max_step", "must be a finite number >= 0 (0: no limit), got " + FormatTime(options.max_step));
  if (std::isinf(options.output_origin))
    throw OptionError("output_origin", "must be finite (or NaN: t0), got " + FormatTime(options.output_origin));
  const auto& solvers = entry.capabilities.linear_solvers;
  if (!solvers.empty() &&
      std::find(solvers.begin(), solvers.end(), options.linear_solver) == solvers.end()) {
    throw OptionError("linear_solver", "'" + options.linear_solver + "' is not a linear solver of " +
                                           options.name + ": expected one of " + JoinNames(solvers));
  }
  const auto& preconditioned = entry.capabilities.preconditioned_linear_solvers;
  if (options.preconditioner != Preconditioner::kNone &&
      std::find(preconditioned.begin(), preconditioned.end(), options.linear_solver) == preconditioned.end()) {
    throw OptionError("preconditioner",
                      "'" + ToString(options.preconditioner) + "' needs an iterative linear solver; " + options.name +
                          (preconditioned.empty() ? " has none"
                                                  : " takes it with linear_solver " + JoinNames(preconditioned)) +
                          " (linear_solver is '" + options.linear_solver + "')");
  }
}

Integrator::Integrator(IntegratorOptions options) : options_(std::move(options)) {
  CheckIntegratorOptions(options_);
}

IntegrationResult Integrator::Integrate(OdeSystem& system, double t0, double t1,
                                        const std::vector<double>& y0,
                                        const OutputFn& output) const {
  Driver driver(options_);
  FunctionSink sink(output);
  return driver.Run(system, t0, t1, y0, sink);
}

std::unique_ptr<Integrator> MakeIntegrator(const IntegratorOptions& options) {
  return std::make_unique<Integrator>(options);
}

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

}  // namespace concord::ode
