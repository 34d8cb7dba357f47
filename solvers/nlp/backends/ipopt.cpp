// Ipopt 3.11 backend: a TNLP over the stacked problem, every option set explicitly, no options
// file, and one process-wide lock because Ipopt 3.11's MUMPS is not thread-safe.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "solvers/nlp/solver_impl.h"

namespace concord::nlp {
namespace {

using Ipopt::Index;
using Ipopt::Number;

std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

// Ipopt treats bounds at or beyond ±kIpoptInfinity as absent (set explicitly below).
constexpr double kIpoptInfinity = 1e19;

std::string Exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

class ProblemTnlp final : public Ipopt::TNLP {
 public:
  ProblemTnlp(const Problem& problem, bool exact_hessian)
      : problem_(problem), exact_hessian_(exact_hessian) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = problem_.NumVariables();
    m = problem_.NumConstraints();
    nnz_jac_g = static_cast<Index>(problem_.JacobianPattern().size());
    nnz_h_lag = exact_hessian_ ? static_cast<Index>(problem_.HessianPattern().size()) : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    auto copy = [](const Eigen::VectorXd& v, Number* out) {
      for (Eigen::Index i = 0; i < v.size(); ++i) {
        out[i] = std::clamp(v[i], -2 * kIpoptInfinity, 2 * kIpoptInfinity);
      }
    };
    copy(problem_.VariableLower(), x_l);
    copy(problem_.VariableUpper(), x_u);
    copy(problem_.ConstraintLower(), g_l);
    copy(problem_.ConstraintUpper(), g_u);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_z || init_lambda) return false;  // no warm start of multipliers is offered
    if (init_x) std::copy_n(problem_.InitialValues().data(), n, x);
    return true;
  }

  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override {
    return Guard([&] {
      obj_value = problem_.Cost(Map(x, n));
      return std::isfinite(obj_value);
    });
  }

  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override {
    return Guard([&] {
      Eigen::Map<Eigen::VectorXd> grad(grad_f, n);
      problem_.CostGradient(Map(x, n), grad);
      return grad.allFinite();
    });
  }

  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override {
    return Guard([&] {
      Eigen::Map<Eigen::VectorXd> gv(g, m);
      problem_.Constraints(Map(x, n), gv);
      return gv.allFinite();
    });
  }

  bool eval_jac_g(Index n, const Number* x, bool new_x, Index m, Index nele_jac, Index* iRow,
                  Index* jCol, Number* values) override {
    if (values == nullptr) {
      FillPattern(problem_.JacobianPattern(), iRow, jCol);
      return true;
    }
    return Guard([&] {
      problem_.Jacobian(Map(x, n), values);
      return Eigen::Map<const Eigen::VectorXd>(values, nele_jac).allFinite();
    });
  }

  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m,
              const Number* lambda, bool new_lambda, Index nele_hess, Index* iRow, Index* jCol,
              Number* values) override {
    if (!exact_hessian_) return false;
    if (values == nullptr) {
      FillPattern(problem_.HessianPattern(), iRow, jCol);
      return true;
    }
    return Guard([&] {
      problem_.LagrangianHessian(Map(x, n), obj_factor,
                                 Eigen::Map<const Eigen::VectorXd>(lambda, m), values);
      return Eigen::Map<const Eigen::VectorXd>(values, nele_hess).allFinite();
    });
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number* g, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    finalized_ = true;
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    objective_ = obj_value;
  }

  // Counted here because Ipopt 3.11 keeps no statistics after some failures.
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value,
                             Number inf_pr, Number inf_du, Number mu, Number d_norm,
                             Number regularization_size, Number alpha_du, Number alpha_pr,
                             Index ls_trials, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    iterations_ = std::max(iterations_, static_cast<int>(iter));
    return true;
  }

  bool finalized() const { return finalized_; }
  int iterations() const { return iterations_; }
  const Eigen::VectorXd& x() const { return x_; }
  const Eigen::VectorXd& lambda() const { return lambda_; }
  double objective() const { return objective_; }
  const std::string& evaluation_error() const { return evaluation_error_; }

 private:
  static Eigen::Map<const Eigen::VectorXd> Map(const Number* x, Index n) {
    return Eigen::Map<const Eigen::VectorXd>(x, n);
  }
  static void FillPattern(const Pattern& p, Index* rows, Index* cols) {
    for (std::size_t k = 0; k < p.size(); ++k) {
      rows[k] = p[k].row;
      cols[k] = p[k].col;
    }
  }
  // An evaluator that throws makes this evaluation fail (Ipopt then cuts the step back or
  // stops); the first message is kept for the result.
  template <class F>
  bool Guard(F&& f) {
    try {
      return f();
    } catch (const std::exception& e) {
      if (evaluation_error_.empty()) evaluation_error_ = e.what();
    } catch (...) {
      if (evaluation_error_.empty()) evaluation_error_ = "unknown exception";
    }
    return false;
  }

  const Problem& problem_;
  const bool exact_hessian_;
  bool finalized_ = false;
  int iterations_ = 0;
  Eigen::VectorXd x_, lambda_;
  double objective_ = std::numeric_limits<double>::quiet_NaN();
  std::string evaluation_error_;
};

