// CVODES backends: BDF with Newton (dense, KLU or SPGMR linear solver) and Adams with fixed-point
// iteration. One set of SUNDIALS objects per Integrate call; breakpoints only re-initialise them.
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_iterative.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "solvers/ode/integrator_impl.h"

namespace concord::ode::detail {
namespace {

// ---- RAII for the SUNDIALS handles ------------------------------------------------------------
struct ContextDeleter {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct CvodeDeleter {
  void operator()(void* m) const { CVodeFree(&m); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using NonlinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter>;
using CvodePtr = std::unique_ptr<void, CvodeDeleter>;

std::string FlagName(int flag) {
  // CVodeGetReturnFlagName hands back malloc'd memory.
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : ("flag " + std::to_string(flag));
  std::free(name);
  return s;
}

enum class FailureKind { kNone, kRhs, kQuadrature, kJacobian, kRoots };

// Everything the C callbacks need; passed to CVODES as user data.
struct CallbackData {
  OdeSystem* system = nullptr;
  int n = 0;
  int nq = 0;
  int nr = 0;  // root functions
  FailureTracker tracker;
  FailureKind failure = FailureKind::kNone;
  std::string last_error;  // last error CVODES reported (it would print it otherwise)

  // Analytic Jacobian. The system's pattern, and for KLU the pattern the matrix holds: the
  // system's plus the diagonal, so that CVODES forming I - gamma*J never has to grow the matrix.
  bool sparse = false;
  std::vector<int> sys_colptr, sys_rowind;
  std::vector<sunindextype> colptr, rowind;  // matrix pattern (KLU)
  std::vector<sunindextype> slot;            // system nonzero k -> matrix nonzero
  std::vector<double> values;                // the system's Jacobian values

  // 1: recoverable (CVODES retries with a smaller step), -1: give up.
  int Failure(double t, FailureKind kind) {
    if (tracker.Retry(t)) return 1;
    failure = kind;
    return -1;
  }
};

int RhsCallback(realtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* d = static_cast<CallbackData*>(user_data);
  double* out = N_VGetArrayPointer(ydot);
  if (d->system->Rhs(t, N_VGetArrayPointer(y), out) && AllFinite(out, d->n)) return 0;
  return d->Failure(t, FailureKind::kRhs);
}

int QuadratureCallback(realtype t, N_Vector y, N_Vector qdot, void* user_data) {
  auto* d = static_cast<CallbackData*>(user_data);
  double* out = N_VGetArrayPointer(qdot);
  if (d->system->QuadratureRhs(t, N_VGetArrayPointer(y), out) && AllFinite(out, d->nq)) return 0;
  return d->Failure(t, FailureKind::kQuadrature);
}

int RootCallback(realtype t, N_Vector y, realtype* gout, void* user_data) {
  auto* d = static_cast<CallbackData*>(user_data);
  if (d->system->Roots(t, N_VGetArrayPointer(y), gout) && AllFinite(gout, d->nr)) return 0;
  d->failure = FailureKind::kRoots;
  return -1;
}

int JacobianCallback(realtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* user_data,
                     N_Vector, N_Vector, N_Vector) {
  auto* d = static_cast<CallbackData*>(user_data);
  const int nnz = static_cast<int>(d->values.size());
  if (!d->system->Jacobian(t, N_VGetArrayPointer(y), d->values.data()) ||
      !AllFinite(d->values.data(), nnz)) {
    return d->Failure(t, FailureKind::kJacobian);
  }
  if (d->sparse) {
    // CVODES zeroes the matrix, pattern included, before each call: write the pattern every time.
    std::copy(d->colptr.begin(), d->colptr.end(), SM_INDEXPTRS_S(jac));
    std::copy(d->rowind.begin(), d->rowind.end(), SM_INDEXVALS_S(jac));
    double* data = SM_DATA_S(jac);
    std::fill(data, data + d->rowind.size(), 0.0);
    for (int k = 0; k < nnz; ++k) data[d->slot[k]] += d->values[k];
  } else {
    SUNMatZero(jac);
    for (int j = 0; j < d->n; ++j) {
      double* col = SUNDenseMatrix_Column(jac, j);
      for (int k = d->sys_colptr[j]; k < d->sys_colptr[j + 1]; ++k) {
        col[d->sys_rowind[k]] += d->values[k];
      }
    }
  }
  return 0;
}

void ErrorHandler(int error_code, const char* /*module*/, const char* function, char* msg,
                  void* user_data) {
  if (error_code == CV_WARNING) return;  // e.g. "t + h = t": not worth a message of its own
  auto* d = static_cast<CallbackData*>(user_data);
  d->last_error = std::string(function ? function : "CVODES") + ": " + (msg ? msg : "");
}

// Reads the system's CSC pattern, checks it and builds the matrix pattern and slot map.
void LoadJacobianPattern(const OdeSystem& system, int n, bool sparse, CallbackData& d) {
  system.JacobianPattern(d.sys_colptr, d.sys_rowind);
  const auto& cp = d.sys_colptr;
  const auto& ri = d.sys_rowind;
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("ODE system Jacobian pattern (compressed sparse column): " + what);
  };
  if (cp.size() != static_cast<std::size_t>(n) + 1) {
    bad("colptr has " + std::to_string(cp.size()) + " entries, expected StateSize()+1 = " +
        std::to_string(n + 1));
  }
  if (cp[0] != 0) bad("colptr[0] must be 0");
  for (int j = 0; j < n; ++j) {
    if (cp[j + 1] < cp[j]) bad("colptr must be non-decreasing (column " + std::to_string(j) + ")");
  }
  if (static_cast<std::size_t>(cp[n]) != ri.size()) {
    bad("colptr[n] = " + std::to_string(cp[n]) + " but rowind has " + std::to_string(ri.size()) +
        " entries");
  }
  for (int r : ri) {
    if (r < 0 || r >= n) bad("row index " + std::to_string(r) + " out of range");
  }
  d.values.assign(ri.size(), 0.0);
  if (!sparse) return;
  d.colptr.assign(1, 0);
  d.rowind.clear();
  d.slot.assign(ri.size(), 0);
  std::vector<int> rows;
  for (int j = 0; j < n; ++j) {
    rows.assign(ri.begin() + cp[j], ri.begin() + cp[j + 1]);
    rows.push_back(j);
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    const auto base = static_cast<sunindextype>(d.rowind.size());
    for (int r : rows) d.rowind.push_back(r);
    for (int k = cp[j]; k < cp[j + 1]; ++k) {
      const auto pos = std::lower_bound(rows.begin(), rows.end(), ri[k]) - rows.begin();
      d.slot[k] = base + static_cast<sunindextype>(pos);
    }
    d.colptr.push_back(static_cast<sunindextype>(d.rowind.size()));
  }
}

class CvodesIntegrator final : public Integrator {
 public:
  explicit CvodesIntegrator(IntegratorOptions options) : options_(std::move(options)) {}
  std::string Name() const override { return options_.name; }
  IntegrationResult Integrate(OdeSystem& system, double t0, double t1,
                              const std::vector<double>& y0, const OutputFn& output) override;

