// Registry, option checks and the independent check every backend's answer goes through.
#include "solvers/nlp/solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solvers/common/errors.h"
#include "solvers/nlp/solver_impl.h"

namespace concord::nlp {

std::string ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kOptimal:
      return "optimal";
    case SolveStatus::kFeasible:
      return "feasible";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kUnbounded:
      return "unbounded";
    case SolveStatus::kIterationLimit:
      return "iteration_limit";
    case SolveStatus::kFailed:
      return "failed";
  }
  return "failed";
}

Registry<SolverEntry>& Solvers() {
  static Registry<SolverEntry> registry("nlp solver");
  static const bool registered = [] {
    // One line per built-in backend file (solvers/nlp/backends/), in the order names are listed.
    RegisterIpoptSolver(registry);
    RegisterNloptSolver(registry);
    return true;
  }();
  (void)registered;
  return registry;
}

std::vector<std::string> SolverNames() { return Solvers().Names(); }

const std::vector<std::string>& NloptAlgorithmNames() {
  return Solvers().Get("nlopt").capabilities.algorithms;
}

std::unique_ptr<Solver> MakeSolver(const std::string& name) {
  std::unique_ptr<Solver> solver = Solvers().Get(name, "nlp::MakeSolver", "name").factory();
  if (!solver->available())
    throw InputError("nlp::MakeSolver", "name", "'" + name + "' is not compiled into this build");
  return solver;
}

namespace detail {

std::string FormatNumber(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return buf;
}

namespace {

// Option errors name the option of SolverOptions.
InputError OptionError(const char* name, const std::string& what) {
  return InputError(kOptionsSource, name, what);
}

void RequirePositive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw OptionError(name, "must be a finite number > 0, got " + FormatNumber(value));
}

}  // namespace

void ValidateOptions(const SolverOptions& o) {
  RequirePositive(o.tolerance, "tolerance");
  RequirePositive(o.constraint_tolerance, "constraint_tolerance");
  RequirePositive(o.dual_tolerance, "dual_tolerance");
  RequirePositive(o.acceptable_tolerance, "acceptable_tolerance");
  if (o.acceptable_iterations < 0)
    throw OptionError("acceptable_iterations", "must be >= 0, got " + std::to_string(o.acceptable_iterations));
  if (o.max_iterations <= 0)
    throw OptionError("max_iterations", "must be > 0, got " + std::to_string(o.max_iterations));
  if (!(o.max_time_s >= 0.0) || !std::isfinite(o.max_time_s))
    throw OptionError("max_time_s", "must be a finite number >= 0 (0: no limit), got " + FormatNumber(o.max_time_s));
  if (o.print_level < 0 || o.print_level > 12)
    throw OptionError("print_level", "must be in 0..12, got " + std::to_string(o.print_level));
}

void ValidateProblem(const Problem& problem, const std::string& solver) {
  if (problem.NumVariables() == 0) throw InputError(solver, "problem", "has no variables");
}

Eigen::VectorXd ClampToBounds(const Problem& problem, const Eigen::VectorXd& x) {
  return x.cwiseMax(problem.VariableLower()).cwiseMin(problem.VariableUpper());
}

void Certify(const Problem& problem, SolveResult& r) {
  const double tol = r.options.constraint_tolerance;
  auto demote = [&r](const std::string& why) {
    if (r.status == SolveStatus::kOptimal || r.status == SolveStatus::kFeasible) {
      r.message = why + (r.message.empty() ? "" : "; " + r.message);
      r.status = SolveStatus::kFailed;
    }
  };
  try {
    const Problem::Violation v = problem.MaxViolation(r.x);
    r.constraint_violation = v.value;
    r.worst_constraint = v.where;
  } catch (const std::exception& e) {
    r.constraint_violation = kInfinity;
    r.worst_constraint = "";
    demote(std::string("the constraints could not be evaluated at the returned point: ") +
           e.what());
    return;
  }
  try {
    r.objective = r.x.allFinite() ? problem.Cost(r.x) : std::numeric_limits<double>::quiet_NaN();
  } catch (const std::exception& e) {
    r.objective = std::numeric_limits<double>::quiet_NaN();
    demote(std::string("the objective could not be evaluated at the returned point: ") + e.what());
    return;
  }
  if (!(r.constraint_violation <= tol)) {
    demote(r.solver + " returned a point that violates " + r.worst_constraint + " by " +
           FormatNumber(r.constraint_violation) + " > constraint_tolerance " + FormatNumber(tol));
  } else if (!std::isfinite(r.objective)) {
    demote(r.solver + " returned a point where the objective is not finite");
  }
}

}  // namespace detail
}  // namespace concord::nlp