// Sets options one by one, records them, and collects the ones Ipopt refuses.
class OptionWriter {
 public:
  OptionWriter(Ipopt::OptionsList& list, SolveResult& result) : list_(list), result_(result) {}
  void Number(const std::string& name, double v) {
    Record(name, Exact(v), list_.SetNumericValue(name, v));
  }
  void Integer(const std::string& name, int v) {
    Record(name, std::to_string(v), list_.SetIntegerValue(name, v));
  }
  void String(const std::string& name, const std::string& v) {
    Record(name, v, list_.SetStringValue(name, v));
  }
  const std::string& refused() const { return refused_; }

 private:
  void Record(const std::string& name, const std::string& value, bool accepted) {
    result_.backend_options.emplace_back(name, value);
    if (!accepted) refused_ += (refused_.empty() ? "" : ", ") + name + "=" + value;
  }
  Ipopt::OptionsList& list_;
  SolveResult& result_;
  std::string refused_;
};

void SetOptions(OptionWriter& w, const SolverOptions& o, bool exact_hessian) {
  // An ipopt.opt in the working folder would otherwise override all of this silently.
  w.String("option_file_name", "");
  w.String("sb", "yes");  // no banner
  w.Integer("print_level", o.print_level);
  w.String("linear_solver", "mumps");
  w.String("hessian_approximation", exact_hessian ? "exact" : "limited-memory");
  w.Integer("max_iter", o.max_iterations);
  w.Number("max_cpu_time", o.max_time_s > 0.0 ? o.max_time_s : 1e6);
  w.Number("tol", o.tolerance);
  // Ipopt's constraint violation is measured against bounds it relaxed by
  // bound_relax_factor * max(1, |bound|): keep both inside constraint_tolerance.
  w.Number("constr_viol_tol", 0.5 * o.constraint_tolerance);
  w.Number("bound_relax_factor", 0.1 * o.constraint_tolerance);
  w.String("honor_original_bounds", "yes");
  w.Number("dual_inf_tol", o.dual_tolerance);
  w.Number("compl_inf_tol", o.constraint_tolerance);
  w.Number("acceptable_tol", o.acceptable_tolerance);
  w.Integer("acceptable_iter", o.acceptable_iterations);
  w.Number("acceptable_constr_viol_tol", 0.5 * o.constraint_tolerance);
  w.Number("acceptable_compl_inf_tol", o.acceptable_tolerance);
  // The scaled acceptable_tol above already bounds the dual infeasibility.
  w.Number("acceptable_dual_inf_tol", 1e10);
  w.Number("acceptable_obj_change_tol", 1e20);
  w.Number("diverging_iterates_tol", 1e20);
  w.Number("nlp_lower_bound_inf", -kIpoptInfinity);
  w.Number("nlp_upper_bound_inf", kIpoptInfinity);
  w.String("mu_strategy", "monotone");
  // MUMPS's workspace over its estimate (Ipopt's default 1000%): allocated and freed in every
  // solve, it dominated small solves. When MUMPS asks for more (INFO -8/-9) Ipopt doubles it and
  // refactorises, so answers do not change (0 would never grow). The measurements, and the
  // options tried and not set: docs/synthesis.md, "Ipopt's options".
  w.Integer("mumps_mem_percent", 20);
}

std::string ToString(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "status " + std::to_string(static_cast<int>(s));
}

// kFeasible for the early stops means only "a point came back"; the independent check decides
// whether it is feasible.
SolveStatus MapStatus(Ipopt::ApplicationReturnStatus s, std::string& why) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return SolveStatus::kOptimal;
    case Ipopt::Solved_To_Acceptable_Level:
      why = "solved to the acceptable level only (acceptable_tolerance), not to tolerance";
      return SolveStatus::kFeasible;
    case Ipopt::Feasible_Point_Found:
      why = "feasible point found (square problem)";
      return SolveStatus::kFeasible;
    case Ipopt::Search_Direction_Becomes_Too_Small:
      why = "stopped: search direction too small";
      return SolveStatus::kFeasible;
    case Ipopt::Infeasible_Problem_Detected:
      why = "Ipopt converged to a point of local infeasibility";
      return SolveStatus::kInfeasible;
    case Ipopt::Diverging_Iterates:
      why = "iterates diverged (|x| > 1e20): the problem looks unbounded";
      return SolveStatus::kUnbounded;
    case Ipopt::Maximum_Iterations_Exceeded:
      why = "iteration limit (max_iterations) reached";
      return SolveStatus::kIterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded:
      why = "time limit (max_time_s, CPU time) reached";
      return SolveStatus::kIterationLimit;
    case Ipopt::Restoration_Failed:
      why = "restoration phase failed (the problem may be locally infeasible)";
      return SolveStatus::kFailed;
    case Ipopt::Error_In_Step_Computation:
      why = "error in step computation (singular or ill-conditioned KKT system)";
      return SolveStatus::kFailed;
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      why = "not enough degrees of freedom (more equalities than variables)";
      return SolveStatus::kFailed;
    case Ipopt::Invalid_Number_Detected:
      why = "a function or derivative was not finite (or its evaluation failed)";
      return SolveStatus::kFailed;
    default:
      why = "Ipopt failed";
      return SolveStatus::kFailed;
  }
}