 private:
  IntegratorOptions options_;
};

// CVODES counters restart at every CVodeReInit (the linear solver's at the first step after it),
// so each segment's counts are read at its end and added up.
void AddSegmentStats(void* mem, bool has_linear_solver, IntegratorStats& s) {
  long v = 0;
  if (CVodeGetNumSteps(mem, &v) == CV_SUCCESS) s.steps += v;
  if (CVodeGetNumRhsEvals(mem, &v) == CV_SUCCESS) s.rhs_evals += v;
  if (CVodeGetNumLinSolvSetups(mem, &v) == CV_SUCCESS) s.linear_setups += v;
  if (CVodeGetNumErrTestFails(mem, &v) == CV_SUCCESS) s.error_test_failures += v;
  if (CVodeGetNumNonlinSolvConvFails(mem, &v) == CV_SUCCESS) s.nonlinear_conv_failures += v;
  if (has_linear_solver) {
    // Difference-quotient Jacobian columns and Jacobian-vector products evaluate f too.
    if (CVodeGetNumLinRhsEvals(mem, &v) == CV_SUCCESS) s.rhs_evals += v;
    if (CVodeGetNumJacEvals(mem, &v) == CV_SUCCESS) s.jac_evals += v;
  }
}

IntegrationResult CvodesIntegrator::Integrate(OdeSystem& system, double t0, double t1,
                                              const std::vector<double>& y0,
                                              const OutputFn& output) {
  const Stopwatch clock;
  CheckProblem(system, t0, t1, y0);
  const bool bdf = options_.name == "cvode-bdf";
  const std::string& ls_name = options_.linear_solver;
  if (bdf && ls_name == "klu" && !system.HasJacobian()) {
    throw std::invalid_argument(
        "cvode-bdf with linear_solver 'klu' needs the system's analytic sparse Jacobian, but the "
        "system has none (HasJacobian() is false); use linear_solver 'dense' or 'spgmr'");
  }
  // The dense solver uses the analytic Jacobian when there is one, CVODES' difference quotients
  // otherwise; SPGMR is matrix-free (difference-quotient Jacobian-vector products).
  const bool use_jacobian = bdf && system.HasJacobian() && ls_name != "spgmr";
  const bool sparse = bdf && ls_name == "klu";
  const int n = system.StateSize();
  const int nq = system.QuadratureSize();

  CallbackData data;
  data.system = &system;
  data.n = n;
  data.nq = nq;
  data.sparse = sparse;
  if (use_jacobian) LoadJacobianPattern(system, n, sparse, data);

  IntegrationResult result;
  result.options = options_;
  result.t_reached = t0;
  IntegratorStats& stats = result.stats;

  const std::vector<double> ends = SegmentEnds(system, t0, t1);
  const double seg_tol = TimeTolerance(t0, t1);
  OutputGrid grid(options_, t0, t1);
  const int nr = system.RootCount();
  if (nr < 0) throw std::invalid_argument("ODE system root count must be >= 0, got " + std::to_string(nr));
  data.nr = nr;

  system.BeginSegment(t0, ends.size() > 1 ? ends[1] : t1);
  {
    const std::vector<double> q0(std::max(nq, 1), 0.0);
    while (!grid.Done() && grid.Next() <= t0 + seg_tol) {
      output(grid.Next(), y0.data(), q0.data());
      grid.Advance();
    }
  }
  if (ends.size() == 1) {
    result.y_end = y0;
    result.q_end.assign(nq, 0.0);
    result.stats.wall_time_s = clock.Seconds();
    return result;
  }

  auto finish = [&](IntegratorStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    stats.wall_time_s = clock.Seconds();
    return result;
  };
  auto setup_failed = [&](const char* call, int flag) {
    return finish(IntegratorStatus::kFailed, options_.name + ": setup failed: " + call +
                                                 " returned " + FlagName(flag) +
                                                 (data.last_error.empty() ? "" : ": ") +
                                                 data.last_error);
  };

  // Declaration order is the reverse of the release order: CVODES memory goes first.
  SUNContext raw_ctx = nullptr;
  if (SUNContext_Create(nullptr, &raw_ctx) != 0 || raw_ctx == nullptr) {
    return finish(IntegratorStatus::kFailed, options_.name + ": SUNContext_Create failed");
  }
  ContextPtr ctx(raw_ctx);
  VectorPtr y(N_VNew_Serial(n, ctx.get()));
  VectorPtr y_out(N_VNew_Serial(n, ctx.get()));
  VectorPtr q(nq > 0 ? N_VNew_Serial(nq, ctx.get()) : nullptr);
  VectorPtr q_out(nq > 0 ? N_VNew_Serial(nq, ctx.get()) : nullptr);
  if (!y || !y_out || (nq > 0 && (!q || !q_out))) {
    return finish(IntegratorStatus::kFailed, options_.name + ": N_VNew_Serial failed");
  }
  double* yv = N_VGetArrayPointer(y.get());
  double* yov = N_VGetArrayPointer(y_out.get());
  std::copy(y0.begin(), y0.end(), yv);
  std::vector<double> q_dummy(1, 0.0);  // stands in for q when there are no quadratures
  double* qv = nq > 0 ? N_VGetArrayPointer(q.get()) : q_dummy.data();
  double* qov = nq > 0 ? N_VGetArrayPointer(q_out.get()) : q_dummy.data();
  std::fill(qv, qv + nq, 0.0);

  MatrixPtr matrix;
  LinearSolverPtr linear_solver;
  NonlinearSolverPtr nonlinear_solver;
  CvodePtr mem(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx.get()));
  if (!mem) return finish(IntegratorStatus::kFailed, options_.name + ": CVodeCreate failed");
  void* cv = mem.get();

