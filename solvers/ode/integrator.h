// The ODE problem (OdeSystem), the options and results of an integration, and the short entry
// point Integrate. The work is done by one event driver (solvers/ode/driver.h) over one of the
// registered backends (solvers/ode/backend.h). Nothing here knows what a robot is.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace concord::ode {

// y' = f(t, y) with optional quadratures q' = g(t, y), q(t0) = 0. f and g are smooth between the
// breakpoints the system lists; integrators never step across one.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;

  virtual int StateSize() const = 0;
  virtual int QuadratureSize() const { return 0; }

  // Sorted, unique times strictly inside (t0, t1) where f or g is discontinuous.
  virtual std::vector<double> Breakpoints(double t0, double t1) const { return {}; }

  // Called before integrating over [ta, tb], which holds no breakpoint inside. Until the next
  // call, f and g must evaluate the piece active on the open interval (ta, tb), at the ends too:
  // the system never decides a piece from t alone (no floor(t / T) at a boundary).
  virtual void BeginSegment(double ta, double tb) {}

  // Called at each breakpoint t before the integrator restarts; the system may reset y in place.
  virtual void AtBreakpoint(double t, double* y) {}

  // Return false when the evaluation is not finite (the integrator then stops with kNonFinite).
  virtual bool Rhs(double t, const double* y, double* ydot) = 0;
  virtual bool QuadratureRhs(double t, const double* y, double* qdot) { return true; }
  // Rhs and then QuadratureRhs at the same (t, y), for an integrator that needs both: the same
  // values and result, in one call, so that a system can compute both in one pass. When it returns
  // false, what it wrote is unspecified.
  virtual bool RhsWithQuadratures(double t, const double* y, double* ydot, double* qdot) {
    return Rhs(t, y, ydot) && QuadratureRhs(t, y, qdot);
  }
  // True when Rhs and QuadratureRhs check every value they write themselves (they return false
  // for any value that is not finite), so that an integrator need not scan them again.
  virtual bool ChecksFinite() const { return false; }
  // True when every integrand is >= 0 (squares, absolute values, norms): the driver then never
  // reports a quadrature below a value it reported before (solvers/ode/monotone_quadratures.h).
  virtual bool QuadraturesNonDecreasing() const { return false; }
  // What quadrature k is, for messages ("ise of robot 2").
  virtual std::string QuadratureName(int k) const { return "quadrature " + std::to_string(k); }

  // Optional analytic Jacobian df/dy in compressed sparse column form (for sparse direct solvers).
  virtual bool HasJacobian() const { return false; }
  virtual void JacobianPattern(std::vector<int>& colptr, std::vector<int>& rowind) const {}
  // values[k] is the entry of the pattern's k-th nonzero.
  virtual bool Jacobian(double t, const double* y, double* values) { return false; }

  // Optional partition of the states into blocks coupled strongly inside and weakly between (for
  // block preconditioners of implicit methods, with the Jacobian above): block[k] in [0, B) for
  // state k, every id used. Empty: the system offers none.
  virtual std::vector<int> StateBlocks() const { return {}; }

  // Called after every accepted internal step with the state at its end (peaks over steps).
  virtual void OnStep(double t, const double* y) {}

  // State events: root functions g_k(t, y), k = 0 .. RootCount() - 1, continuous along a solution.
  // The integrator stops at the first sign change in the direction RootDirection(k) admits (+1:
  // from negative to positive only, -1: the reverse, 0: either), located to about 100 machine
  // epsilons of t, and returns there with the state just past the crossing (IntegrationResult::
  // event). A g_k exactly zero at the start of a segment counts from where it first leaves zero, so
  // a caller restarting at an event does not find the same event again. Roots returns false when
  // a value is not finite (the integrator then stops with kNonFinite).
  virtual int RootCount() const { return 0; }
  virtual int RootDirection(int k) const { return 0; }
  virtual bool Roots(double t, const double* y, double* g) { return true; }
};

// Preconditioner of an iterative linear solver (cvode-bdf with spgmr). kBlockJacobi: I - gamma*J
// restricted to the system's StateBlocks, J from its analytic Jacobian (solvers/ode/block_jacobi.h).
enum class Preconditioner { kNone, kBlockJacobi };
std::string ToString(Preconditioner p);  // "none", "block-jacobi"

