// CVODES backends: BDF with Newton (dense, KLU or SPGMR linear solver) and Adams with fixed-point
// iteration. A fresh start makes a new set of SUNDIALS objects; breakpoints only re-initialise them
// (CVodeReInit after a stop time, as in SUNDIALS' cvDisc_dns example). CVODES locates state events
// itself (native_state_events), with its own Illinois iteration on its own interpolant.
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
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "solvers/common/errors.h"
#include "solvers/ode/backend.h"
#include "solvers/ode/backend_support.h"
#include "solvers/ode/block_jacobi.h"

namespace concord::ode {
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

  // SPGMR with the block Jacobi preconditioner (values above hold J at its last evaluation).
  bool preconditioned = false;
  BlockJacobi block_jacobi;
  long preconditioner_jacobians = 0;  // Jacobian evaluations made by the preconditioner's setups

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

// The preconditioner's setup: J's diagonal blocks, new when CVODES does not let the last ones be
// reused (jok false), then I - gamma*J_b factored. A zero pivot is recoverable (a smaller step).
int PrecSetupCallback(realtype t, N_Vector y, N_Vector /*fy*/, booleantype jok, booleantype* jcur,
                      realtype gamma, void* user_data) {
  auto* d = static_cast<CallbackData*>(user_data);
  if (!jok) {
    const int nnz = static_cast<int>(d->values.size());
    if (!d->system->Jacobian(t, N_VGetArrayPointer(y), d->values.data()) ||
        !AllFinite(d->values.data(), nnz)) {
      return d->Failure(t, FailureKind::kJacobian);
    }
    d->block_jacobi.Gather(d->values.data());
    ++d->preconditioner_jacobians;
  }
  *jcur = jok ? SUNFALSE : SUNTRUE;
  return d->block_jacobi.Factor(gamma) ? 0 : 1;
}

int PrecSolveCallback(realtype /*t*/, N_Vector /*y*/, N_Vector /*fy*/, N_Vector r, N_Vector z,
                      realtype /*gamma*/, realtype /*delta*/, int /*lr*/, void* user_data) {
  auto* d = static_cast<CallbackData*>(user_data);
  d->block_jacobi.Solve(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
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
    throw InputError(kRunSource, "system.JacobianPattern()", what + " (compressed sparse column)");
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
    if (CVodeGetNumLinIters(mem, &v) == CV_SUCCESS) s.linear_iterations += v;
    if (CVodeGetNumLinConvFails(mem, &v) == CV_SUCCESS) s.linear_conv_failures += v;
    if (CVodeGetNumPrecEvals(mem, &v) == CV_SUCCESS) s.preconditioner_evals += v;
    if (CVodeGetNumPrecSolves(mem, &v) == CV_SUCCESS) s.preconditioner_solves += v;
  }
}


class CvodesBackend final : public Backend {
 public:
  CvodesBackend(const IntegratorOptions& options, bool bdf) : o_(options), bdf_(bdf) {}
  ~CvodesBackend() override { Release(); }

  void Bind(OdeSystem& system) override;
  StepResult Reinitialise(double t, const double* y, const double* q, Restart how) override;
  StepResult Step(double t_stop, double tol) override;
  bool DenseOutput(double t, double* y, double* q) override;
  void EndStepAt(double, const double*, const double*) override {
    CONCORD_THROW_UNLESS(false, "CVODES locates its state events itself");
  }
  const double* State() override { return yv_; }
  const double* Quadratures() override;
  IntegratorStats Stats() const override;

 private:
  void BindBlockJacobi(const OdeSystem& system);
  StepResult Create(double t, const double* y, const double* q);
  StepResult CreateSolvers();
  StepResult CreateQuadraturesAndRoots();
  StepResult Failed(std::string message) const {
    return StepResult::Failure(IntegratorStatus::kFailed, o_.name + ": " + std::move(message), t_now_);
  }
  StepResult SetupFailed(const char* call, int flag) const {
    return Failed("setup failed: " + std::string(call) + " returned " + FlagName(flag) +
                  (data_.last_error.empty() ? "" : ": ") + data_.last_error);
  }
  StepResult FailureFromFlag(int flag) const;
  void Accumulate();  // the session's counters into accumulated_ (before they restart)
  void Release();     // CVODES memory first, the context last

