// Boost.Odeint Dormand-Prince 5(4) with dense output. Quadratures ride along as extra states (so
// they are part of odeint's error control); the stepper is re-initialised at every segment.
#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "solvers/ode/integrator_impl.h"

namespace concord::ode::detail {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
using Stepper = odeint::runge_kutta_dopri5<State>;
using DenseStepper = odeint::result_of::make_dense_output<Stepper>::type;

// Thrown through odeint when the system cannot be evaluated; caught in Integrate.
struct EvaluationFailure {
  double t;
};

struct OdeintRhs {
  OdeSystem* system;
  int n;
  int nq;
  long* rhs_evals;
  void operator()(const State& x, State& dx, double t) const {
    ++*rhs_evals;
    const bool ok = system->Rhs(t, x.data(), dx.data()) && AllFinite(dx.data(), n) &&
                    (nq == 0 || (system->QuadratureRhs(t, x.data(), dx.data() + n) &&
                                 AllFinite(dx.data() + n, nq)));
    if (!ok) throw EvaluationFailure{t};
  }
};

class Dopri5Integrator final : public Integrator {
 public:
  explicit Dopri5Integrator(IntegratorOptions options) : options_(std::move(options)) {}
  std::string Name() const override { return options_.name; }
  IntegrationResult Integrate(OdeSystem& system, double t0, double t1,
                              const std::vector<double>& y0, const OutputFn& output) override;