  int flag = CVodeSetErrHandlerFn(cv, ErrorHandler, &data);
  if (flag != CV_SUCCESS) return setup_failed("CVodeSetErrHandlerFn", flag);
  flag = CVodeInit(cv, RhsCallback, t0, y.get());
  if (flag != CV_SUCCESS) return setup_failed("CVodeInit", flag);
  flag = CVodeSetUserData(cv, &data);
  if (flag != CV_SUCCESS) return setup_failed("CVodeSetUserData", flag);
  flag = CVodeSStolerances(cv, options_.rtol, options_.atol);
  if (flag != CV_SUCCESS) return setup_failed("CVodeSStolerances", flag);
  if (options_.max_step > 0.0) {
    flag = CVodeSetMaxStep(cv, options_.max_step);
    if (flag != CV_SUCCESS) return setup_failed("CVodeSetMaxStep", flag);
  }
  if (bdf) {
    if (ls_name == "dense") {
      matrix.reset(SUNDenseMatrix(n, n, ctx.get()));
      if (matrix) linear_solver.reset(SUNLinSol_Dense(y.get(), matrix.get(), ctx.get()));
    } else if (ls_name == "klu") {
      matrix.reset(SUNSparseMatrix(n, n, static_cast<sunindextype>(data.rowind.size()), CSC_MAT,
                                   ctx.get()));
      if (matrix) linear_solver.reset(SUNLinSol_KLU(y.get(), matrix.get(), ctx.get()));
    } else {
      linear_solver.reset(SUNLinSol_SPGMR(y.get(), SUN_PREC_NONE, 0, ctx.get()));
    }
    if (!linear_solver) {
      return finish(IntegratorStatus::kFailed,
                    options_.name + ": could not create the " + ls_name + " linear solver");
    }
    flag = CVodeSetLinearSolver(cv, linear_solver.get(), matrix.get());
    if (flag != CV_SUCCESS) return setup_failed("CVodeSetLinearSolver", flag);
    if (use_jacobian) {
      flag = CVodeSetJacFn(cv, JacobianCallback);
      if (flag != CV_SUCCESS) return setup_failed("CVodeSetJacFn", flag);
    }
  } else {
    nonlinear_solver.reset(SUNNonlinSol_FixedPoint(y.get(), 0, ctx.get()));
    if (!nonlinear_solver) {
      return finish(IntegratorStatus::kFailed, options_.name + ": SUNNonlinSol_FixedPoint failed");
    }
    flag = CVodeSetNonlinearSolver(cv, nonlinear_solver.get());
    if (flag != CV_SUCCESS) return setup_failed("CVodeSetNonlinearSolver", flag);
  }
  if (nq > 0) {
    flag = CVodeQuadInit(cv, QuadratureCallback, q.get());
    if (flag != CV_SUCCESS) return setup_failed("CVodeQuadInit", flag);
    if (options_.quadrature_error_control) {
      flag = CVodeQuadSStolerances(cv, options_.rtol, options_.atol);
      if (flag != CV_SUCCESS) return setup_failed("CVodeQuadSStolerances", flag);
    }
    flag = CVodeSetQuadErrCon(cv, options_.quadrature_error_control ? SUNTRUE : SUNFALSE);
    if (flag != CV_SUCCESS) return setup_failed("CVodeSetQuadErrCon", flag);
  }
  std::vector<int> root_dirs(nr), roots_found(nr);
  if (nr > 0) {
    // CVODES' own root finding (Illinois to 100 epsilons of t); it survives CVodeReInit, and a
    // root exactly zero at a (re)start is inactive until it leaves zero.
    flag = CVodeRootInit(cv, nr, RootCallback);
    if (flag != CV_SUCCESS) return setup_failed("CVodeRootInit", flag);
    for (int k = 0; k < nr; ++k) {
      const int d = system.RootDirection(k);
      root_dirs[k] = d > 0 ? 1 : (d < 0 ? -1 : 0);
    }
    flag = CVodeSetRootDirection(cv, root_dirs.data());
    if (flag != CV_SUCCESS) return setup_failed("CVodeSetRootDirection", flag);
    flag = CVodeSetNoInactiveRootWarn(cv);
    if (flag != CV_SUCCESS) return setup_failed("CVodeSetNoInactiveRootWarn", flag);
  }