struct IntegratorOptions {
  // A registered backend (Integrators()): cvode-bdf | cvode-adams | dopri5 | euler | rk4 built in.
  std::string name = "dopri5";
  double rtol = 1e-8;
  double atol = 1e-10;
  double step = 1e-3;       // fixed-step methods (euler, rk4)
  double output_dt = 0.01;  // uniform output grid, independent of internal steps
  // The grid is output_origin + k * output_dt (NaN: the origin is t0). A caller that restarts at an
  // event keeps the first run's origin and sets output_at_t0 = false: the samples of all its runs
  // then lie on one grid, none repeated (the run that stopped at t0 gave the grid point at t0).
  double output_origin = std::numeric_limits<double>::quiet_NaN();
  bool output_at_t0 = true;  // the grid point at t0, when t0 is one
  bool output_at_t1 = true;  // t1 itself even when it is off the grid (a grid point at t1 always)
  long max_steps = 5'000'000;  // over the whole run
  std::string linear_solver = "dense";  // one the backend lists (cvode-bdf: dense | klu | spgmr)
  // CVODES: quadratures in the error test. On by default: off, the metrics are integrated with
  // steps chosen for the state alone, which can be far too long for them.
  bool quadrature_error_control = true;
  double max_step = 0.0;                  // 0: no limit
  Preconditioner preconditioner = Preconditioner::kNone;  // with an iterative linear solver only
};

enum class IntegratorStatus {
  kOk,
  kTooMuchWork,
  kErrorTestFailures,
  kConvergenceFailures,
  kNonFinite,
  kFailed,
  kCancelled,  // the run's cancellation flag was raised (checked between steps)
};
std::string ToString(IntegratorStatus s);

struct IntegratorStats {
  long steps = 0;
  long rhs_evals = 0;  // evaluations of f (quadrature evaluations not counted)
  long jac_evals = 0;
  long linear_setups = 0;
  long error_test_failures = 0;
  long nonlinear_conv_failures = 0;
  long restarts = 0;  // re-initialisations: at breakpoints, and after each handled event
  // Iterative linear solvers (spgmr): Krylov iterations, their convergence failures, and the
  // preconditioner's setups with a new Jacobian (preconditioner_evals) and solves.
  long linear_iterations = 0;
  long linear_conv_failures = 0;
  long preconditioner_evals = 0;
  long preconditioner_solves = 0;
  double wall_time_s = 0.0;
};

// Where an integration stopped at a state event.
struct StateEvent {
  double t = 0.0;
  // Per root function: +1 rose through zero, -1 fell through zero, 0 no crossing at t.
  std::vector<int> roots;
  bool Found(int k) const { return roots.at(k) != 0; }
};

// Where a run stopped at a time event (solvers/ode/driver.h).
struct TimeEventStop {
  double t = 0.0;
  std::vector<int> sources;  // the time-event sources due at t, by the order they were added
};

struct IntegrationResult {
  IntegratorStatus status = IntegratorStatus::kOk;
  std::string message;  // empty when kOk
  double t_reached = 0.0;
  // Set when the run stopped early, still kOk, at a state event: t_reached == event->t.
  std::optional<StateEvent> event;
  // Set when the run stopped early, still kOk, at a time event: t_reached == time_event->t.
  std::optional<TimeEventStop> time_event;
  // State and quadratures at t_reached (to restart from); empty when the integration failed
  // (kept when it was cancelled: the state at t_reached is good).
  std::vector<double> y_end, q_end;
  IntegratorStats stats;
  IntegratorOptions options;
  bool ok() const { return status == IntegratorStatus::kOk; }
  bool stopped_at_event() const { return event.has_value(); }
};

// Called at each output time origin + k*dt in [t0, t1] (never accumulated; see output_at_t0 and
// output_at_t1 for the ends), and at t1, with the state and quadratures there. A run stopped at
// an event gives the grid points up to the event time only.
using OutputFn = std::function<void(double t, const double* y, const double* q)>;

// The short entry point: one run of the driver from t0 to t1 that stops at the first state event.
class Integrator {
 public:
  // Throws as MakeIntegrator does.
  explicit Integrator(IntegratorOptions options);
  const std::string& Name() const { return options_.name; }
  const IntegratorOptions& options() const { return options_; }
  // Never throws on numerical failure: the status says what happened and where. Throws
  // InputError (DimensionError for y0) for a malformed problem or a system the backend cannot take.
  IntegrationResult Integrate(OdeSystem& system, double t0, double t1,
                              const std::vector<double>& y0, const OutputFn& output) const;

 private:
  IntegratorOptions options_;
};

// InputError (solvers/common/errors.h) for a name no backend is registered under, listing the
// names, and for an option out of range or one the backend does not take (field "integrator.X").
std::unique_ptr<Integrator> MakeIntegrator(const IntegratorOptions& options);
void CheckIntegratorOptions(const IntegratorOptions& options);
// The registered backends' names, in registration order.
std::vector<std::string> IntegratorNames();

}  // namespace concord::ode
