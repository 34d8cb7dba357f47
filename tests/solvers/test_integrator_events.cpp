#define BOOST_TEST_MODULE solvers_integrator_events
#include <boost/test/unit_test.hpp>
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "solvers/common/errors.h"
#include "solvers/ode/integrator.h"

namespace bdata = boost::unit_test::data;
using namespace concord::ode;

namespace {

const std::vector<std::string> kBackends = {"cvode-bdf", "cvode-adams", "dopri5", "rk4", "euler"};

IntegratorOptions Tight(const std::string& name) {
  IntegratorOptions o;
  o.name = name;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  o.step = 1e-3;
  o.output_dt = 0.1;
  return o;
}

// How close an event time must be to the exact one: the adaptive methods to their tolerance,
// rk4 to its O(h^4) global error, euler to its O(h) global error.
double EventTolerance(const std::string& name) {
  if (name == "euler") return 2e-3;
  if (name == "rk4") return 1e-10;
  return 1e-8;
}

// y' = -y, q' = y; g0 = y - 0.5 (falling: t = ln 2), g1 = 0.7 - y (rises at ln(1/0.7), but only
// falling crossings are asked for, so it never fires).
struct Decay final : OdeSystem {
  int StateSize() const override { return 1; }
  int QuadratureSize() const override { return 1; }
  bool Rhs(double, const double* y, double* f) override {
    f[0] = -y[0];
    return true;
  }
  bool QuadratureRhs(double, const double* y, double* q) override {
    q[0] = y[0];
    return true;
  }
  int RootCount() const override { return 2; }
  int RootDirection(int) const override { return -1; }
  bool Roots(double, const double* y, double* g) override {
    g[0] = y[0] - 0.5;
    g[1] = 0.7 - y[0];
    return true;
  }
};

// x'' = -x as y = [x, x']; x(0) = 1: x = cos t crosses zero at pi/2 (falling), 3 pi/2 (rising).
struct Oscillator final : OdeSystem {
  int direction = 0;
  int StateSize() const override { return 2; }
  bool Rhs(double, const double* y, double* f) override {
    f[0] = y[1];
    f[1] = -y[0];
    return true;
  }
  int RootCount() const override { return 1; }
  int RootDirection(int) const override { return direction; }
  bool Roots(double, const double* y, double* g) override {
    g[0] = y[0];
    return true;
  }
};

struct Sample {
  double t;
  std::vector<double> y;
};

OutputFn Collect(std::vector<Sample>& out, int n) {
  return [&out, n](double t, const double* y, const double*) {
    out.push_back({t, std::vector<double>(y, y + n)});
  };
}

}  // namespace

BOOST_DATA_TEST_CASE(decay_event_at_ln2, bdata::make(kBackends), name) {
  Decay sys;
  const IntegratorOptions o = Tight(name);
  std::vector<Sample> out;
  const IntegrationResult r = MakeIntegrator(o)->Integrate(sys, 0.0, 5.0, {1.0}, Collect(out, 1));
  BOOST_TEST_REQUIRE(r.ok(), r.message);
  BOOST_TEST_REQUIRE(r.stopped_at_event());
  BOOST_TEST(std::abs(r.event->t - std::log(2.0)) < EventTolerance(name), name << ": " << r.event->t);
  BOOST_TEST(r.t_reached == r.event->t);
  BOOST_TEST(r.event->roots[0] == -1);
  BOOST_TEST(r.event->roots[1] == 0);  // a rising crossing was not asked for
  // The state is just past the crossing: the root has its new sign (or is zero).
  BOOST_TEST_REQUIRE(r.y_end.size() == 1u);
  BOOST_TEST(r.y_end[0] - 0.5 <= 0.0);
  BOOST_TEST(std::abs(r.y_end[0] - 0.5) < 2 * EventTolerance(name));
  BOOST_TEST_REQUIRE(r.q_end.size() == 1u);
  BOOST_TEST(std::abs(r.q_end[0] - (1.0 - r.y_end[0])) < 2 * EventTolerance(name));
  // Outputs stop at the event: 0, 0.1, ..., 0.6.
  BOOST_TEST_REQUIRE(out.size() == 7u);
  BOOST_TEST(std::abs(out.back().t - 0.6) < 1e-15);
}

BOOST_DATA_TEST_CASE(oscillator_restart_keeps_one_grid, bdata::make(kBackends), name) {
  // Stop at every zero of x (either direction), restart there, until t = 7: events at pi/2 and
  // 3 pi/2, and the samples of all runs form the grid k * 0.1 with none repeated.
  Oscillator sys;
  IntegratorOptions o = Tight(name);
  o.output_origin = 0.0;
  std::vector<Sample> out;
  std::vector<double> events;
  std::vector<int> dirs;
  double t = 0.0;
  std::vector<double> y = {1.0, 0.0};
  for (int piece = 0; piece < 10 && t < 7.0; ++piece) {
    o.output_at_t0 = piece == 0;
    const IntegrationResult r = MakeIntegrator(o)->Integrate(sys, t, 7.0, y, Collect(out, 2));
    BOOST_TEST_REQUIRE(r.ok(), r.message);
    t = r.t_reached;
    y = r.y_end;
    if (!r.stopped_at_event()) break;
    events.push_back(r.event->t);
    dirs.push_back(r.event->roots[0]);
  }
  BOOST_TEST_REQUIRE(events.size() == 2u, name);
  const double pi = std::acos(-1.0);
  const double tol = name == "euler" ? 3e-2 : EventTolerance(name) * 10;
  for (int k = 0; k < 2; ++k) {
    BOOST_TEST(std::abs(events[k] - (0.5 + k) * pi) < tol, name << " event " << k << ": " << events[k]);
    BOOST_TEST(dirs[k] == (k % 2 == 0 ? -1 : 1));
  }
  BOOST_TEST(t == 7.0);
  BOOST_TEST_REQUIRE(out.size() == 71u, name);  // 0, 0.1, ..., 7.0
  for (std::size_t k = 0; k < out.size(); ++k) {
    BOOST_TEST(out[k].t == (k == 70 ? 7.0 : 0.0 + static_cast<double>(k) * 0.1), name << " k " << k);
    if (name != "euler") BOOST_TEST(std::abs(out[k].y[0] - std::cos(out[k].t)) < 1e-6);
  }
}

