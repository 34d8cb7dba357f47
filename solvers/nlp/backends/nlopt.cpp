// NLopt backend: g_L <= g(x) <= g_U becomes vector constraints c(x) <= 0 and h(x) = 0 with exact
// gradients; NLopt's results and exceptions become statuses, and no exception escapes.
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "solvers/common/errors.h"
#include "solvers/common/names.h"
#include "solvers/nlp/solver_impl.h"

namespace concord::nlp {
namespace {

// Objective at or below this counts as unbounded below (NLopt's stopval), as Ipopt's
// diverging_iterates_tol does for |x|.
constexpr double kUnboundedObjective = -1e20;

// One scalar NLopt constraint: sign * (g[row] - bound) <= 0 (or == 0).
struct Row {
  int row;
  double sign;
  double bound;
};

// Shared by the callbacks. g(x) and its Jacobian are cached by x, since NLopt asks for the
// inequalities and the equalities separately at the same point.
struct Callbacks {
  const Problem* problem = nullptr;
  nlopt::opt* opt = nullptr;
  std::vector<Row> inequalities, equalities;
  int evaluations = 0;
  std::string error;

  std::vector<double> g_x, jac_x;
  Eigen::VectorXd g;
  Eigen::MatrixXd jac;
  std::vector<double> jac_values;

  int n() const { return problem->NumVariables(); }

