// Dormand-Prince 5(4) with its continuous extension and step-size control, over one contiguous
// state, one pass per stage (docs/performance.md, "The dopri5 step"). The controller, the
// interpolant and every per-element expression are those of Boost.Odeint's dense-output
// runge_kutta_dopri5 (default_error_checker, default_step_adjuster), evaluated in the same order,
// so that concord's results did not move when it replaced odeint: tests/solvers/test_dopri5.cpp
// checks the two agree to the bit.
#pragma once

#include <vector>

namespace concord::ode {

// Whether every v[i] is finite: the vectorised check of a state-sized vector (blocks of 8 without
// branches, an exit per block), as cheap as a pass can be.
bool AllFiniteVector(const double* v, int n);

class Dopri5Stepper {
 public:
  // f(t, x) into dx; false when the system cannot be evaluated there.
  class Rhs {
   public:
    virtual bool operator()(double t, const double* x, double* dx) = 0;

   protected:
    ~Rhs() = default;
  };

  struct Outcome {
    enum class Kind { kAccepted, kEvaluationFailed, kTooManyTrials };
    Kind kind = Kind::kAccepted;
    double t_old = 0.0, t_new = 0.0;  // kAccepted: the step
    double t_fail = 0.0;              // kEvaluationFailed: where f could not be evaluated
  };

  // Trials of one DoStep before it gives up (odeint's failed_step_checker counts every trial,
  // the last one included).
  static constexpr int kMaxTrials = 500;

  // max_dt 0: no limit.
  Dopri5Stepper(double atol, double rtol, double max_dt) : atol_(atol), rtol_(rtol), max_dt_(max_dt) {}

  // size components, of which f reads only the first `read` (the rest are quadratures: integrated
  // and error-controlled, never an input of f), so the stage states are built for those alone.
  void Resize(int size, int read);
  // Starts from (t, x) with the trial step dt; f at (t, x) is evaluated by the next DoStep.
  // x == CurrentState() keeps the state (only the time, the step and the derivative are reset).
  void Initialize(const double* x, double t, double dt);
  // One accepted step (rejected trials retried with smaller steps), or why none was.
  Outcome DoStep(Rhs& f);

  const double* CurrentState() const { return x_[cur_].data(); }
  double CurrentTime() const { return t_; }
  double CurrentTimeStep() const { return dt_; }
  // Whether every component of the current state is finite (checked as the step computed it).
  bool StateFinite() const { return finite_; }
  // The continuous extension over the last accepted step at t, its first `head` components into
  // y and the rest into q.
  void CalcState(double t, double* y, int head, double* q) const;

 private:
  enum class Trial { kAccepted, kRejected, kEvaluationFailed };
  Trial TryStep(Rhs& f, double& t_fail);
  double Decrease(double dt, double err) const;
  double Increase(double dt, double err) const;

  double atol_, rtol_, max_dt_;
  int size_ = 0, read_ = 0;
  std::vector<double> x_[2], dx_[2];  // the current state and its derivative, and the other pair
  int cur_ = 0;
  std::vector<double> xt_, k2_, k3_, k4_, k5_, k6_;
  double t_ = 0.0, t_old_ = 0.0, dt_ = 0.0;
  bool deriv_ok_ = false;  // dx_[cur_] is f at (t_, x_[cur_])
  bool finite_ = true;     // of the last trial's new state
};

}  // namespace concord::ode
