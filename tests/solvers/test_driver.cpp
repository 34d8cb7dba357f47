#define BOOST_TEST_MODULE solvers_driver
#include <boost/test/unit_test.hpp>
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "solvers/common/errors.h"
#include "solvers/ode/backend.h"
#include "solvers/ode/driver.h"

namespace bdata = boost::unit_test::data;
using namespace concord::ode;

namespace {

const std::vector<std::string> kBackends = {"cvode-bdf", "cvode-adams", "dopri5", "rk4", "euler"};

IntegratorOptions Options(const std::string& name) {
  IntegratorOptions o;
  o.name = name;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.step = 1e-3;
  o.output_dt = 0.1;
  return o;
}

// Fixed steps are the coarse ones: euler's global error is O(h).
double Tolerance(const std::string& name) { return name == "euler" ? 5e-3 : 1e-7; }

// y' = A y with A = [[-0.5, 2], [-2, -0.5]]: a damped rotation, y(t) = exp(A t) y0.
struct Rotation final : OdeSystem {
  Eigen::Matrix2d a{{-0.5, 2.0}, {-2.0, -0.5}};
  int StateSize() const override { return 2; }
  bool Rhs(double, const double* y, double* f) override {
    f[0] = a(0, 0) * y[0] + a(0, 1) * y[1];
    f[1] = a(1, 0) * y[0] + a(1, 1) * y[1];
    return true;
  }
  Eigen::Vector2d Exact(double t) const { return (a * t).exp() * Eigen::Vector2d(1.0, 0.0); }
};

// y' = rate (a clock), q' = y; with a root y - 1 rising (off unless roots is set).
struct Clock final : OdeSystem {
  double rate = 1.0;
  bool roots = false;
  long steps = 0;
  std::atomic<bool>* cancel_after = nullptr;  // raised at step cancel_at
  long cancel_at = 0;
  int StateSize() const override { return 1; }
  int QuadratureSize() const override { return 1; }
  bool Rhs(double, const double*, double* f) override {
    f[0] = rate;
    return true;
  }
  bool QuadratureRhs(double, const double* y, double* q) override {
    q[0] = y[0];
    return true;
  }
  int RootCount() const override { return roots ? 1 : 0; }
  int RootDirection(int) const override { return 1; }
  bool Roots(double, const double* y, double* g) override {
    g[0] = y[0] - 1.0;
    return true;
  }
  void OnStep(double, const double*) override {
    if (++steps == cancel_at && cancel_after) cancel_after->store(true);
  }
};

struct CountingSink final : OutputSink {
  std::vector<double> t, y, q;
  void Sample(double ts, const double* ys, const double* qs) override {
    t.push_back(ts);
    y.push_back(ys[0]);
    q.push_back(qs[0]);
  }
};

// Records the events it sees; at a state event it resets y to 0 and goes on (a sawtooth).
struct Sawtooth final : EventHandler {
  std::vector<Event> seen;
  EventAction OnEvent(const Event& e, EventContext& c) override {
    seen.push_back(e);
    if (e.kind == Event::Kind::kState) c.y[0] = 0.0;
    return EventAction::kContinue;
  }
};

// At a time event, goes on with another system.
struct Switch final : EventHandler {
  Clock* next = nullptr;
  EventAction OnEvent(const Event& e, EventContext& c) override {
    if (e.kind == Event::Kind::kTime) c.next_system = next;
    return EventAction::kContinue;
  }
};

}  // namespace

