// Fixed-step forward Euler and classical RK4. Quadratures ride along as extra states; outputs
// between step ends come from cubic Hermite interpolation with f at both ends.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "solvers/ode/integrator_impl.h"

namespace concord::ode::detail {
namespace {

class FixedStepIntegrator final : public Integrator {
 public:
  explicit FixedStepIntegrator(IntegratorOptions options)
      : options_(std::move(options)), rk4_(options_.name == "rk4") {}
  std::string Name() const override { return options_.name; }
  IntegrationResult Integrate(OdeSystem& system, double t0, double t1,
                              const std::vector<double>& y0, const OutputFn& output) override;

 private:
  IntegratorOptions options_;
  bool rk4_;
};

// f and g of the augmented state [y; q] into dx; false when either fails or is not finite.
struct AugmentedRhs {
  OdeSystem* system;
  int n;
  int nq;
  long* rhs_evals;
  bool operator()(double t, const double* x, double* dx) const {
    ++*rhs_evals;
    if (!system->Rhs(t, x, dx) || !AllFinite(dx, n)) return false;
    return nq == 0 || (system->QuadratureRhs(t, x, dx + n) && AllFinite(dx + n, nq));
  }
};

IntegrationResult FixedStepIntegrator::Integrate(OdeSystem& system, double t0, double t1,
                                                 const std::vector<double>& y0,
                                                 const OutputFn& output) {
  const Stopwatch clock;
  CheckProblem(system, t0, t1, y0);
  const int n = system.StateSize();
  const int nq = system.QuadratureSize();
  const int ne = n + nq;
  const double h = options_.step;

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

  // x: state at the current step start, f: its slope; xn, fn: the same at the step end.
  std::vector<double> x(ne + 1, 0.0), f(ne + 1, 0.0), xn(ne + 1, 0.0), fn(ne + 1, 0.0);
  std::vector<double> k2(ne), k3(ne), k4(ne), tmp(ne), xo(ne + 1, 0.0);
  std::copy(y0.begin(), y0.end(), x.begin());
  const AugmentedRhs rhs{&system, n, nq, &stats.rhs_evals};

  const std::vector<double> ends = SegmentEnds(system, t0, t1);
  const double seg_tol = TimeTolerance(t0, t1);
  OutputGrid grid(options_, t0, t1);
  RootTracker roots(system);
  auto done = [&](double t_end, const std::vector<double>& xv) {
    result.t_reached = t_end;
    result.y_end.assign(xv.begin(), xv.begin() + n);
    result.q_end.assign(xv.begin() + n, xv.begin() + ne);
    return finish(IntegratorStatus::kOk, "");
  };

  system.BeginSegment(t0, ends.size() > 1 ? ends[1] : t1);
  while (!grid.Done() && grid.Next() <= t0 + seg_tol) {
    output(grid.Next(), x.data(), x.data() + n);
    grid.Advance();
  }
  if (ends.size() == 1) return done(t0, x);
  std::vector<double> xe(roots.count() > 0 ? ne + 1 : 0, 0.0);  // the state at an event
  // One step of the method from (t_a, x) with slope f, of length H, into out.
  auto step = [&](double t_a, double H, double* out) {
    if (rk4_) {
      const double hh = 0.5 * H;
      for (int i = 0; i < ne; ++i) tmp[i] = x[i] + hh * f[i];
      if (!rhs(t_a + hh, tmp.data(), k2.data())) return false;
      for (int i = 0; i < ne; ++i) tmp[i] = x[i] + hh * k2[i];
      if (!rhs(t_a + hh, tmp.data(), k3.data())) return false;
      for (int i = 0; i < ne; ++i) tmp[i] = x[i] + H * k3[i];
      if (!rhs(t_a + H, tmp.data(), k4.data())) return false;
      for (int i = 0; i < ne; ++i) out[i] = x[i] + (H / 6.0) * (f[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    } else {
      for (int i = 0; i < ne; ++i) out[i] = x[i] + H * f[i];
    }
    return true;
  };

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
    if (!rhs(ta, x.data(), f.data())) return non_finite(ta);
    if (!roots.Reset(ta, x.data())) return non_finite(ta);
    // Uniform steps from ta; the last one lands exactly on tb.
    const long steps = std::max(1L, static_cast<long>(std::ceil((tb - ta) / h - 1e-9)));
    for (long k = 1; k <= steps; ++k) {
      const double t_a = ta + static_cast<double>(k - 1) * h;
      double t_b = k == steps ? tb : ta + static_cast<double>(k) * h;
      double H = t_b - t_a;
      if (stats.steps >= options_.max_steps) {
        return finish(IntegratorStatus::kTooMuchWork,
                      TooMuchWorkMessage(options_.name, options_.max_steps, t1, t_a));
      }
      if (rk4_) {
        const double hh = 0.5 * H;
        for (int i = 0; i < ne; ++i) tmp[i] = x[i] + hh * f[i];
        if (!rhs(t_a + hh, tmp.data(), k2.data())) return non_finite(t_a + hh);
        for (int i = 0; i < ne; ++i) tmp[i] = x[i] + hh * k2[i];
        if (!rhs(t_a + hh, tmp.data(), k3.data())) return non_finite(t_a + hh);
        for (int i = 0; i < ne; ++i) tmp[i] = x[i] + H * k3[i];
        if (!rhs(t_b, tmp.data(), k4.data())) return non_finite(t_b);
        for (int i = 0; i < ne; ++i) {
          xn[i] = x[i] + (H / 6.0) * (f[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
      } else {
        for (int i = 0; i < ne; ++i) xn[i] = x[i] + H * f[i];
      }
      if (!AllFinite(xn.data(), ne)) return non_finite(t_b);
      ++stats.steps;
      const RootTracker::Check crossed = roots.Step(t_b, xn.data());
      if (crossed == RootTracker::Check::kNonFinite) return non_finite(t_b);
      bool at_event = false;
      if (crossed == RootTracker::Check::kCrossed) {
        // Refine on the method itself: the state at s is one step of length s - t_a from t_a,
        // so the event has the method's local accuracy (O(H^5) for rk4, O(H^2) for euler).
        bool step_ok = true;
        auto state_at = [&](double s_, double* out) {
          if (s_ >= t_b) {
            std::copy(xn.begin(), xn.begin() + ne, out);
          } else if (!step(t_a, s_ - t_a, out)) {
            step_ok = false;
            std::copy(xn.begin(), xn.begin() + ne, out);
          }
        };
        StateEvent ev;
        if (!roots.Locate(t_a, t_b, state_at, xe.data(), ev.t, ev.roots) || !step_ok ||
            !AllFinite(xe.data(), ne)) {
          return non_finite(t_b);
        }
        std::copy(xe.begin(), xe.begin() + ne, xn.begin());
        t_b = ev.t;
        H = t_b - t_a;
        result.event = std::move(ev);
        at_event = true;
      }
      result.t_reached = t_b;
      system.OnStep(t_b, xn.data());

      // The slope at the step end starts the next step; at the segment end it is only needed
      // when an output lies inside this step.
      const bool last = k == steps || at_event;
      const bool interior_output = !grid.Done() && grid.Next() < t_b && !Coincide(grid.Next(), t_b, H);
      bool have_fn = false;
      bool fn_failed = false;
      if (!last || interior_output) {
        have_fn = rhs(t_b, xn.data(), fn.data());
        fn_failed = !have_fn;
      }
      const double bound =
          at_event ? t_b + OutputGrid::BoundaryTolerance(options_.output_dt, t_b) : tb + seg_tol;
      while (!grid.Done()) {
        const double t = grid.Next();
        if (!(t <= t_b || (last && t <= bound))) break;
        if (t >= t_b || Coincide(t, t_b, H)) {
          output(t, xn.data(), xn.data() + n);
        } else {
          const double th = (t - t_a) / H;
          const double th2 = th * th;
          const double th3 = th2 * th;
          if (have_fn) {
            const double h00 = 2 * th3 - 3 * th2 + 1, h10 = th3 - 2 * th2 + th;
            const double h01 = -2 * th3 + 3 * th2, h11 = th3 - th2;
            for (int i = 0; i < ne; ++i) {
              xo[i] = h00 * x[i] + h10 * H * f[i] + h01 * xn[i] + h11 * H * fn[i];
            }
          } else {
            // No slope at the end (not evaluable): quadratic through x, f and xn.
            for (int i = 0; i < ne; ++i) {
              xo[i] = x[i] + H * f[i] * th + (xn[i] - x[i] - H * f[i]) * th2;
            }
          }
          output(t, xo.data(), xo.data() + n);
        }
        grid.Advance();
      }
      if (fn_failed) return non_finite(t_b);
      std::swap(x, xn);
      if (have_fn) std::swap(f, fn);
      if (at_event) return done(t_b, x);
    }
    if (s + 2 < ends.size()) system.AtBreakpoint(tb, x.data());
  }
  return done(t1, x);
}

}  // namespace

std::unique_ptr<Integrator> MakeFixedStepIntegrator(const IntegratorOptions& options) {
  return std::make_unique<FixedStepIntegrator>(options);
}

}  // namespace concord::ode::detail
