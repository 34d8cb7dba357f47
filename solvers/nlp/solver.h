// One Solver interface for the NLP backends (Ipopt, NLopt), their registry, and results as objects.
// Every answer is re-checked against the problem itself: objective and constraint violation in
// a SolveResult are recomputed at the returned x, never taken from the backend.
#pragma once

#include <Eigen/Core>

#include <functional>
#include <limits>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "solvers/common/registry.h"
#include "solvers/nlp/nlp.h"

namespace concord::nlp {

enum class SolveStatus {
  kOptimal,         // converged, and the returned x is feasible to constraint_tolerance
  kFeasible,        // stopped early (acceptable level, tiny steps, roundoff) at a feasible x
  kInfeasible,      // the backend detected (local) infeasibility
  kUnbounded,       // iterates or objective diverged
  kIterationLimit,  // iteration, evaluation or time limit reached
  kFailed,          // anything else, including a converged point that fails the independent check
};
std::string ToString(SolveStatus status);
inline std::ostream& operator<<(std::ostream& os, SolveStatus status) {
  return os << ToString(status);
}

struct SolverOptions {
  // Ipopt: tol (scaled KKT error). NLopt: ftol_rel and xtol_rel (COBYLA: xtol_rel only).
  double tolerance = 1e-9;
  // Largest absolute violation of any bound (on x or g(x)) that counts as feasible, for every
  // backend and for the independent check. The backends aim at half of it: Ipopt (constr_viol_tol)
  // also relaxes bounds by 0.1 x this (bound_relax_factor); NLopt: each constraint's tolerance.
  double constraint_tolerance = 1e-8;
  // Ipopt: dual_inf_tol (unscaled).
  double dual_tolerance = 1e-6;
  // Ipopt: acceptable_tol and acceptable_compl_inf_tol; acceptable_iter. An acceptable stop is
  // reported as kFeasible, never kOptimal.
  double acceptable_tolerance = 1e-6;
  int acceptable_iterations = 15;
  // Ipopt: max_iter. NLopt: maxeval (it counts evaluations, not iterations).
  int max_iterations = 3000;
  // 0: none. Ipopt: max_cpu_time (Ipopt 3.11 has no wall-clock limit). NLopt: maxtime.
  double max_time_s = 0.0;
  int print_level = 0;  // Ipopt print_level (0-12); NLopt prints nothing
  // NLopt: slsqp | mma | cobyla. Ipopt ignores it.
  std::string algorithm = "slsqp";
  // Ipopt: hessian_approximation exact (when the problem has every Hessian) or limited-memory.
  bool exact_hessian = true;
  // NLopt: the first step in each variable (COBYLA's initial trust radius, per variable after its
  // rescaling); empty: NLopt's default. Ipopt ignores it.
  std::vector<double> initial_step;
};

struct SolveResult {
  SolveStatus status = SolveStatus::kFailed;
  std::string solver;         // "ipopt", "nlopt/slsqp", ...
  std::string message;        // why, when not kOptimal; notes otherwise
  std::string solver_status;  // the backend's own code, e.g. "Solve_Succeeded", "XTOL_REACHED"
  Eigen::VectorXd x;          // the returned point (the initial point if the backend gave none)
  double objective = std::numeric_limits<double>::quiet_NaN();         // recomputed at x
  double solver_objective = std::numeric_limits<double>::quiet_NaN();  // as the backend said
  double constraint_violation = std::numeric_limits<double>::infinity();  // recomputed at x
  std::string worst_constraint;  // where the violation is largest (empty when none)
  // Multipliers of g for the Lagrangian f(x) + λᵀ g(x); empty when the backend gives none.
  Eigen::VectorXd multipliers;
  int iterations = 0;   // Ipopt: iterations. NLopt: objective evaluations (it counts no iterations)
  int evaluations = 0;  // objective evaluations
  double wall_time_s = 0.0;  // the solve itself (for Ipopt, not the wait for the process lock)
  SolverOptions options;     // the options in effect (a fallback, e.g. to limited-memory, shows here)
  std::vector<std::pair<std::string, std::string>> backend_options;  // every option set, in order

  bool optimal() const { return status == SolveStatus::kOptimal; }
  // A feasible point came back (optimal or not).
  bool feasible() const { return status == SolveStatus::kOptimal || status == SolveStatus::kFeasible; }
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string Name() const = 0;
  // Compiled into this build.
  virtual bool available() const = 0;
  // Usable at run time; Solve on a solver that is not reports kFailed and why.
  virtual bool enabled() const = 0;
  // Empty when this solver can take the problem with these options, else why not (as Drake's
  // ExplainUnsatisfiedProgramAttributes). Throws InputError for unknown options.
  virtual std::string ExplainUnsupported(const Problem& problem,
                                         const SolverOptions& options) const {
    return {};
  }
  // Throws InputError for options out of range, an empty problem, or a problem the solver does
  // not take (ExplainUnsupported). Numerical trouble, a throwing evaluator included, is a result,
  // never an exception: Ipopt takes a throw (or a non-finite value) as an evaluation error at
  // that trial point and cuts its step back; NLopt stops (kFailed). The first message thrown is
  // in SolveResult::message either way.
  virtual SolveResult Solve(const Problem& problem, const SolverOptions& options) const = 0;
};

// What a backend takes, for `concord --list` and for callers choosing one.
struct SolverCapabilities {
  // Uses the problem's exact Hessians when every piece has one (else quasi-Newton or none).
  bool exact_hessian = false;
  // Reports infeasibility itself (kInfeasible); otherwise an infeasible answer is only kFailed.
  bool detects_infeasibility = false;
  // The values SolverOptions::algorithm may take, the default first; empty: it ignores the option.
  std::vector<std::string> algorithms;
};

struct SolverEntry {
  std::string name;
  std::string summary;  // one line, for `concord --list`
  SolverCapabilities capabilities;
  std::function<std::unique_ptr<Solver>()> factory;
};

// The NLP backends by name; the built-ins are registered on first use (RegisterBuiltinSolvers).
Registry<SolverEntry>& Solvers();
// One per built-in backend file (solvers/nlp/backends/).
void RegisterIpoptSolver(Registry<SolverEntry>& registry);
void RegisterNloptSolver(Registry<SolverEntry>& registry);

// The registered backends' names, in registration order.
std::vector<std::string> SolverNames();
// InputError listing the names for an unknown one, and for a backend not compiled into this build.
std::unique_ptr<Solver> MakeSolver(const std::string& name);
// The algorithms the nlopt backend accepts in SolverOptions::algorithm (its capabilities).
const std::vector<std::string>& NloptAlgorithmNames();

}  // namespace concord::nlp