BOOST_DATA_TEST_CASE(every_registered_backend_gives_the_matrix_exponential,
                     bdata::make(IntegratorNames()), name) {
  // Reachable by its name alone, and right on a linear system.
  Rotation sys;
  IntegratorOptions o = Options(name);
  o.step = 1e-4;
  Driver driver(o);
  BOOST_TEST(driver.entry().name == name);
  BOOST_TEST(!driver.entry().summary.empty());
  CountingSink sink;
  const IntegrationResult r = driver.Run(sys, 0.0, 2.0, {1.0, 0.0}, sink);
  BOOST_TEST_REQUIRE(r.ok(), r.message);
  BOOST_TEST(r.options.name == name);
  const Eigen::Vector2d exact = sys.Exact(2.0);
  const double err = std::max(std::fabs(r.y_end[0] - exact(0)), std::fabs(r.y_end[1] - exact(1)));
  BOOST_TEST_MESSAGE(name << ": error at t = 2 " << err);
  BOOST_TEST(err < (name == "euler" ? 1e-3 : 1e-7));
  BOOST_TEST(sink.t.size() == 21u);
}

BOOST_AUTO_TEST_CASE(unknown_name_is_refused_with_the_names) {
  IntegratorOptions o;
  o.name = "dopri";
  try {
    Driver driver(o);
    BOOST_ERROR("an unknown integrator name was accepted");
  } catch (const concord::InputError& e) {
    const std::string what = e.what();
    BOOST_TEST(what.find("'dopri'") != std::string::npos, what);
    BOOST_TEST(what.find("did you mean 'dopri5'") != std::string::npos, what);
    for (const auto& n : IntegratorNames()) BOOST_TEST(what.find(n) != std::string::npos, what);
  }
  BOOST_CHECK_THROW(MakeIntegrator(o), concord::InputError);
  BOOST_TEST(Integrators().Find("dopri") == nullptr);
}

BOOST_AUTO_TEST_CASE(option_checks_follow_the_capabilities) {
  const IntegratorEntry& bdf = Integrators().Get("cvode-bdf");
  const std::vector<std::string> solvers = {"dense", "klu", "spgmr"};
  BOOST_TEST(bdf.capabilities.linear_solvers == solvers, boost::test_tools::per_element());
  BOOST_TEST(bdf.capabilities.implicit);
  BOOST_TEST(bdf.capabilities.native_state_events);
  BOOST_TEST(Integrators().Get("rk4").capabilities.fixed_step);
  BOOST_TEST(!Integrators().Get("dopri5").capabilities.fixed_step);
  // linear_solver belongs to the backends that list linear solvers; the others ignore it.
  IntegratorOptions o;
  o.linear_solver = "lapack";
  for (const auto& name : IntegratorNames()) {
    o.name = name;
    if (Integrators().Get(name).capabilities.linear_solvers.empty()) {
      BOOST_CHECK_NO_THROW(MakeIntegrator(o));
    } else {
      BOOST_CHECK_THROW(MakeIntegrator(o), concord::InputError);
    }
  }
}

BOOST_DATA_TEST_CASE(a_time_event_stops_the_run_exactly_there, bdata::make(kBackends), name) {
  // No handler: the run stops, kOk, at the first time event, exactly on it.
  Rotation sys;
  Driver driver(Options(name));
  const TimeList times({0.73, 1.5});
  driver.AddTimeEvents(times);
  CountingSink sink;
  const IntegrationResult r = driver.Run(sys, 0.0, 2.0, {1.0, 0.0}, sink);
  BOOST_TEST_REQUIRE(r.ok(), r.message);
  BOOST_TEST_REQUIRE(r.time_event.has_value());
  BOOST_TEST(r.time_event->t == 0.73);
  BOOST_TEST(r.time_event->sources == std::vector<int>{0}, boost::test_tools::per_element());
  BOOST_TEST(r.t_reached == 0.73);
  BOOST_TEST(!r.stopped_at_event());
  const Eigen::Vector2d exact = sys.Exact(0.73);
  BOOST_TEST(std::fabs(r.y_end[0] - exact(0)) < Tolerance(name));
  // The grid points up to the event only, and not the off-grid event time itself.
  BOOST_TEST_REQUIRE(sink.t.size() == 8u);
  BOOST_TEST(sink.t.back() == 7 * 0.1);  // the grid point origin + k * dt
}

