// The dopri5 backend as it was before concord wrote its own stepper: Boost.Odeint's dense-output
// runge_kutta_dopri5 behind the same driver contract. Kept only as the reference that
// tests/solvers/test_dopri5.cpp compares the production backend (solvers/ode/backends/dopri5.cpp)
// against, bit for bit; registered there under the name "dopri5-odeint".
#pragma once

#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "solvers/ode/backend.h"
#include "solvers/ode/backend_support.h"

namespace concord::ode::testing {
namespace odeint_reference {

namespace odeint = boost::numeric::odeint;
using Vec = std::vector<double>;  // odeint's state type
using Stepper = odeint::runge_kutta_dopri5<Vec>;
using DenseStepper = odeint::result_of::make_dense_output<Stepper>::type;

// Thrown through odeint when the system cannot be evaluated; caught in Step.
struct EvaluationFailure {
  double t;
};

struct OdeintRhs {
  OdeSystem* system;
  int n;
  int nq;
  long* rhs_evals;
  void operator()(const Vec& x, Vec& dx, double t) const {
    ++*rhs_evals;
    const bool ok = system->Rhs(t, x.data(), dx.data()) && AllFinite(dx.data(), n) &&
                    (nq == 0 || (system->QuadratureRhs(t, x.data(), dx.data() + n) &&
                                 AllFinite(dx.data() + n, nq)));
    if (!ok) throw EvaluationFailure{t};
  }
};

class OdeintDopri5Backend final : public Backend {
 public:
  explicit OdeintDopri5Backend(const IntegratorOptions& options) : o_(options) {}

  void Bind(OdeSystem& system) override;
  StepResult Reinitialise(double t, const double* y, const double* q, Restart how) override;
  StepResult Step(double t_stop, double tol) override;
  bool DenseOutput(double t, double* y, double* q) override;
  bool EventState(double t, double* y, double* q) override;
  void EndStepAt(double t, const double* y, const double* q) override;
  const double* State() override { return x_.data(); }
  const double* Quadratures() override { return x_.data() + n_; }
  IntegratorStats Stats() const override { return stats_; }

 private:
  // Initial step from the scaled sizes of y and f (Hairer, Norsett & Wanner, II.4), in odeint's
  // max norm.
  double InitialStep(double t);
  StepResult NonFinite(double t_fail) const {
    return StepResult::Failure(IntegratorStatus::kNonFinite, NonFiniteMessage(o_.name, t_fail, t_), t_);
  }