BOOST_DATA_TEST_CASE(direction_filters_crossings, bdata::make(kBackends), name) {
  // Only rising crossings of x = cos t: the first is at 3 pi/2; the falling one at pi/2 is passed.
  Oscillator sys;
  sys.direction = 1;
  std::vector<Sample> out;
  const IntegrationResult r =
      MakeIntegrator(Tight(name))->Integrate(sys, 0.0, 10.0, {1.0, 0.0}, Collect(out, 2));
  BOOST_TEST_REQUIRE(r.ok(), r.message);
  BOOST_TEST_REQUIRE(r.stopped_at_event());
  const double tol = name == "euler" ? 3e-2 : EventTolerance(name) * 10;
  BOOST_TEST(std::abs(r.event->t - 1.5 * std::acos(-1.0)) < tol, name << ": " << r.event->t);
  BOOST_TEST(r.event->roots[0] == 1);
}

// y' = 1 from 0: the root y - 0.5 falls on the grid point 0.5. The run that stops there gives it,
// the restart does not repeat it.
struct Clock final : OdeSystem {
  double at = 0.5;
  int StateSize() const override { return 1; }
  bool Rhs(double, const double*, double* f) override {
    f[0] = 1.0;
    return true;
  }
  int RootCount() const override { return 1; }
  bool Roots(double, const double* y, double* g) override {
    g[0] = y[0] - at;
    return true;
  }
};

BOOST_DATA_TEST_CASE(event_on_a_grid_point_is_sampled_once, bdata::make(kBackends), name) {
  Clock sys;
  IntegratorOptions o = Tight(name);
  o.output_origin = 0.0;
  std::vector<Sample> out;
  const IntegrationResult a = MakeIntegrator(o)->Integrate(sys, 0.0, 1.0, {0.0}, Collect(out, 1));
  BOOST_TEST_REQUIRE(a.stopped_at_event());
  BOOST_TEST(std::abs(a.event->t - 0.5) < 1e-12, name);
  sys.at = 10.0;  // no further event
  o.output_at_t0 = false;
  const IntegrationResult b = MakeIntegrator(o)->Integrate(sys, a.t_reached, 1.0, a.y_end, Collect(out, 1));
  BOOST_TEST_REQUIRE(b.ok());
  BOOST_TEST_REQUIRE(out.size() == 11u, name);
  for (std::size_t k = 0; k + 1 < out.size(); ++k) BOOST_TEST(out[k + 1].t > out[k].t);
  BOOST_TEST(std::abs(out[5].t - 0.5) < 1e-15);
}

BOOST_AUTO_TEST_CASE(time_window_without_t1_sample) {
  // output_at_t1 = false: a run to an off-grid t1 gives the grid points only.
  Oscillator sys;
  sys.direction = 0;
  IntegratorOptions o = Tight("dopri5");
  o.output_origin = 0.0;
  o.output_at_t1 = false;
  std::vector<Sample> out;
  const IntegrationResult r = MakeIntegrator(o)->Integrate(sys, 0.0, 0.55, {1.0, 0.0}, Collect(out, 2));
  BOOST_TEST_REQUIRE(r.ok());
  BOOST_TEST(!r.stopped_at_event());
  BOOST_TEST(out.size() == 6u);
  BOOST_TEST(std::abs(out.back().t - 0.5) < 1e-15);
  BOOST_TEST(r.y_end.size() == 2u);
  BOOST_TEST(std::abs(r.y_end[0] - std::cos(0.55)) < 1e-8);
}

BOOST_AUTO_TEST_CASE(non_finite_root_is_a_failure) {
  struct Bad final : OdeSystem {
    int StateSize() const override { return 1; }
    bool Rhs(double, const double*, double* f) override {
      f[0] = 1.0;
      return true;
    }
    int RootCount() const override { return 1; }
    bool Roots(double t, const double*, double* g) override {
      g[0] = t < 0.3 ? -1.0 : std::nan("");
      return true;
    }
  };
  for (const auto& name : kBackends) {
    Bad sys;
    const IntegrationResult r = MakeIntegrator(Tight(name))->Integrate(sys, 0.0, 1.0, {0.0}, [](double, const double*, const double*) {});
    BOOST_TEST(ToString(r.status) == "non_finite", name << ": " << ToString(r.status) << " " << r.message);
  }
}

BOOST_AUTO_TEST_CASE(infinite_output_origin_is_refused) {
  IntegratorOptions o;
  o.output_origin = std::numeric_limits<double>::infinity();
  BOOST_CHECK_THROW(MakeIntegrator(o), concord::InputError);
}