BOOST_DATA_TEST_CASE(time_events_from_several_sources_are_one_queue, bdata::make(kBackends), name) {
  // Two sources and a handler that goes on: it is called at each time, in order, exactly there,
  // with the sources due; the grid is untouched by the stops.
  Clock sys;
  Driver driver(Options(name));
  const TimeList planned({0.35, 1.2});
  const PeriodicTimes sampled(0.0, 0.5);
  driver.AddTimeEvents(planned);
  driver.AddTimeEvents(sampled);
  Sawtooth handler;
  driver.SetEventHandler(&handler);
  CountingSink sink;
  const IntegrationResult r = driver.Run(sys, 0.0, 1.6, {0.0}, sink);
  BOOST_TEST_REQUIRE(r.ok(), r.message);
  const std::vector<double> expected = {0.35, 0.5, 1.0, 1.2, 1.5, 1.6};
  BOOST_TEST_REQUIRE(handler.seen.size() == expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    BOOST_TEST(handler.seen[k].t == expected[k]);
    const bool last = k + 1 == expected.size();
    BOOST_TEST((handler.seen[k].kind == (last ? Event::Kind::kEnd : Event::Kind::kTime)));
    if (!last) BOOST_TEST(handler.seen[k].sources == std::vector<int>{(k == 0 || k == 3) ? 0 : 1});
  }
  BOOST_TEST(r.stats.restarts == 5);
  BOOST_TEST_REQUIRE(sink.t.size() == 17u);  // 0, 0.1, ..., 1.6
  for (std::size_t k = 0; k < sink.t.size(); ++k) {
    BOOST_TEST(std::fabs(sink.t[k] - 0.1 * static_cast<double>(k)) < 1e-12);
    BOOST_TEST(std::fabs(sink.y[k] - sink.t[k]) < 1e-9);
  }
}

BOOST_DATA_TEST_CASE(state_events_go_on_through_a_handler, bdata::make(kBackends), name) {
  // A sawtooth: y' = 1, reset to 0 whenever it reaches 1. The quadrature int y adds up over the
  // pieces (0.5 per tooth), and the output sink sees every grid point exactly once.
  Clock sys;
  sys.roots = true;
  IntegratorOptions o = Options(name);
  o.output_dt = 0.05;
  Driver driver(o);
  Sawtooth handler;
  driver.SetEventHandler(&handler);
  CountingSink sink;
  const IntegrationResult r = driver.Run(sys, 0.0, 3.5, {0.0}, sink);
  BOOST_TEST_REQUIRE(r.ok(), r.message);
  const double tol = name == "euler" ? 2e-3 : 1e-8;
  BOOST_TEST_REQUIRE(handler.seen.size() == 4u);
  for (int k = 0; k < 3; ++k) {
    BOOST_TEST((handler.seen[k].kind == Event::Kind::kState));
    BOOST_TEST(std::fabs(handler.seen[k].t - (k + 1.0)) < tol, name << ": " << handler.seen[k].t);
    BOOST_TEST(handler.seen[k].roots == std::vector<int>{1});
  }
  BOOST_TEST((handler.seen[3].kind == Event::Kind::kEnd));
  BOOST_TEST(r.t_reached == 3.5);
  BOOST_TEST(std::fabs(r.y_end[0] - 0.5) < tol);
  BOOST_TEST(std::fabs(r.q_end[0] - 1.625) < 10 * tol, name << ": " << r.q_end[0]);
  BOOST_TEST_REQUIRE(sink.t.size() == 71u, name);  // 0, 0.05, ..., 3.5
  for (std::size_t k = 0; k + 1 < sink.t.size(); ++k) {
    BOOST_TEST(sink.t[k + 1] > sink.t[k]);
    BOOST_TEST(std::fabs(sink.t[k] - 0.05 * static_cast<double>(k)) < 1e-12);
  }
  BOOST_TEST(sink.q.back() == r.q_end[0]);
}