  IntegratorOptions o_;
  bool bdf_;
  bool use_jacobian_ = false, sparse_ = false;
  OdeSystem* system_ = nullptr;
  int n_ = 0, nq_ = 0, nr_ = 0;
  CallbackData data_;
  ContextPtr ctx_;
  VectorPtr y_, y_out_, q_, q_out_;
  MatrixPtr matrix_;
  LinearSolverPtr linear_solver_;
  NonlinearSolverPtr nonlinear_solver_;
  CvodePtr mem_;
  double* yv_ = nullptr;
  double* yov_ = nullptr;
  double* qv_ = nullptr;   // q_dummy_ when there are no quadratures
  double* qov_ = nullptr;
  std::vector<double> q_dummy_ = std::vector<double>(1, 0.0);
  std::vector<int> root_dirs_, roots_found_;
  double t_prev_ = 0.0, t_now_ = 0.0;  // the last step: [t_prev_, t_now_]
  double stop_ = 0.0;
  bool stop_set_ = false;
  bool q_current_ = false;        // qv_ holds q(t_now_)
  bool session_stepped_ = false;  // CVode was called since the last (re)initialisation
  IntegratorStats accumulated_;
};

void CvodesBackend::Bind(OdeSystem& system) {
  const std::string& ls_name = o_.linear_solver;
  if (bdf_ && ls_name == "klu" && !system.HasJacobian()) {
    throw InputError(kRunSource, "integrator.linear_solver",
                     "cvode-bdf with 'klu' needs the system's analytic sparse Jacobian, but the system "
                     "has none (HasJacobian() is false); use 'dense' or 'spgmr'");
  }
  // The dense solver uses the analytic Jacobian when there is one, CVODES' difference quotients
  // otherwise; SPGMR is matrix-free (difference-quotient Jacobian-vector products).
  use_jacobian_ = bdf_ && system.HasJacobian() && ls_name != "spgmr";
  sparse_ = bdf_ && ls_name == "klu";
  const bool preconditioned = bdf_ && ls_name == "spgmr" && o_.preconditioner == Preconditioner::kBlockJacobi;
  system_ = &system;
  n_ = system.StateSize();
  nq_ = system.QuadratureSize();
  nr_ = system.RootCount();
  data_.system = &system;
  data_.n = n_;
  data_.nq = nq_;
  data_.nr = nr_;
  data_.sparse = sparse_;
  if (use_jacobian_) LoadJacobianPattern(system, n_, sparse_, data_);
  data_.preconditioned = preconditioned;
  data_.preconditioner_jacobians = 0;
  if (preconditioned) BindBlockJacobi(system);
}

// The block Jacobi preconditioner takes its blocks from the system's analytic Jacobian.
void CvodesBackend::BindBlockJacobi(const OdeSystem& system) {
  const std::vector<int> blocks = system.StateBlocks();
  if (!system.HasJacobian() || blocks.empty()) {
    throw InputError(kRunSource, "integrator.preconditioner",
                     "'block-jacobi' needs the system's analytic Jacobian and its state blocks, but the system has " +
                         std::string(system.HasJacobian() ? "no state blocks (StateBlocks() is empty)"
                                                          : "no analytic Jacobian (HasJacobian() is false)") +
                         "; use 'none'");
  }
  LoadJacobianPattern(system, n_, false, data_);
  data_.block_jacobi.Build(n_, data_.sys_colptr, data_.sys_rowind, blocks);
}

void CvodesBackend::Release() {
  mem_.reset();
  nonlinear_solver_.reset();
  linear_solver_.reset();
  matrix_.reset();
  q_out_.reset();
  q_.reset();
  y_out_.reset();
  y_.reset();
  ctx_.reset();
}

StepResult CvodesBackend::Reinitialise(double t, const double* y, const double* q, Restart how) {
  Accumulate();
  t_prev_ = t_now_ = t;
  stop_set_ = false;
  q_current_ = true;
  if (how == Restart::kFresh || !mem_) return Create(t, y, q);
  std::copy(y, y + n_, yv_);
  std::copy(q, q + nq_, qv_);
  int flag = CVodeReInit(mem_.get(), t, y_.get());
  if (flag != CV_SUCCESS) return SetupFailed("CVodeReInit", flag);
  if (nq_ > 0) {
    flag = CVodeQuadReInit(mem_.get(), q_.get());
    if (flag != CV_SUCCESS) return SetupFailed("CVodeQuadReInit", flag);
  }
  data_.tracker.Accepted(t);
  return {};
}

// A new set of SUNDIALS objects at (t, y, q), as at the start of a run.
StepResult CvodesBackend::Create(double t, const double* y, const double* q) {
  Release();
  data_.tracker = FailureTracker();
  data_.failure = FailureKind::kNone;
  data_.last_error.clear();
  SUNContext raw_ctx = nullptr;
  if (SUNContext_Create(nullptr, &raw_ctx) != 0 || raw_ctx == nullptr) return Failed("SUNContext_Create failed");
  ctx_.reset(raw_ctx);
  y_.reset(N_VNew_Serial(n_, ctx_.get()));
  y_out_.reset(N_VNew_Serial(n_, ctx_.get()));
  if (nq_ > 0) {
    q_.reset(N_VNew_Serial(nq_, ctx_.get()));
    q_out_.reset(N_VNew_Serial(nq_, ctx_.get()));
  }
  if (!y_ || !y_out_ || (nq_ > 0 && (!q_ || !q_out_))) return Failed("N_VNew_Serial failed");
  yv_ = N_VGetArrayPointer(y_.get());
  yov_ = N_VGetArrayPointer(y_out_.get());
  qv_ = nq_ > 0 ? N_VGetArrayPointer(q_.get()) : q_dummy_.data();
  qov_ = nq_ > 0 ? N_VGetArrayPointer(q_out_.get()) : q_dummy_.data();
  std::copy(y, y + n_, yv_);
  std::copy(q, q + nq_, qv_);

  mem_.reset(CVodeCreate(bdf_ ? CV_BDF : CV_ADAMS, ctx_.get()));
  if (!mem_) return Failed("CVodeCreate failed");
  void* cv = mem_.get();
  int flag = CVodeSetErrHandlerFn(cv, ErrorHandler, &data_);
  if (flag != CV_SUCCESS) return SetupFailed("CVodeSetErrHandlerFn", flag);
  flag = CVodeInit(cv, RhsCallback, t, y_.get());
  if (flag != CV_SUCCESS) return SetupFailed("CVodeInit", flag);
  flag = CVodeSetUserData(cv, &data_);
  if (flag != CV_SUCCESS) return SetupFailed("CVodeSetUserData", flag);
  flag = CVodeSStolerances(cv, o_.rtol, o_.atol);
  if (flag != CV_SUCCESS) return SetupFailed("CVodeSStolerances", flag);
  if (o_.max_step > 0.0) {
    flag = CVodeSetMaxStep(cv, o_.max_step);
    if (flag != CV_SUCCESS) return SetupFailed("CVodeSetMaxStep", flag);
  }
  StepResult r = CreateSolvers();
  if (r.failed()) return r;

  r = CreateQuadraturesAndRoots();
  if (r.failed()) return r;
  data_.tracker.Accepted(t);
  return {};
}

// BDF: Newton with the dense, KLU or SPGMR linear solver; Adams: fixed-point iteration.
StepResult CvodesBackend::CreateSolvers() {
  void* cv = mem_.get();
  int flag = CV_SUCCESS;
  if (!bdf_) {
    nonlinear_solver_.reset(SUNNonlinSol_FixedPoint(y_.get(), 0, ctx_.get()));
    if (!nonlinear_solver_) return Failed("SUNNonlinSol_FixedPoint failed");
    flag = CVodeSetNonlinearSolver(cv, nonlinear_solver_.get());
    if (flag != CV_SUCCESS) return SetupFailed("CVodeSetNonlinearSolver", flag);
    return {};
  }
  const std::string& ls_name = o_.linear_solver;
  if (ls_name == "dense") {
    matrix_.reset(SUNDenseMatrix(n_, n_, ctx_.get()));
    if (matrix_) linear_solver_.reset(SUNLinSol_Dense(y_.get(), matrix_.get(), ctx_.get()));
  } else if (ls_name == "klu") {
    matrix_.reset(SUNSparseMatrix(n_, n_, static_cast<sunindextype>(data_.rowind.size()), CSC_MAT,
                                  ctx_.get()));
    if (matrix_) linear_solver_.reset(SUNLinSol_KLU(y_.get(), matrix_.get(), ctx_.get()));
  } else {
    const int prec = data_.preconditioned ? SUN_PREC_LEFT : SUN_PREC_NONE;
    linear_solver_.reset(SUNLinSol_SPGMR(y_.get(), prec, 0, ctx_.get()));
  }
  if (!linear_solver_) return Failed("could not create the " + ls_name + " linear solver");
  flag = CVodeSetLinearSolver(cv, linear_solver_.get(), matrix_.get());
  if (flag != CV_SUCCESS) return SetupFailed("CVodeSetLinearSolver", flag);
  if (use_jacobian_) {
    flag = CVodeSetJacFn(cv, JacobianCallback);
    if (flag != CV_SUCCESS) return SetupFailed("CVodeSetJacFn", flag);
  }
  if (data_.preconditioned) {
    flag = CVodeSetPreconditioner(cv, PrecSetupCallback, PrecSolveCallback);
    if (flag != CV_SUCCESS) return SetupFailed("CVodeSetPreconditioner", flag);
  }
  return {};
}

StepResult CvodesBackend::CreateQuadraturesAndRoots() {
  void* cv = mem_.get();
  int flag = CV_SUCCESS;
  if (nq_ > 0) {
    flag = CVodeQuadInit(cv, QuadratureCallback, q_.get());
    if (flag != CV_SUCCESS) return SetupFailed("CVodeQuadInit", flag);
    if (o_.quadrature_error_control) {
      flag = CVodeQuadSStolerances(cv, o_.rtol, o_.atol);
      if (flag != CV_SUCCESS) return SetupFailed("CVodeQuadSStolerances", flag);
    }
    flag = CVodeSetQuadErrCon(cv, o_.quadrature_error_control ? SUNTRUE : SUNFALSE);
    if (flag != CV_SUCCESS) return SetupFailed("CVodeSetQuadErrCon", flag);
  }
  root_dirs_.assign(nr_, 0);
  roots_found_.assign(nr_, 0);
  if (nr_ == 0) return {};
  // CVODES' own root finding (Illinois to 100 epsilons of t); it survives CVodeReInit, and a
  // root exactly zero at a (re)start is inactive until it leaves zero.
  flag = CVodeRootInit(cv, nr_, RootCallback);
  if (flag != CV_SUCCESS) return SetupFailed("CVodeRootInit", flag);
  for (int k = 0; k < nr_; ++k) {
    const int d = system_->RootDirection(k);
    root_dirs_[k] = d > 0 ? 1 : (d < 0 ? -1 : 0);
  }
  flag = CVodeSetRootDirection(cv, root_dirs_.data());
  if (flag != CV_SUCCESS) return SetupFailed("CVodeSetRootDirection", flag);
  flag = CVodeSetNoInactiveRootWarn(cv);
  if (flag != CV_SUCCESS) return SetupFailed("CVodeSetNoInactiveRootWarn", flag);
  return {};
}

StepResult CvodesBackend::Step(double tb, double) {
  void* cv = mem_.get();
  if (!stop_set_ || tb != stop_) {
    const int flag = CVodeSetStopTime(cv, tb);
    if (flag != CV_SUCCESS) return SetupFailed("CVodeSetStopTime", flag);
    stop_ = tb;
    stop_set_ = true;
  }
  realtype tret = t_now_;
  int flag = CVode(cv, tb, y_.get(), &tret, CV_ONE_STEP);
  session_stepped_ = true;
  // The fixed-point solver treats an unrecoverable right-hand side failure as a convergence
  // failure and carries on with ever smaller steps; a failure given up on is final here.
  if (flag >= 0 && data_.failure != FailureKind::kNone) {
    flag = data_.failure == FailureKind::kQuadrature ? CV_UNREC_QRHSFUNC_ERR
           : data_.failure == FailureKind::kJacobian ? CV_LSETUP_FAIL
                                                     : CV_UNREC_RHSFUNC_ERR;
  }
  if (flag < 0) return FailureFromFlag(flag);
  StepResult r;
  if (flag == CV_ROOT_RETURN) {
    // y holds y(tret) at the root.
    r.outcome = StepResult::Outcome::kRoot;
    CVodeGetRootInfo(cv, roots_found_.data());
    r.roots.assign(roots_found_.begin(), roots_found_.end());
  } else {
    r.reached = flag == CV_TSTOP_RETURN || tret >= tb;
    if (r.reached) tret = tb;
  }
  r.t = tret;
  data_.tracker.Accepted(tret);
  t_prev_ = t_now_;
  t_now_ = tret;
  q_current_ = false;
  return r;
}

StepResult CvodesBackend::FailureFromFlag(int flag) const {
  const double t_good = data_.tracker.AcceptedTime();
  IntegratorStatus status = IntegratorStatus::kFailed;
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
  std::string what;
  switch (data_.failure) {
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
  std::string message = o_.name + ": " + FlagName(flag) + " after t = " + FormatTime(t_good);
  if (!what.empty()) message += ": " + what + " at t = " + FormatTime(data_.tracker.FailureTime());
  if (!data_.last_error.empty()) message += " (" + data_.last_error + ")";
  return StepResult::Failure(status, message, t_good);
}

bool CvodesBackend::DenseOutput(double t, double* y, double* q) {
  if (t >= t_now_ || Coincide(t, t_now_, t_now_ - t_prev_)) {
    const double* qe = Quadratures();
    std::copy(yv_, yv_ + n_, y);
    std::copy(qe, qe + nq_, q);
    return true;
  }
  // Dense output: CVODES' interpolating polynomial over the last step.
  void* cv = mem_.get();
  if (CVodeGetDky(cv, t, 0, y_out_.get()) != CV_SUCCESS) std::copy(yv_, yv_ + n_, yov_);
  if (nq_ > 0 && CVodeGetQuadDky(cv, t, 0, q_out_.get()) != CV_SUCCESS) {
    realtype tq = 0.0;
    CVodeGetQuad(cv, &tq, q_out_.get());
  }
  std::copy(yov_, yov_ + n_, y);
  std::copy(qov_, qov_ + nq_, q);
  return true;
}

const double* CvodesBackend::Quadratures() {
  if (!q_current_ && nq_ > 0) {
    realtype tq = 0.0;
    CVodeGetQuad(mem_.get(), &tq, q_.get());
  }
  q_current_ = true;
  return qv_;
}

IntegratorStats CvodesBackend::Stats() const {
  IntegratorStats s = accumulated_;
  if (mem_ && session_stepped_) AddSegmentStats(mem_.get(), bdf_, s);
  s.jac_evals += data_.preconditioner_jacobians;
  return s;
}

void CvodesBackend::Accumulate() {
  if (mem_ && session_stepped_) AddSegmentStats(mem_.get(), bdf_, accumulated_);
  session_stepped_ = false;
}

}  // namespace

void RegisterCvodesIntegrators(Registry<IntegratorEntry>& registry) {
  IntegratorCapabilities caps;
  caps.native_state_events = true;
  caps.quadrature_error_control = true;
  caps.dense_output = "CVODES' Nordsieck interpolating polynomial (CVodeGetDky)";
  IntegratorCapabilities bdf = caps;
  bdf.implicit = true;
  bdf.analytic_jacobian = true;
  bdf.linear_solvers = {"dense", "klu", "spgmr"};
  bdf.preconditioned_linear_solvers = {"spgmr"};
  auto factory = [](bool is_bdf) {
    return [is_bdf](const IntegratorOptions& o) { return std::make_unique<CvodesBackend>(o, is_bdf); };
  };
  registry.Add({"cvode-bdf", "SUNDIALS CVODES BDF with Newton (stiff; dense, KLU or SPGMR)", bdf,
                factory(true)});
  registry.Add({"cvode-adams", "SUNDIALS CVODES Adams with fixed-point iteration (non-stiff)", caps,
                factory(false)});
}

}  // namespace concord::ode