// Interior point (MUMPS), exact Jacobian and Hessian. Ipopt 3.11's MUMPS is not thread-safe:
// solves from any number of threads are serialised by one process-wide lock.
class IpoptSolver final : public Solver {
 public:
  std::string Name() const override { return "ipopt"; }
  bool available() const override { return true; }
  bool enabled() const override { return available(); }
  SolveResult Solve(const Problem& problem, const SolverOptions& options) const override;
};

// Reads what the TNLP saw and Ipopt counted after a solve; returns why it stopped.
std::string ReadOutcome(Ipopt::ApplicationReturnStatus status, const ProblemTnlp& tnlp,
                        Ipopt::IpoptApplication& app, SolveResult& r) {
  std::string why;
  r.solver_status = ToString(status);
  r.status = MapStatus(status, why);
  if (!tnlp.evaluation_error().empty())
    why += (why.empty() ? "" : "; ") + ("an evaluation threw: " + tnlp.evaluation_error());
  if (tnlp.finalized()) {
    r.x = tnlp.x();
    r.multipliers = tnlp.lambda();
    r.solver_objective = tnlp.objective();
  }
  r.iterations = tnlp.iterations();
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app.Statistics();
  if (Ipopt::IsValid(stats)) {
    Index obj = 0, con = 0, grad = 0, jac = 0, hess = 0;
    stats->NumberOfEvaluations(obj, con, grad, jac, hess);
    r.evaluations = obj;
  }
  return why;
}

// One Ipopt application: options, initialisation, the solve. Holds the process-wide lock;
// returns why it stopped, and no exception escapes.
std::string Run(const Problem& problem, const SolverOptions& options, bool exact, SolveResult& r) {
  const std::lock_guard<std::mutex> lock(IpoptMutex());
  const detail::Stopwatch clock;
  std::string why;
  try {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication();
    OptionWriter writer(*app->Options(), r);
    SetOptions(writer, options, exact);
    if (!writer.refused().empty()) {
      why = "Ipopt refused options: " + writer.refused();
      r.solver_status = "Invalid_Option";
    } else if (const auto init = app->Initialize(""); init != Ipopt::Solve_Succeeded) {  // "": no file
      r.solver_status = ToString(init);
      why = "Ipopt initialisation failed";
    } else {
      Ipopt::SmartPtr<ProblemTnlp> tnlp = new ProblemTnlp(problem, exact);
      const Ipopt::ApplicationReturnStatus status =
          app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(tnlp)));
      why = ReadOutcome(status, *tnlp, *app, r);
    }
  } catch (const Ipopt::IpoptException& e) {
    r.status = SolveStatus::kFailed;
    why = "Ipopt threw: " + e.Message();
  } catch (const std::exception& e) {
    r.status = SolveStatus::kFailed;
    why = std::string("Ipopt threw: ") + e.what();
  } catch (...) {
    r.status = SolveStatus::kFailed;
    why = "Ipopt threw an unknown exception";
  }
  r.wall_time_s = clock.Seconds();
  return why;
}

SolveResult IpoptSolver::Solve(const Problem& problem, const SolverOptions& options) const {
  detail::ValidateOptions(options);
  detail::ValidateProblem(problem, Name());

  SolveResult r;
  r.solver = Name();
  r.options = options;
  r.x = problem.InitialValues();
  std::string notes;
  const bool exact = options.exact_hessian && problem.HasHessian();
  if (options.exact_hessian && !exact) {
    r.options.exact_hessian = false;
    notes = "some pieces have no Hessian: Ipopt used limited-memory (quasi-Newton) Hessians";
  }
  if (!enabled()) {
    r.message = "ipopt is not enabled";
    return r;
  }
  r.message = Run(problem, options, exact, r);
  if (!notes.empty()) r.message += (r.message.empty() ? "" : "; ") + notes;
  detail::Certify(problem, r);
  return r;
}

}  // namespace

void RegisterIpoptSolver(Registry<SolverEntry>& registry) {
  SolverCapabilities caps;
  caps.exact_hessian = true;
  caps.detects_infeasibility = true;
  registry.Add({"ipopt", "Ipopt 3.11: interior point (MUMPS), exact Jacobian and Hessian (limited-memory when a piece has none)",
                caps, [] { return std::make_unique<IpoptSolver>(); }});
}

}  // namespace concord::nlp