BOOST_DATA_TEST_CASE(a_handler_can_continue_with_another_system, bdata::make(kBackends), name) {
  // y' = 1 until the time event at 1, then y' = -1: y(2) = 0 exactly for every method.
  Clock up, down;
  down.rate = -1.0;
  Switch handler;
  handler.next = &down;
  Driver driver(Options(name));
  const TimeList at_one({1.0});
  driver.AddTimeEvents(at_one);
  driver.SetEventHandler(&handler);
  CountingSink sink;
  const IntegrationResult r = driver.Run(up, 0.0, 2.0, {0.0}, sink);
  BOOST_TEST_REQUIRE(r.ok(), r.message);
  BOOST_TEST(std::fabs(r.y_end[0]) < 1e-9);
  BOOST_TEST(std::fabs(r.q_end[0] - 1.0) < 1e-9);  // two triangles of area 1/2
  BOOST_TEST(up.steps > 0);
  BOOST_TEST(down.steps > 0);
}

BOOST_AUTO_TEST_CASE(a_malformed_problem_is_an_input_error) {
  Clock clock;
  Driver driver(Options("dopri5"));
  CountingSink sink;
  try {
    driver.Run(clock, 1.0, 0.0, {0.0}, sink);
    BOOST_ERROR("no InputError for t1 < t0");
  } catch (const concord::InputError& e) {
    BOOST_TEST(e.source() == "ode::Driver::Run");
    BOOST_TEST(e.field() == "[t0, t1]");
    BOOST_TEST(std::string(e.what()).find("t1 >= t0, got [1, 0]") != std::string::npos);
  }
  // A handler may switch systems, but not to one of another size.
  struct ToRotation final : EventHandler {
    Rotation rotation;
    EventAction OnEvent(const Event&, EventContext& c) override {
      c.next_system = &rotation;
      return EventAction::kContinue;
    }
  } handler;
  const TimeList at_one({1.0});
  driver.AddTimeEvents(at_one);
  driver.SetEventHandler(&handler);
  try {
    driver.Run(clock, 0.0, 2.0, {0.0}, sink);
    BOOST_ERROR("no InputError for a next system of another size");
  } catch (const concord::InputError& e) {
    BOOST_TEST(e.field() == "EventContext.next_system");
    BOOST_TEST(std::string(e.what()).find("has 2 states and 0 quadratures, expected 1 and 1") != std::string::npos);
    BOOST_TEST(concord::ExitCode(e) == 2);
  }
}

BOOST_DATA_TEST_CASE(cancellation_stops_within_one_step, bdata::make(kBackends), name) {
  std::atomic<bool> cancel{false};
  Clock sys;
  sys.cancel_after = &cancel;
  sys.cancel_at = 7;
  IntegratorOptions o = Options(name);
  o.max_step = 1e-2;
  Driver driver(o);
  driver.SetCancelFlag(&cancel);
  CountingSink sink;
  const IntegrationResult r = driver.Run(sys, 0.0, 5.0, {0.0}, sink);
  BOOST_TEST(ToString(r.status) == "cancelled");
  BOOST_TEST(!r.ok());
  BOOST_TEST(r.stats.steps == 7);
  BOOST_TEST(r.t_reached > 0.0);
  BOOST_TEST(r.t_reached < 5.0);
  BOOST_TEST(r.message.find("cancelled") != std::string::npos);
  // The state where it stopped is good, and given.
  BOOST_TEST_REQUIRE(r.y_end.size() == 1u);
  BOOST_TEST(std::fabs(r.y_end[0] - r.t_reached) < 1e-9);
  BOOST_TEST(sink.t.back() <= r.t_reached);
}