  bool Same(const std::vector<double>& cached, const double* x) const {
    return !cached.empty() && std::memcmp(cached.data(), x, sizeof(double) * n()) == 0;
  }
  const Eigen::VectorXd& G(const double* x) {
    if (!Same(g_x, x)) {
      g.resize(problem->NumConstraints());
      problem->Constraints(Eigen::Map<const Eigen::VectorXd>(x, n()), g);
      g_x.assign(x, x + n());
    }
    return g;
  }
  const Eigen::MatrixXd& J(const double* x) {
    if (!Same(jac_x, x)) {
      const Pattern& p = problem->JacobianPattern();
      jac_values.resize(p.size());
      problem->Jacobian(Eigen::Map<const Eigen::VectorXd>(x, n()), jac_values.data());
      jac.setZero(problem->NumConstraints(), n());
      for (std::size_t k = 0; k < p.size(); ++k) jac(p[k].row, p[k].col) += jac_values[k];
      jac_x.assign(x, x + n());
    }
    return jac;
  }
  // Evaluators that throw stop the run; the message is kept for the result.
  void Fail(const char* what) {
    if (error.empty()) error = what;
    opt->force_stop();
  }
};

double Objective(unsigned n, const double* x, double* grad, void* data) {
  auto& cb = *static_cast<Callbacks*>(data);
  try {
    ++cb.evaluations;
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    if (grad != nullptr) {
      Eigen::Map<Eigen::VectorXd> gv(grad, n);
      cb.problem->CostGradient(xv, gv);
    }
    return cb.problem->Cost(xv);
  } catch (const std::exception& e) {
    cb.Fail(e.what());
  } catch (...) {
    cb.Fail("unknown exception");
  }
  return HUGE_VAL;
}

void RowsOf(const std::vector<Row>& rows, unsigned m, double* result, unsigned n, const double* x,
            double* grad, void* data) {
  auto& cb = *static_cast<Callbacks*>(data);
  try {
    const Eigen::VectorXd& g = cb.G(x);
    for (unsigned i = 0; i < m; ++i) result[i] = rows[i].sign * (g[rows[i].row] - rows[i].bound);
    if (grad != nullptr) {
      const Eigen::MatrixXd& j = cb.J(x);
      for (unsigned i = 0; i < m; ++i) {
        for (unsigned c = 0; c < n; ++c) grad[i * n + c] = rows[i].sign * j(rows[i].row, c);
      }
    }
    return;
  } catch (const std::exception& e) {
    cb.Fail(e.what());
  } catch (...) {
    cb.Fail("unknown exception");
  }
  std::fill(result, result + m, HUGE_VAL);
}

void Inequalities(unsigned m, double* result, unsigned n, const double* x, double* grad,
                  void* data) {
  RowsOf(static_cast<Callbacks*>(data)->inequalities, m, result, n, x, grad, data);
}

void Equalities(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  RowsOf(static_cast<Callbacks*>(data)->equalities, m, result, n, x, grad, data);
}

const std::vector<std::string> kAlgorithms = {"slsqp", "mma", "cobyla"};

nlopt::algorithm AlgorithmFor(const std::string& name) {
  if (name == "slsqp") return nlopt::LD_SLSQP;
  if (name == "mma") return nlopt::LD_MMA;
  if (name == "cobyla") return nlopt::LN_COBYLA;
  throw InputError(detail::kOptionsSource, "algorithm", "unknown NLopt algorithm " + NotOneOf(name, kAlgorithms));
}

std::string ToString(nlopt::result r) {
  switch (r) {
    case nlopt::FAILURE: return "FAILURE";
    case nlopt::INVALID_ARGS: return "INVALID_ARGS";
    case nlopt::OUT_OF_MEMORY: return "OUT_OF_MEMORY";
    case nlopt::ROUNDOFF_LIMITED: return "ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP: return "FORCED_STOP";
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    default: break;
  }
  return "result " + std::to_string(static_cast<int>(r));
}

// kFeasible for the early stops means only "a point came back"; the independent check decides.
SolveStatus MapResult(nlopt::result r, std::string& why) {
  switch (r) {
    case nlopt::SUCCESS:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED:
      return SolveStatus::kOptimal;
    case nlopt::STOPVAL_REACHED:
      why = "objective fell below -1e20: the problem looks unbounded";
      return SolveStatus::kUnbounded;
    case nlopt::MAXEVAL_REACHED:
      why = "evaluation limit (max_iterations) reached";
      return SolveStatus::kIterationLimit;
    case nlopt::MAXTIME_REACHED:
      why = "time limit (max_time_s) reached";
      return SolveStatus::kIterationLimit;
    case nlopt::ROUNDOFF_LIMITED:
      why = "stopped: roundoff errors limited progress";
      return SolveStatus::kFeasible;
    case nlopt::FAILURE:
      why = "NLopt failed";
      return SolveStatus::kFeasible;
    case nlopt::FORCED_STOP:
      why = "stopped: an evaluation failed";
      return SolveStatus::kFailed;
    default:
      why = "NLopt refused the problem";
      return SolveStatus::kFailed;
  }
}

// NLopt's SLSQP and MMA (exact gradients) and COBYLA (derivative-free). NLopt does not detect
// infeasibility: a point that violates the constraints is kFailed, whatever NLopt said.
// MMA takes no equality constraints (ExplainUnsupported says so, Solve throws).
class NloptSolver final : public Solver {
 public:
  std::string Name() const override { return "nlopt"; }
  bool available() const override { return true; }
  bool enabled() const override { return available(); }
  std::string ExplainUnsupported(const Problem& problem,
                                 const SolverOptions& options) const override;
  SolveResult Solve(const Problem& problem, const SolverOptions& options) const override;
};

std::string NloptSolver::ExplainUnsupported(const Problem& problem,
                                            const SolverOptions& options) const {
  AlgorithmFor(options.algorithm);  // throws for an unknown name
  if (options.algorithm != "mma") return {};
  const auto& lo = problem.ConstraintLower();
  const auto& up = problem.ConstraintUpper();
  int equalities = 0;
  for (Eigen::Index i = 0; i < lo.size(); ++i) equalities += lo[i] == up[i] ? 1 : 0;
  if (equalities == 0) return {};
  // Neither pairs of inequalities nor NLopt's AUGLAG_EQ around MMA gives an honest answer
  // (docs/synthesis.md, "NLopt's algorithms").
  return "nlopt/mma takes no equality constraints, and the problem has " +
         std::to_string(equalities) + " (use ipopt, nlopt/slsqp or nlopt/cobyla)";
}

void CheckInitialStep(const SolverOptions& options, int n) {
  if (options.initial_step.empty()) return;
  if (options.initial_step.size() != static_cast<std::size_t>(n)) {
    throw DimensionError(detail::kOptionsSource, "", "initial_step",
                         static_cast<long>(options.initial_step.size()), 1, n, 1);
  }
  for (double h : options.initial_step) {
    if (!(h > 0) || !std::isfinite(h))
      throw InputError(detail::kOptionsSource, "initial_step", "needs one finite step > 0 per variable, got " +
                                                                   detail::FormatNumber(h));
  }
}

// g_L <= g <= g_U as NLopt rows; infinite sides are dropped.
void SplitRows(const Problem& problem, Callbacks& cb) {
  for (int i = 0; i < problem.NumConstraints(); ++i) {
    const double lo = problem.ConstraintLower()[i], up = problem.ConstraintUpper()[i];
    if (lo == up) {
      cb.equalities.push_back({i, 1.0, lo});
      continue;
    }
    if (std::isfinite(up)) cb.inequalities.push_back({i, 1.0, up});
    if (std::isfinite(lo)) cb.inequalities.push_back({i, -1.0, lo});
  }
}

// Bounds, objective, constraints and stopping rules, each recorded in r.backend_options.
void Configure(nlopt::opt& opt, const Problem& problem, const SolverOptions& options, Callbacks& cb,
               SolveResult& r) {
  auto record = [&r](const std::string& name, const std::string& value) {
    r.backend_options.emplace_back(name, value);
  };
  const int n = problem.NumVariables();
  record("algorithm", opt.get_algorithm_name());
  const auto& lo = problem.VariableLower();
  const auto& up = problem.VariableUpper();
  opt.set_lower_bounds(std::vector<double>(lo.data(), lo.data() + n));
  opt.set_upper_bounds(std::vector<double>(up.data(), up.data() + n));
  opt.set_min_objective(Objective, &cb);
  // Half of constraint_tolerance, so that points NLopt accepts pass the independent check.
  const double ctol = 0.5 * options.constraint_tolerance;
  if (!cb.inequalities.empty())
    opt.add_inequality_mconstraint(Inequalities, &cb, std::vector<double>(cb.inequalities.size(), ctol));
  if (!cb.equalities.empty())
    opt.add_equality_mconstraint(Equalities, &cb, std::vector<double>(cb.equalities.size(), ctol));
  record("inequalities", std::to_string(cb.inequalities.size()));
  record("equalities", std::to_string(cb.equalities.size()));
  record("constraint_tol", detail::FormatNumber(ctol));
  opt.set_xtol_rel(options.tolerance);
  record("xtol_rel", detail::FormatNumber(options.tolerance));
  // COBYLA: no ftol test, which fires at infeasible iterates too; its trust radius (xtol_rel)
  // ends the run (docs/synthesis.md, "NLopt's algorithms").
  if (options.algorithm != "cobyla") {
    opt.set_ftol_rel(options.tolerance);
    record("ftol_rel", detail::FormatNumber(options.tolerance));
  }
  opt.set_maxeval(options.max_iterations);
  record("maxeval", std::to_string(options.max_iterations));
  opt.set_maxtime(options.max_time_s);
  record("maxtime", detail::FormatNumber(options.max_time_s));
  if (!options.initial_step.empty()) {
    opt.set_initial_step(options.initial_step);
    record("initial_step", "per variable");
  }
  opt.set_stopval(kUnboundedObjective);
  record("stopval", detail::FormatNumber(kUnboundedObjective));
}

// NLopt's exceptions become its result codes; why gets the message of those that have one.
nlopt::result Optimize(nlopt::opt& opt, std::vector<double>& x, double& f, std::string& why) {
  try {
    return opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    return nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    return nlopt::FORCED_STOP;
  } catch (const std::invalid_argument& e) {  // NLopt's own type for arguments it refuses
    why = e.what();
    return nlopt::INVALID_ARGS;
  } catch (const std::bad_alloc&) {
    return nlopt::OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    why = e.what();
    return nlopt::FAILURE;
  }
}

// Sets up and runs NLopt from x; returns why it stopped (empty when it says it converged).
std::string Run(nlopt::algorithm algorithm, const Problem& problem, const SolverOptions& options,
                Callbacks& cb, std::vector<double>& x, SolveResult& r) {
  nlopt::result code = nlopt::FAILURE;
  try {
    nlopt::opt opt(algorithm, static_cast<unsigned>(problem.NumVariables()));
    cb.opt = &opt;
    Configure(opt, problem, options, cb, r);
    double f = HUGE_VAL;
    std::string why;
    code = Optimize(opt, x, f, why);
    r.solver_objective = f;
    r.solver_status = ToString(code);
    std::string mapped_why;
    r.status = MapResult(code, mapped_why);
    return mapped_why + (why.empty() || why == mapped_why ? "" : ": " + why);
  } catch (const std::exception& e) {  // setting the problem up failed
    r.status = SolveStatus::kFailed;
    r.solver_status = ToString(code);
    return std::string("NLopt refused the problem: ") + e.what();
  } catch (...) {
    r.status = SolveStatus::kFailed;
    return "NLopt threw an unknown exception";
  }
}

SolveResult NloptSolver::Solve(const Problem& problem, const SolverOptions& options) const {
  detail::ValidateOptions(options);
  detail::ValidateProblem(problem, Name());
  const nlopt::algorithm algorithm = AlgorithmFor(options.algorithm);
  if (const std::string why = ExplainUnsupported(problem, options); !why.empty())
    throw InputError(Name(), "algorithm", why);

  SolveResult r;
  r.solver = Name() + "/" + options.algorithm;
  r.options = options;
  r.options.exact_hessian = false;  // NLopt uses no Hessians
  r.x = problem.InitialValues();
  if (!enabled()) {
    r.message = "nlopt is not enabled";
    return r;
  }
  const int n = problem.NumVariables();
  CheckInitialStep(options, n);
  Callbacks cb;
  cb.problem = &problem;
  SplitRows(problem, cb);
  // NLopt refuses a starting point outside the bounds.
  const Eigen::VectorXd x0 = detail::ClampToBounds(problem, problem.InitialValues());
  const bool moved = x0 != problem.InitialValues();
  std::vector<double> x(x0.data(), x0.data() + n);

  const detail::Stopwatch clock;
  std::string why = Run(algorithm, problem, options, cb, x, r);
  r.wall_time_s = clock.Seconds();
  if (!cb.error.empty()) why += (why.empty() ? "" : "; ") + ("an evaluation threw: " + cb.error);
  r.x = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  r.iterations = cb.evaluations;
  r.evaluations = cb.evaluations;
  r.message = why;
  if (moved) r.message += (r.message.empty() ? "" : "; ") + std::string("initial point moved into the bounds");
  const SolveStatus claimed = r.status;
  detail::Certify(problem, r);
  if (claimed != r.status && r.constraint_violation > options.constraint_tolerance) {
    r.message += "; NLopt does not detect infeasibility: the problem may be infeasible";
  }
  return r;
}

}  // namespace

void RegisterNloptSolver(Registry<SolverEntry>& registry) {
  SolverCapabilities caps;
  caps.algorithms = kAlgorithms;
  registry.Add({"nlopt", "NLopt: SLSQP and MMA (exact gradients), COBYLA (derivative-free); no Hessians", caps,
                [] { return std::make_unique<NloptSolver>(); }});
}

}  // namespace concord::nlp