  IntegratorOptions o_;
  OdeSystem* system_ = nullptr;
  int n_ = 0, nq_ = 0, ne_ = 0;
  Vec x_, xo_, dx_;
  std::optional<DenseStepper> stepper_;
  FailureTracker tracker_;
  IntegratorStats stats_;
  double t_ = 0.0;        // the last accepted time (the end of the last step)
  double h_ = 0.0;        // the last step's length before landing on a stop time
  double dt_next_ = 0.0;  // step size carried from one segment to the next
  double dt_cut_ = 0.0;   // the step size proposed before the last shortening to a stop time
  bool pending_init_ = false;
};

inline void OdeintDopri5Backend::Bind(OdeSystem& system) {
  system_ = &system;
  n_ = system.StateSize();
  nq_ = system.QuadratureSize();
  ne_ = n_ + nq_;
  x_.assign(ne_, 0.0);
  xo_ = dx_ = x_;
}

inline double OdeintDopri5Backend::InitialStep(double t) {
  const OdeintRhs rhs{system_, n_, nq_, &stats_.rhs_evals};
  rhs(x_, dx_, t);
  double d0 = 0.0, d1 = 0.0;
  for (int i = 0; i < ne_; ++i) {
    const double sc = o_.atol + o_.rtol * std::fabs(x_[i]);
    d0 = std::max(d0, std::fabs(x_[i]) / sc);
    d1 = std::max(d1, std::fabs(dx_[i]) / sc);
  }
  return (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
}

inline StepResult OdeintDopri5Backend::Reinitialise(double t, const double* y, const double* q, Restart how) {
  std::copy(y, y + n_, x_.begin());
  std::copy(q, q + nq_, x_.begin() + n_);
  t_ = t;
  pending_init_ = true;
  if (how == Restart::kFresh) {
    tracker_ = FailureTracker();
    stepper_.emplace(odeint::make_dense_output(o_.atol, o_.rtol, o_.max_step, Stepper()));
    try {
      dt_next_ = InitialStep(t);
    } catch (const EvaluationFailure& e) {
      return NonFinite(e.t);
    }
  }
  tracker_.Accepted(t);
  return {};
}

inline StepResult OdeintDopri5Backend::Step(double tb, double tol) {
  if (pending_init_) {
    double dt = std::min(dt_next_, tb - t_);
    if (o_.max_step > 0.0) dt = std::min(dt, o_.max_step);
    stepper_->initialize(x_, t_, dt);
    pending_init_ = false;
  }
  const OdeintRhs rhs{system_, n_, nq_, &stats_.rhs_evals};
  std::pair<double, double> span;
  while (true) {
    // Never step across tb: shorten a step that would reach or pass it.
    const double proposed = stepper_->current_time_step();
    if (t_ + proposed >= tb - tol) {
      dt_cut_ = proposed;
      stepper_->initialize(x_, t_, tb - t_);
    } else {
      dt_cut_ = 0.0;
    }
    const long evals_before = stats_.rhs_evals;
    try {
      span = stepper_->do_step(rhs);
    } catch (const EvaluationFailure& e) {
      if (!tracker_.Retry(e.t)) return NonFinite(e.t);
      // Close in on the failing time: the next trial step stays short of it.
      stepper_->initialize(x_, t_, 0.5 * (e.t - t_));
      continue;
    } catch (const odeint::step_adjustment_error& e) {
      return StepResult::Failure(IntegratorStatus::kErrorTestFailures,
                                 o_.name + ": step size adjustment failed after t = " + FormatTime(t_) +
                                     " (" + e.what() + ")",
                                 t_);
    }
    // One accepted trial plus the rejected ones, 6 new evaluations each (FSAL).
    const long trials = (stats_.rhs_evals - evals_before) / 6;
    if (trials > 1) {
      stats_.error_test_failures += trials - 1;
      dt_cut_ = 0.0;  // the proposal before shortening was too large anyway
    }
    break;
  }
  const double t_new = span.second;
  const Vec& xc = stepper_->current_state();
  if (!AllFinite(xc.data(), ne_)) return NonFinite(t_new);
  if (!(t_new - t_ > 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(t_)))) {
    return StepResult::Failure(IntegratorStatus::kErrorTestFailures,
                               o_.name + ": step size underflow at t = " + FormatTime(t_), t_);
  }
  ++stats_.steps;
  StepResult r;
  r.reached = t_new >= tb - tol;
  r.t = r.reached ? tb : t_new;
  h_ = t_new - t_;
  std::copy(xc.begin(), xc.end(), x_.begin());
  t_ = r.t;
  tracker_.Accepted(t_);
  // A last step shortened to land on tb says little about the step size the next segment can
  // take; start it from the proposal the shortening overrode.
  if (r.reached) dt_next_ = std::max(stepper_->current_time_step(), dt_cut_);
  return r;
}

inline bool OdeintDopri5Backend::DenseOutput(double t, double* y, double* q) {
  const double* src = x_.data();
  if (!(t >= t_ || Coincide(t, t_, h_))) {
    stepper_->calc_state(t, xo_);  // odeint's dense output over the last step
    src = xo_.data();
  }
  std::copy(src, src + n_, y);
  std::copy(src + n_, src + ne_, q);
  return true;
}

inline bool OdeintDopri5Backend::EventState(double t, double* y, double* q) {
  const double* src = x_.data();
  if (t < t_) {
    stepper_->calc_state(t, xo_);
    src = xo_.data();
  }
  std::copy(src, src + n_, y);
  std::copy(src + n_, src + ne_, q);
  return true;
}

inline void OdeintDopri5Backend::EndStepAt(double t, const double* y, const double* q) {
  // The step's interpolant stays the one over the whole step; its end is now the event.
  std::copy(y, y + n_, x_.begin());
  std::copy(q, q + nq_, x_.begin() + n_);
  t_ = t;
}

}  // namespace odeint_reference

inline void RegisterOdeintDopri5Reference(Registry<IntegratorEntry>& registry) {
  IntegratorCapabilities caps;
  caps.dense_output = "Dormand-Prince 4th-order continuous extension";
  registry.Add({"dopri5-odeint", "the former dopri5 backend (Boost.Odeint), for comparison", caps,
                [](const IntegratorOptions& o) {
                  return std::make_unique<odeint_reference::OdeintDopri5Backend>(o);
                }});
}

}  // namespace concord::ode::testing