BOOST_AUTO_TEST_CASE(history_at_t_minus_tau_is_fourth_order) {
  // y' = -y: the history of rk4 steps at t - tau against exp(-(t - tau)), for two step sizes. The
  // cubic Hermite interpolant (and rk4 itself) is O(h^4): halving h divides the error by ~16.
  struct Decay final : OdeSystem {
    int StateSize() const override { return 1; }
    bool Rhs(double, const double* y, double* f) override {
      f[0] = -y[0];
      return true;
    }
  };
  const double tau = 0.75, t1 = 2.0;
  std::vector<double> errors;
  for (double h : {0.1, 0.05}) {
    Decay sys;
    IntegratorOptions o = Options("rk4");
    o.step = h;
    Driver driver(o);
    driver.KeepHistory(tau);
    CountingSink sink;
    const IntegrationResult r = driver.Run(sys, 0.0, t1, {1.0}, sink);
    BOOST_TEST_REQUIRE(r.ok(), r.message);
    const DenseHistory& hist = driver.history();
    BOOST_TEST(hist.begin() <= t1 - tau);
    BOOST_TEST(hist.begin() > t1 - tau - h - 1e-12);  // the window is kept, not the whole run
    BOOST_TEST(hist.end() == t1);
    double worst = 0.0;
    for (int k = 0; k <= 100; ++k) {
      const double s = t1 - tau + tau * k / 100.0;
      const std::vector<double> y = hist.At(s);
      BOOST_TEST_REQUIRE(y.size() == 1u);
      worst = std::max(worst, std::fabs(y[0] - std::exp(-s)));
    }
    BOOST_TEST(hist.At(t1 - tau - 2 * h).empty());  // fell out of the window
    errors.push_back(worst);
  }
  BOOST_TEST_MESSAGE("history errors " << errors[0] << " -> " << errors[1]);
  BOOST_TEST(errors[0] < 1e-5);
  BOOST_TEST(errors[0] / errors[1] > 12.0);
  BOOST_TEST(errors[0] / errors[1] < 20.0);
}

BOOST_AUTO_TEST_CASE(history_is_right_continuous_at_a_jump) {
  // The sawtooth's reset at t = 1: just before, y is near 1; at 1 and after, near 0.
  Clock sys;
  sys.roots = true;
  Driver driver(Options("dopri5"));
  driver.KeepHistory(10.0);
  Sawtooth handler;
  driver.SetEventHandler(&handler);
  CountingSink sink;
  const IntegrationResult r = driver.Run(sys, 0.0, 1.5, {0.0}, sink);
  BOOST_TEST_REQUIRE(r.ok(), r.message);
  const double te = handler.seen.at(0).t;
  BOOST_TEST(std::fabs(driver.history().At(te - 0.25)[0] - 0.75) < 1e-9);
  BOOST_TEST(std::fabs(driver.history().At(te)[0]) < 1e-12);
  BOOST_TEST(std::fabs(driver.history().At(te + 0.25)[0] - 0.25) < 1e-9);
}

BOOST_AUTO_TEST_CASE(periodic_times_are_exact_multiples) {
  const PeriodicTimes p(0.0, 0.1);
  BOOST_TEST(p.NextTime(0.0) == 0.1);
  BOOST_TEST(p.NextTime(-0.05) == 0.0);
  double t = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    t = p.NextTime(t);
    BOOST_TEST(t == 0.1 * k);
  }
  BOOST_CHECK_THROW(PeriodicTimes(0.0, 0.0), concord::InputError);
  const TimeList list({2.0, 1.0});
  BOOST_TEST(list.NextTime(0.0) == 1.0);
  BOOST_TEST(list.NextTime(1.0) == 2.0);
  BOOST_TEST(std::isinf(list.NextTime(2.0)));
}