 private:
  IntegratorOptions options_;
};

IntegrationResult Dopri5Integrator::Integrate(OdeSystem& system, double t0, double t1,
                                              const std::vector<double>& y0,
                                              const OutputFn& output) {
  const Stopwatch clock;
  CheckProblem(system, t0, t1, y0);
  const int n = system.StateSize();
  const int nq = system.QuadratureSize();
  const int ne = n + nq;

  IntegrationResult result;
  result.options = options_;
  result.t_reached = t0;
  IntegratorStats& stats = result.stats;
  auto finish = [&](IntegratorStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    stats.wall_time_s = clock.Seconds();
    return result;
  };

  State x(ne, 0.0), xo(ne, 0.0), dx(ne, 0.0);
  std::copy(y0.begin(), y0.end(), x.begin());
  std::vector<double> q_dummy(1, 0.0);
  auto qptr = [&](State& v) { return nq > 0 ? v.data() + n : q_dummy.data(); };
  const OdeintRhs rhs{&system, n, nq, &stats.rhs_evals};

  const std::vector<double> ends = SegmentEnds(system, t0, t1);
  const double seg_tol = TimeTolerance(t0, t1);
  OutputGrid grid(options_, t0, t1);
  RootTracker roots(system);
  auto done = [&](double t_end) {
    result.t_reached = t_end;
    result.y_end.assign(x.begin(), x.begin() + n);
    result.q_end.assign(x.begin() + n, x.end());
    return finish(IntegratorStatus::kOk, "");
  };

  system.BeginSegment(t0, ends.size() > 1 ? ends[1] : t1);
  while (!grid.Done() && grid.Next() <= t0 + seg_tol) {
    output(grid.Next(), x.data(), qptr(x));
    grid.Advance();
  }
  if (ends.size() == 1) return done(t0);
  State xe(roots.count() > 0 ? ne : 0, 0.0);  // the state at an event

  DenseStepper stepper =
      odeint::make_dense_output(options_.atol, options_.rtol, options_.max_step, Stepper());
  FailureTracker tracker;
  double dt_next = 0.0;  // step size carried from one segment to the next

  auto non_finite = [&](double t_fail) {
    return finish(IntegratorStatus::kNonFinite,
                  NonFiniteMessage(options_.name, t_fail, result.t_reached));
  };

  for (std::size_t s = 0; s + 1 < ends.size(); ++s) {
    const double ta = ends[s];
    const double tb = ends[s + 1];
    if (s > 0) {
      system.BeginSegment(ta, tb);
      ++stats.restarts;
    }
    tracker.Accepted(ta);
    if (!roots.Reset(ta, x.data())) {
      return finish(IntegratorStatus::kNonFinite,
                    NonFiniteMessage(options_.name, ta, result.t_reached));
    }
    try {
      if (s == 0) {
        // Initial step from the scaled sizes of y and f (Hairer, Norsett & Wanner, II.4), in
        // odeint's max norm.
        rhs(x, dx, ta);
        double d0 = 0.0, d1 = 0.0;
        for (int i = 0; i < ne; ++i) {
          const double sc = options_.atol + options_.rtol * std::fabs(x[i]);
          d0 = std::max(d0, std::fabs(x[i]) / sc);
          d1 = std::max(d1, std::fabs(dx[i]) / sc);
        }
        dt_next = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
      }
    } catch (const EvaluationFailure& e) {
      return non_finite(e.t);
    }
    double dt = std::min(dt_next, tb - ta);
    if (options_.max_step > 0.0) dt = std::min(dt, options_.max_step);
    stepper.initialize(x, ta, dt);
    double t = ta;
    double dt_cut = 0.0;  // the step size proposed before the last shortening to tb
    while (true) {
      if (stats.steps >= options_.max_steps) {
        return finish(IntegratorStatus::kTooMuchWork,
                      TooMuchWorkMessage(options_.name, options_.max_steps, t1, t));
      }
      // Never step across tb: shorten a step that would reach or pass it.
      const double proposed = stepper.current_time_step();
      if (t + proposed >= tb - seg_tol) {
        dt_cut = proposed;
        stepper.initialize(x, t, tb - t);
      } else {
        dt_cut = 0.0;
      }
      const long evals_before = stats.rhs_evals;
      std::pair<double, double> span;
      try {
        span = stepper.do_step(rhs);
      } catch (const EvaluationFailure& e) {
        if (tracker.Retry(e.t)) {
          // Close in on the failing time: the next trial step stays short of it.
          stepper.initialize(x, t, 0.5 * (e.t - t));
          continue;
        }
        return non_finite(e.t);
      } catch (const odeint::step_adjustment_error& e) {
        return finish(IntegratorStatus::kErrorTestFailures,
                      options_.name + ": step size adjustment failed after t = " + FormatTime(t) +
                          " (" + e.what() + ")");
      }
      // One accepted trial plus the rejected ones, 6 new evaluations each (FSAL).
      const long trials = (stats.rhs_evals - evals_before) / 6;
      if (trials > 1) {
        stats.error_test_failures += trials - 1;
        dt_cut = 0.0;  // the proposal before shortening was too large anyway
      }
      const double t_new = span.second;
      const State& xc = stepper.current_state();
      if (!AllFinite(xc.data(), ne)) return non_finite(t_new);
      if (!(t_new - t > 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(t)))) {
        return finish(IntegratorStatus::kErrorTestFailures,
                      options_.name + ": step size underflow at t = " + FormatTime(t));
      }
      ++stats.steps;
      bool reached = t_new >= tb - seg_tol;
      double t_end = reached ? tb : t_new;
      const double h = t_new - t;
      std::copy(xc.begin(), xc.end(), x.begin());
      const RootTracker::Check crossed = roots.Step(t_end, x.data());
      if (crossed == RootTracker::Check::kNonFinite) return non_finite(t_end);
      if (crossed == RootTracker::Check::kCrossed) {
        // Refine on odeint's dense output over this step, then stop there.
        const double t_step_end = t_end;
        auto state_at = [&](double s_, double* out) {
          if (s_ >= t_step_end) {
            std::copy(x.begin(), x.end(), out);
          } else {
            stepper.calc_state(s_, xo);
            std::copy(xo.begin(), xo.end(), out);
          }
        };
        StateEvent ev;
        if (!roots.Locate(t, t_step_end, state_at, xe.data(), ev.t, ev.roots) ||
            !AllFinite(xe.data(), ne)) {
          return non_finite(t_step_end);
        }
        system.OnStep(ev.t, xe.data());
        const double bound = ev.t + OutputGrid::BoundaryTolerance(options_.output_dt, ev.t);
        while (!grid.Done() && grid.Next() <= bound) {
          const double to = grid.Next();
          if (to >= ev.t || Coincide(to, ev.t, h)) {
            output(to, xe.data(), qptr(xe));
          } else {
            stepper.calc_state(to, xo);
            output(to, xo.data(), qptr(xo));
          }
          grid.Advance();
        }
        x = xe;
        result.event = std::move(ev);
        return done(result.event->t);
      }
      tracker.Accepted(t_end);
      result.t_reached = t_end;
      system.OnStep(t_end, x.data());
      while (!grid.Done()) {
        const double to = grid.Next();
        if (!(to <= t_end || (reached && to <= tb + seg_tol))) break;
        if (to >= t_end || Coincide(to, t_end, h)) {
          output(to, x.data(), qptr(x));
        } else {
          stepper.calc_state(to, xo);  // odeint's dense output over the last step
          output(to, xo.data(), qptr(xo));
        }
        grid.Advance();
      }
      t = t_end;
      if (reached) break;
    }
    // A last step shortened to land on tb says little about the step size the next segment can
    // take; start it from the proposal the shortening overrode.
    dt_next = std::max(stepper.current_time_step(), dt_cut);
    if (s + 2 < ends.size()) system.AtBreakpoint(tb, x.data());
  }
  return done(t1);
}

}  // namespace

std::unique_ptr<Integrator> MakeDopri5Integrator(const IntegratorOptions& options) {
  return std::make_unique<Dopri5Integrator>(options);
}

}  // namespace concord::ode::detail
