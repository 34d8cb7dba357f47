// The dopri5 backend (solvers/ode/backends/dopri5.cpp, concord's own Dormand-Prince stepper)
// against the Boost.Odeint backend it replaced (odeint_dopri5_reference.h): the same samples,
// quadratures, statistics, events and failures, to the bit, through breakpoints, stop times,
// restarts after events, rejected steps, a step limit and failing evaluations. Accuracy against
// the matrix exponential and convergence with the tolerance are in test_integrators.cpp.
#define BOOST_TEST_MODULE solvers_dopri5
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "solvers/ode/backend.h"
#include "solvers/ode/backends/dopri5_stepper.h"
#include "solvers/ode/driver.h"
#include "tests/solvers/odeint_dopri5_reference.h"

using namespace concord::ode;

namespace {

constexpr const char* kReference = "dopri5-odeint";

void RegisterReferenceOnce() {
  static const bool done = [] {
    testing::RegisterOdeintDopri5Reference(Integrators());
    return true;
  }();
  (void)done;
}

// Everything a run gives, with the backend's name taken out of the message.
struct Record {
  std::vector<double> samples;  // t, y, q per grid point
  IntegratorStatus status = IntegratorStatus::kOk;
  std::string message;
  double t_reached = 0.0;
  std::vector<double> y_end, q_end;
  long steps = 0, rhs_evals = 0, error_test_failures = 0, restarts = 0;
  std::vector<double> events;  // times the handler saw
};

struct RecordSink final : OutputSink {
  Record* r;
  int n, nq;
  void Sample(double t, const double* y, const double* q) override {
    r->samples.push_back(t);
    r->samples.insert(r->samples.end(), y, y + n);
    r->samples.insert(r->samples.end(), q, q + nq);
  }
};

// An event handler that records the event and applies `jump` to the state, then continues.
struct JumpHandler final : EventHandler {
  Record* r;
  std::function<void(const Event&, std::vector<double>&)> jump;
  EventAction OnEvent(const Event& event, EventContext& context) override {
    r->events.push_back(event.t);
    if (jump) jump(event, context.y);
    return EventAction::kContinue;
  }
};

struct Setup {
  std::vector<double> time_events;
  std::function<void(const Event&, std::vector<double>&)> jump;  // set: continue after events
};

Record Run(const std::string& name, OdeSystem& sys, IntegratorOptions o, double t1,
           const std::vector<double>& y0, const Setup& setup = {}) {
  RegisterReferenceOnce();
  o.name = name;
  Record r;
  Driver driver(o);
  TimeList times(setup.time_events);
  if (!setup.time_events.empty()) driver.AddTimeEvents(times);
  JumpHandler handler;
  handler.r = &r;
  handler.jump = setup.jump;
  if (setup.jump) driver.SetEventHandler(&handler);
  RecordSink sink;
  sink.r = &r;
  sink.n = sys.StateSize();
  sink.nq = sys.QuadratureSize();
  const IntegrationResult res = driver.Run(sys, 0.0, t1, y0, sink);
  r.status = res.status;
  r.message = res.message;
  if (const auto at = r.message.find(name + ":"); at != std::string::npos)
    r.message.replace(at, name.size(), "NAME");
  r.t_reached = res.t_reached;
  r.y_end = res.y_end;
  r.q_end = res.q_end;
  r.steps = res.stats.steps;
  r.rhs_evals = res.stats.rhs_evals;
  r.error_test_failures = res.stats.error_test_failures;
  r.restarts = res.stats.restarts;
  return r;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  // memcmp's pointers must not be null, even for 0 bytes (an empty vector's data() may be).
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Runs the system on both backends (a fresh system each) and requires identical records.
template <class System>
Record CheckIdentical(IntegratorOptions o, double t1, const std::vector<double>& y0,
                      const Setup& setup = {}) {
  System a, b;
  const Record mine = Run("dopri5", a, o, t1, y0, setup);
  const Record ref = Run(kReference, b, o, t1, y0, setup);
  BOOST_TEST_MESSAGE("steps " << mine.steps << ", f " << mine.rhs_evals << ", rejected "
                              << mine.error_test_failures << ", restarts " << mine.restarts
                              << ", samples " << mine.samples.size() << ", status "
                              << ToString(mine.status) << " " << mine.message);
  BOOST_TEST(SameBits(mine.samples, ref.samples));
  BOOST_TEST(mine.samples.size() == ref.samples.size());
  BOOST_TEST(SameBits(mine.y_end, ref.y_end));
  BOOST_TEST(SameBits(mine.q_end, ref.q_end));
  BOOST_TEST(ToString(mine.status) == ToString(ref.status));
  BOOST_TEST(mine.message == ref.message);
  BOOST_TEST(std::memcmp(&mine.t_reached, &ref.t_reached, sizeof(double)) == 0);
  BOOST_TEST(mine.steps == ref.steps);
  BOOST_TEST(mine.rhs_evals == ref.rhs_evals);
  BOOST_TEST(mine.error_test_failures == ref.error_test_failures);
  BOOST_TEST(mine.restarts == ref.restarts);
  BOOST_TEST(SameBits(mine.events, ref.events));
  BOOST_TEST(mine.steps > 0);
  return mine;
}

// Two coupled damped oscillators with a forcing that switches at breakpoints 0.7 and 2.1, and
// the integral of the first coordinate's square.
struct Forced final : OdeSystem {
  double force = 0.0;
  int StateSize() const override { return 4; }
  int QuadratureSize() const override { return 1; }
  std::vector<double> Breakpoints(double t0, double t1) const override {
    std::vector<double> b;
    for (double t : {0.7, 2.1})
      if (t > t0 && t < t1) b.push_back(t);
    return b;
  }
  void BeginSegment(double ta, double) override { force = ta < 0.7 ? 0.0 : (ta < 2.1 ? 3.0 : -1.0); }
  bool Rhs(double t, const double* y, double* f) override {
    f[0] = y[1];
    f[1] = -4.0 * y[0] - 0.3 * y[1] + 0.5 * (y[2] - y[0]) + force;
    f[2] = y[3];
    f[3] = -9.0 * y[2] - 0.1 * y[3] + 0.5 * (y[0] - y[2]) + std::sin(3.0 * t);
    return true;
  }
  bool QuadratureRhs(double, const double* y, double* q) override {
    q[0] = y[0] * y[0];
    return true;
  }
};

// Van der Pol, mu = 20: stiff enough for an explicit method to reject many trial steps.
struct VanDerPol final : OdeSystem {
  int StateSize() const override { return 2; }
  bool Rhs(double, const double* y, double* f) override {
    f[0] = y[1];
    f[1] = 20.0 * (1.0 - y[0] * y[0]) * y[1] - y[0];
    return true;
  }
};

// A ball bouncing on the floor: the root y = 0 falling, handled by reversing the velocity.
struct Ball final : OdeSystem {
  int StateSize() const override { return 2; }
  int QuadratureSize() const override { return 1; }
  bool Rhs(double, const double* y, double* f) override {
    f[0] = y[1];
    f[1] = -9.81 - 0.05 * y[1];
    return true;
  }
  bool QuadratureRhs(double, const double* y, double* q) override {
    q[0] = y[0];
    return true;
  }
  int RootCount() const override { return 1; }
  int RootDirection(int) const override { return -1; }
  bool Roots(double, const double* y, double* g) override {
    g[0] = y[0];
    return true;
  }
};

// y' = -y + cos t, not evaluable beyond t = 1.234 (the backends close in on it and fail there).
struct Cliff final : OdeSystem {
  int StateSize() const override { return 1; }
  bool Rhs(double t, const double* y, double* f) override {
    if (t > 1.234) return false;
    f[0] = -y[0] + std::cos(t);
    return true;
  }
};

IntegratorOptions Options(double rtol, double output_dt) {
  IntegratorOptions o;
  o.rtol = rtol;
  o.atol = 1e-2 * rtol;
  o.output_dt = output_dt;
  return o;
}

}  // namespace

BOOST_AUTO_TEST_CASE(breakpoints_quadratures_and_dense_output) {
  for (double rtol : {1e-4, 1e-8, 1e-11}) {
    const Record r = CheckIdentical<Forced>(Options(rtol, 0.0937), 5.0, {1.0, 0.0, -0.5, 0.2});
    BOOST_TEST(r.restarts == 2);
  }
}

BOOST_AUTO_TEST_CASE(rejected_steps) {
  const Record r = CheckIdentical<VanDerPol>(Options(1e-6, 0.05), 30.0, {2.0, 0.0});
  BOOST_TEST(r.error_test_failures > 10);
}

BOOST_AUTO_TEST_CASE(step_limit) {
  IntegratorOptions o = Options(1e-6, 0.1);
  o.max_step = 0.013;
  CheckIdentical<VanDerPol>(o, 5.0, {2.0, 0.0});
  o.max_step = 0.7;  // above the first proposals: the limit cuts increased steps
  CheckIdentical<Forced>(o, 5.0, {1.0, 0.0, -0.5, 0.2});
}

BOOST_AUTO_TEST_CASE(state_events_and_restarts) {
  Setup bounce;
  bounce.jump = [](const Event& e, std::vector<double>& y) {
    if (e.kind == Event::Kind::kState) y[1] = -0.8 * y[1];
  };
  const Record r = CheckIdentical<Ball>(Options(1e-8, 0.05), 4.0, {2.0, 0.0}, bounce);
  BOOST_TEST(r.events.size() > 3u);
  BOOST_TEST(r.message.empty());
  // Zeno: the bounces pile up before t = 5.8 until the steps underflow, on both the same way.
  const Record zeno = CheckIdentical<Ball>(Options(1e-8, 0.05), 6.0, {2.0, 0.0}, bounce);
  BOOST_TEST(ToString(zeno.status) == ToString(IntegratorStatus::kErrorTestFailures));
  // Stopping at the first event without a handler: the step is cut at the event.
  CheckIdentical<Ball>(Options(1e-6, 0.0937), 6.0, {2.0, 0.0});
}

BOOST_AUTO_TEST_CASE(time_events_with_jumps) {
  Setup kicks;
  kicks.time_events = {0.5, 1.25, 1.2500001, 3.0};
  kicks.jump = [](const Event&, std::vector<double>& y) { y[0] += 1.0; };
  const Record r = CheckIdentical<Forced>(Options(1e-7, 0.1), 4.0, {1.0, 0.0, -0.5, 0.2}, kicks);
  BOOST_TEST(r.events.size() == 5u);  // and the end
}

BOOST_AUTO_TEST_CASE(failing_evaluations) {
  const Record r = CheckIdentical<Cliff>(Options(1e-8, 0.1), 3.0, {1.0});
  BOOST_TEST(ToString(r.status) == ToString(IntegratorStatus::kNonFinite));
  BOOST_TEST(r.t_reached > 1.2);
  BOOST_TEST(r.t_reached <= 1.234);
}

BOOST_AUTO_TEST_CASE(step_budget) {
  IntegratorOptions o = Options(1e-8, 0.1);
  o.max_steps = 40;
  const Record r = CheckIdentical<VanDerPol>(o, 30.0, {2.0, 0.0});
  BOOST_TEST(ToString(r.status) == ToString(IntegratorStatus::kTooMuchWork));
}

// The stepper on its own: fifth order on y' = -y (the error of one step of size h is O(h^6)),
// and its interpolant reproduces the step's end and start.
BOOST_AUTO_TEST_CASE(stepper_order_and_interpolant_ends) {
  struct Decay final : Dopri5Stepper::Rhs {
    bool operator()(double, const double* x, double* dx) override {
      dx[0] = -x[0];
      return true;
    }
  } f;
  double previous = 0.0;
  for (double h : {0.2, 0.1, 0.05}) {
    Dopri5Stepper s(1.0, 1.0, 0.0);  // loose: every trial is accepted
    s.Resize(1, 1);
    const double x0 = 1.0;
    s.Initialize(&x0, 0.0, h);
    const auto out = s.DoStep(f);
    BOOST_TEST_REQUIRE(static_cast<int>(out.kind) == static_cast<int>(Dopri5Stepper::Outcome::Kind::kAccepted));
    BOOST_TEST(out.t_new == h);
    const double err = std::fabs(s.CurrentState()[0] - std::exp(-h));
    if (previous > 0.0) BOOST_TEST(previous / err > 40.0);  // 2^6 = 64 asymptotically
    previous = err;
    double y = 0.0;
    s.CalcState(h, &y, 1, nullptr);
    BOOST_TEST(y == s.CurrentState()[0], boost::test_tools::tolerance(1e-15));
    s.CalcState(0.0, &y, 1, nullptr);
    BOOST_TEST(y == 1.0);
    s.CalcState(0.5 * h, &y, 1, nullptr);
    BOOST_TEST(std::fabs(y - std::exp(-0.5 * h)) < 1e-6);
  }
}