namespace {

// The explicit midpoint rule as a user's backend: the three operations and nothing else (the
// driver's defaults do the event support through DenseOutput's linear interpolant).
class Midpoint final : public Backend {
 public:
  explicit Midpoint(const IntegratorOptions& o) : h_(o.step) {}
  void Bind(OdeSystem& system) override {
    sys_ = &system;
    n_ = system.StateSize();
    x0_.assign(n_ + 1, 0.0);
    x1_ = k_ = tmp_ = x0_;
  }
  StepResult Reinitialise(double t, const double* y, const double*, Restart) override {
    std::copy(y, y + n_, x1_.begin());
    t1_ = t;
    return {};
  }
  StepResult Step(double t_stop, double tol) override {
    x0_ = x1_;
    t0_ = t1_;
    StepResult r;
    r.reached = t0_ + h_ >= t_stop - tol;
    const double h = r.reached ? t_stop - t0_ : h_;
    sys_->Rhs(t0_, x0_.data(), k_.data());
    for (int i = 0; i < n_; ++i) tmp_[i] = x0_[i] + 0.5 * h * k_[i];
    sys_->Rhs(t0_ + 0.5 * h, tmp_.data(), k_.data());
    for (int i = 0; i < n_; ++i) x1_[i] = x0_[i] + h * k_[i];
    t1_ = r.reached ? t_stop : t0_ + h;
    r.t = t1_;
    ++stats_.steps;
    stats_.rhs_evals += 2;
    return r;
  }
  bool DenseOutput(double t, double* y, double*) override {
    const double s = t >= t1_ ? 1.0 : (t - t0_) / (t1_ - t0_);
    for (int i = 0; i < n_; ++i) y[i] = x0_[i] + s * (x1_[i] - x0_[i]);
    return true;
  }
  void EndStepAt(double t, const double* y, const double*) override {
    std::copy(y, y + n_, x1_.begin());
    t1_ = t;
  }
  const double* State() override { return x1_.data(); }
  const double* Quadratures() override { return x1_.data() + n_; }  // none
  IntegratorStats Stats() const override { return stats_; }

 private:
  double h_;
  OdeSystem* sys_ = nullptr;
  int n_ = 0;
  double t0_ = 0.0, t1_ = 0.0;
  std::vector<double> x0_, x1_, k_, tmp_;
  IntegratorStats stats_;
};

}  // namespace

BOOST_AUTO_TEST_CASE(a_backend_registered_by_a_user_is_reachable_by_name) {
  IntegratorCapabilities caps;
  caps.fixed_step = true;
  Integrators().Add({"test-midpoint", "explicit midpoint (a test's own backend)", caps,
                     [](const IntegratorOptions& o) { return std::make_unique<Midpoint>(o); }});
  const auto names = IntegratorNames();
  BOOST_TEST(std::count(names.begin(), names.end(), "test-midpoint") == 1);
  BOOST_CHECK_THROW(Integrators().Add({"test-midpoint", "again", caps, nullptr}), concord::InternalError);
  Rotation sys;
  IntegratorOptions o = Options("test-midpoint");
  o.step = 1e-3;
  const IntegrationResult r = MakeIntegrator(o)->Integrate(sys, 0.0, 2.0, {1.0, 0.0},
                                                           [](double, const double*, const double*) {});
  BOOST_TEST_REQUIRE(r.ok(), r.message);
  BOOST_TEST(r.stats.steps == 2000);
  const Eigen::Vector2d exact = sys.Exact(2.0);
  BOOST_TEST(std::fabs(r.y_end[0] - exact(0)) < 1e-5);  // second order
  // State events come for free: the driver locates them on the backend's dense output.
  struct Crossing final : OdeSystem {
    int StateSize() const override { return 1; }
    bool Rhs(double, const double*, double* f) override {
      f[0] = 1.0;
      return true;
    }
    int RootCount() const override { return 1; }
    bool Roots(double, const double* y, double* g) override {
      g[0] = y[0] - 0.4321;
      return true;
    }
  } crossing;
  const IntegrationResult e = MakeIntegrator(o)->Integrate(crossing, 0.0, 1.0, {0.0},
                                                           [](double, const double*, const double*) {});
  BOOST_TEST_REQUIRE(e.stopped_at_event());
  BOOST_TEST(std::fabs(e.event->t - 0.4321) < 1e-12);
}