  const bool has_ls = bdf;
  long steps_taken = 0;
  for (std::size_t s = 0; s + 1 < ends.size(); ++s) {
    const double ta = ends[s];
    const double tb = ends[s + 1];
    if (s > 0) {
      system.BeginSegment(ta, tb);
      flag = CVodeReInit(cv, ta, y.get());
      if (flag != CV_SUCCESS) return setup_failed("CVodeReInit", flag);
      if (nq > 0) {
        flag = CVodeQuadReInit(cv, q.get());
        if (flag != CV_SUCCESS) return setup_failed("CVodeQuadReInit", flag);
      }
      ++stats.restarts;
    }
    flag = CVodeSetStopTime(cv, tb);
    if (flag != CV_SUCCESS) return setup_failed("CVodeSetStopTime", flag);
    data.tracker.Accepted(ta);
    double t_prev = ta;
    bool reached = false;
    while (!reached) {
      if (steps_taken >= options_.max_steps) {
        AddSegmentStats(cv, has_ls, stats);
        result.t_reached = t_prev;
        return finish(IntegratorStatus::kTooMuchWork,
                      TooMuchWorkMessage(options_.name, options_.max_steps, t1, t_prev));
      }
      realtype tret = t_prev;
      flag = CVode(cv, tb, y.get(), &tret, CV_ONE_STEP);
      // The fixed-point solver treats an unrecoverable right-hand side failure as a convergence
      // failure and carries on with ever smaller steps; a failure given up on is final here.
      if (flag >= 0 && data.failure != FailureKind::kNone) {
        flag = data.failure == FailureKind::kQuadrature ? CV_UNREC_QRHSFUNC_ERR
               : data.failure == FailureKind::kJacobian ? CV_LSETUP_FAIL
                                                        : CV_UNREC_RHSFUNC_ERR;
      }
      if (flag < 0) {
        AddSegmentStats(cv, has_ls, stats);
        result.t_reached = data.tracker.AcceptedTime();
        IntegratorStatus status = IntegratorStatus::kFailed;
        std::string what;
        switch (flag) {
          case CV_TOO_MUCH_WORK:
            status = IntegratorStatus::kTooMuchWork;
            break;
          case CV_ERR_FAILURE:
            status = IntegratorStatus::kErrorTestFailures;
            break;
          case CV_CONV_FAILURE:
          case CV_LSETUP_FAIL:
          case CV_LSOLVE_FAIL:
          case CV_NLS_FAIL:
          case CV_NLS_SETUP_FAIL:
            status = IntegratorStatus::kConvergenceFailures;
            break;
          case CV_RHSFUNC_FAIL:
          case CV_FIRST_RHSFUNC_ERR:
          case CV_REPTD_RHSFUNC_ERR:
          case CV_UNREC_RHSFUNC_ERR:
          case CV_QRHSFUNC_FAIL:
          case CV_FIRST_QRHSFUNC_ERR:
          case CV_REPTD_QRHSFUNC_ERR:
          case CV_UNREC_QRHSFUNC_ERR:
            status = IntegratorStatus::kNonFinite;
            break;
          default:
            break;
        }
        switch (data.failure) {
          case FailureKind::kRhs:
            what = "right-hand side not finite";
            break;
          case FailureKind::kQuadrature:
            what = "quadrature right-hand side not finite";
            break;
          case FailureKind::kJacobian:
            what = "Jacobian not finite";
            status = IntegratorStatus::kNonFinite;  // a Jacobian failure surfaces as LSETUP_FAIL
            break;
          case FailureKind::kRoots:
            what = "root functions not finite";
            status = IntegratorStatus::kNonFinite;
            break;
          case FailureKind::kNone:
            break;
        }
        std::string message = options_.name + ": " + FlagName(flag) + " after t = " +
                              FormatTime(result.t_reached);
        if (!what.empty()) message += ": " + what + " at t = " + FormatTime(data.tracker.FailureTime());
        if (!data.last_error.empty()) message += " (" + data.last_error + ")";
        return finish(status, message);
      }
      if (flag == CV_ROOT_RETURN) {
        // y holds y(tret) at the root; outputs up to it, then stop there.
        StateEvent ev;
        ev.t = tret;
        ev.roots.assign(nr, 0);
        CVodeGetRootInfo(cv, roots_found.data());
        for (int k = 0; k < nr; ++k) ev.roots[k] = roots_found[k];
        data.tracker.Accepted(tret);
        system.OnStep(tret, yv);
        if (nq > 0) {
          realtype tq = 0.0;
          CVodeGetQuad(cv, &tq, q.get());
        }
        const double bound = tret + OutputGrid::BoundaryTolerance(options_.output_dt, tret);
        while (!grid.Done() && grid.Next() <= bound) {
          const double t = grid.Next();
          if (t >= tret || Coincide(t, tret, tret - t_prev)) {
            output(t, yv, qv);
          } else {
            if (CVodeGetDky(cv, t, 0, y_out.get()) != CV_SUCCESS) std::copy(yv, yv + n, yov);
            if (nq > 0 && CVodeGetQuadDky(cv, t, 0, q_out.get()) != CV_SUCCESS) {
              std::copy(qv, qv + nq, qov);
            }
            output(t, yov, qov);
          }
          grid.Advance();
        }
        AddSegmentStats(cv, has_ls, stats);
        result.t_reached = tret;
        result.event = std::move(ev);
        result.y_end.assign(yv, yv + n);
        result.q_end.assign(qv, qv + nq);
        return finish(IntegratorStatus::kOk, "");
      }
      ++steps_taken;
      reached = flag == CV_TSTOP_RETURN || tret >= tb;
      if (reached) tret = tb;
      data.tracker.Accepted(tret);
      system.OnStep(tret, yv);

      // Outputs in (t_prev, tret]; at the segment end also those within seg_tol past it.
      bool have_q_end = false;
      while (!grid.Done()) {
        const double t = grid.Next();
        if (!(t <= tret || (reached && t <= tb + seg_tol))) break;
        if (t >= tret || Coincide(t, tret, tret - t_prev)) {
          if (nq > 0 && !have_q_end) {
            realtype tq = 0.0;
            CVodeGetQuad(cv, &tq, q.get());
            have_q_end = true;
          }
          output(t, yv, qv);
        } else {
          // Dense output: CVODES' interpolating polynomial over the last step.
          if (CVodeGetDky(cv, t, 0, y_out.get()) != CV_SUCCESS) std::copy(yv, yv + n, yov);
          if (nq > 0 && CVodeGetQuadDky(cv, t, 0, q_out.get()) != CV_SUCCESS) {
            realtype tq = 0.0;
            CVodeGetQuad(cv, &tq, q_out.get());
          }
          output(t, yov, qov);
        }
        grid.Advance();
      }
      if (reached && nq > 0 && !have_q_end) {
        realtype tq = 0.0;
        CVodeGetQuad(cv, &tq, q.get());  // q(tb) restarts the next segment
      }
      t_prev = tret;
    }
    AddSegmentStats(cv, has_ls, stats);
    result.t_reached = tb;
    if (s + 2 < ends.size()) system.AtBreakpoint(tb, yv);
  }
  result.t_reached = t1;
  result.y_end.assign(yv, yv + n);
  result.q_end.assign(qv, qv + nq);  // q(tb) of the last segment
  return finish(IntegratorStatus::kOk, "");
}

}  // namespace

std::unique_ptr<Integrator> MakeCvodesIntegrator(const IntegratorOptions& options) {
  return std::make_unique<CvodesIntegrator>(options);
}

}  // namespace concord::ode::detail
