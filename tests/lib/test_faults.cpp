#define BOOST_TEST_MODULE lib_faults
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "lib/model/faults.h"
#include "solvers/common/errors.h"

using concord::FaultModel;
using concord::FaultSignal;
using concord::FaultTerm;
using Kind = concord::FaultTerm::Kind;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

FaultTerm Constant(double b) {
  FaultTerm t;
  t.kind = Kind::kConstant;
  t.b = b;
  return t;
}

FaultTerm Ramp(double a, double b) {
  FaultTerm t;
  t.kind = Kind::kRamp;
  t.a = a;
  t.b = b;
  return t;
}

FaultTerm Noise(double sigma, std::uint64_t stream, double mean = 0.0) {
  FaultTerm t;
  t.kind = Kind::kNoise;
  t.sigma = sigma;
  t.mean = mean;
  t.stream = stream;
  return t;
}

FaultSignal Signal(int robot, int component, double t_on, double t_off, std::vector<FaultTerm> terms,
                   double severity = 1.0) {
  FaultSignal s;
  s.robot = robot;
  s.component = component;
  s.t_on = t_on;
  s.t_off = t_off;
  s.severity = severity;
  s.terms = std::move(terms);
  return s;
}

// What AddTo puts into robot's component after BeginSegment(ta, tb), evaluated at t.
double Added(FaultModel& m, int robot, int component, double ta, double tb, double t) {
  double xdot[4] = {0, 0, 0, 0};
  m.BeginSegment(ta, tb);
  m.AddTo(robot, t, xdot);
  return xdot[component];
}

bool ThrowsWith(const std::function<void()>& f, const std::vector<std::string>& fragments) {
  try {
    f();
  } catch (const concord::InputError& e) {
    const std::string what = e.what();
    for (const auto& frag : fragments) {
      if (what.find(frag) == std::string::npos) {
        BOOST_TEST_MESSAGE("message '" << what << "' lacks '" << frag << "'");
        return false;
      }
    }
    return true;
  }
  return false;
}

}  // namespace

BOOST_AUTO_TEST_CASE(constant_window_closed) {
  const FaultModel m({Signal(1, 2, 30, 50, {Constant(2.0)})}, 7, 1e-3);
  BOOST_TEST(m.Value(0, 0.0) == 0.0);
  BOOST_TEST(m.Value(0, 29.999) == 0.0);
  BOOST_TEST(m.Value(0, std::nextafter(30.0, 0.0)) == 0.0);
  BOOST_TEST(m.Value(0, 30.0) == 2.0);  // closed at t_on
  BOOST_TEST(m.Value(0, 40.0) == 2.0);
  BOOST_TEST(m.Value(0, 50.0) == 2.0);  // closed at t_off
  BOOST_TEST(m.Value(0, std::nextafter(50.0, 100.0)) == 0.0);
  BOOST_TEST(m.Value(0, 60.0) == 0.0);
  BOOST_CHECK_THROW(m.Value(1, 40.0), concord::InputError);
  BOOST_CHECK_THROW(m.Value(-1, 40.0), concord::InputError);
}

BOOST_AUTO_TEST_CASE(ramp_and_severity) {
  // f_x2 = 0.1 t - 2b with b = 1.5, and the "high" version (severity 10).
  const FaultModel m({Signal(2, 2, 30, 50, {Ramp(0.1, -3.0)}), Signal(2, 2, 30, 50, {Ramp(0.1, -3.0)}, 10.0)},
                     1, 1e-3);
  BOOST_TEST(m.Value(0, 40.0) == 0.1 * 40.0 - 3.0);
  BOOST_TEST(std::abs(m.Value(0, 40.0) - 1.0) < 1e-14);
  BOOST_TEST(std::abs(m.Value(0, 50.0) - 2.0) < 1e-14);
  BOOST_TEST(std::abs(m.Value(0, 30.0)) < 1e-14);
  BOOST_TEST(m.Value(0, 20.0) == 0.0);
  BOOST_TEST(m.Value(1, 40.0) == 10.0 * (0.1 * 40.0 - 3.0));
  BOOST_TEST(m.Value(1, 20.0) == 0.0);
  // Several terms add up.
  const FaultModel sum({Signal(1, 3, 0, 10, {Constant(1.5), Ramp(2.0, 0.25), Constant(-0.5)}, 2.0)}, 1, 1e-3);
  BOOST_TEST(sum.Value(0, 4.0) == 2.0 * (1.5 + 0.25 - 0.5 + 2.0 * 4.0));
}

BOOST_AUTO_TEST_CASE(severity_scales_noise) {
  const FaultModel one({Signal(1, 2, 0, 10, {Noise(0.1, 5, 0.25)})}, 42, 1e-3);
  const FaultModel three({Signal(1, 2, 0, 10, {Noise(0.1, 5, 0.25)}, 3.0)}, 42, 1e-3);
  for (double t : {0.0, 1.2345, 9.9999}) {
    const double k = std::floor(t / 1e-3);
    const double expected = 0.25 + 0.1 * FaultModel::StandardNormal(42, 5, static_cast<std::int64_t>(k));
    BOOST_TEST(one.Value(0, t) == expected);
    BOOST_TEST(std::abs(three.Value(0, t) - 3.0 * expected) <= 1e-15 * std::abs(expected) * 3);
  }
}

BOOST_AUTO_TEST_CASE(discontinuities_constant_and_ramp) {
  const FaultModel m({Signal(1, 2, 30, 50, {Constant(2.0)}), Signal(1, 3, 30, 50, {Constant(-2.0)}),
                      Signal(2, 2, 30, 50, {Ramp(0.1, -3)}), Signal(3, 2, 40, kInf, {Constant(1.0)})},
                     1, 1e-3);
  BOOST_TEST(m.Discontinuities(0, 100) == (std::vector<double>{30, 40, 50}));
  // Strictly inside: the ends of the range are not reported.
  BOOST_TEST(m.Discontinuities(30, 50) == (std::vector<double>{40}));
  BOOST_TEST(m.Discontinuities(0, 35) == (std::vector<double>{30}));
  BOOST_TEST(m.Discontinuities(50, 100).empty());
  BOOST_TEST(m.Discontinuities(60, 40).empty());
  // A permanent window without noise is fine on an unbounded range.
  BOOST_TEST(m.Discontinuities(0, kInf) == (std::vector<double>{30, 40, 50}));

  BOOST_TEST(m.WindowOpenTimes(0, 100) == (std::vector<double>{30, 40}));
  BOOST_TEST(m.WindowCloseTimes(0, 100) == (std::vector<double>{50}));
  BOOST_TEST(m.WindowCloseTimes(50, 60) == (std::vector<double>{50}));  // closed range
  BOOST_TEST(m.WindowCloseTimes(0, 49.9).empty());
  BOOST_TEST(m.WindowOpenTimes(40, 40) == (std::vector<double>{40}));
}

BOOST_AUTO_TEST_CASE(discontinuities_noise_window) {
  // f_x4 = d + omega on [40, 80], T = 0.001: the window ends plus every k*T strictly inside.
  const double T = 1e-3;
  const FaultModel m({Signal(4, 2, 40, 80, {Constant(1.5), Noise(0.1, 8)})}, 3, T);
  const std::vector<double> d = m.Discontinuities(0, 100);
  BOOST_TEST_REQUIRE(d.size() == 40001u);
  BOOST_TEST(d.front() == 40.0);
  BOOST_TEST(d.back() == 80.0);
  for (std::size_t i = 1; i + 1 < d.size(); ++i) {
    BOOST_TEST_REQUIRE(d[i] == static_cast<double>(40000 + i) * T);  // k*T, not accumulated
  }
  double max_gap_error = 0.0;
  for (std::size_t i = 1; i < d.size(); ++i) {
    BOOST_TEST_REQUIRE(d[i] > d[i - 1]);
    max_gap_error = std::max(max_gap_error, std::abs(d[i] - d[i - 1] - T));
  }
  BOOST_TEST(max_gap_error < 1e-11);
  // From inside the window: only grid times (a restart at a grid time does not repeat it).
  BOOST_TEST(m.Discontinuities(40, 80).size() == 39999u);
  const std::vector<double> inner = m.Discontinuities(50.0, 50.01);
  BOOST_TEST_REQUIRE(inner.size() == 9u);
  BOOST_TEST(inner.front() == 50001 * T);
  BOOST_TEST(inner.back() == 50009 * T);
  const double restart = 50003 * T;
  const std::vector<double> after = m.Discontinuities(restart, 50.01);
  BOOST_TEST_REQUIRE(after.size() == 6u);
  BOOST_TEST(after.front() == 50004 * T);
  BOOST_TEST(m.WindowOpenTimes(0, 100) == (std::vector<double>{40}));
  BOOST_TEST(m.WindowCloseTimes(0, 100) == (std::vector<double>{80}));
}

BOOST_AUTO_TEST_CASE(discontinuities_permanent_noise_and_merging) {
  const double T = 1e-3;
  const FaultModel m({Signal(1, 2, 0.5, kInf, {Noise(1.0, 1)}), Signal(2, 2, 0.563, 0.9, {Constant(1.0)})}, 3, T);
  const std::vector<double> d = m.Discontinuities(0, 1);
  // 0.5, then 0.501 .. 0.999 (499 grid times); 0.563 and 0.9 coincide with grid times and merge.
  BOOST_TEST_REQUIRE(d.size() == 500u);
  BOOST_TEST(d.front() == 0.5);
  // 563 * T rounds to 0.5630000000000001: the window end's exact value is the one kept.
  BOOST_TEST_REQUIRE(563 * T != 0.563);
  BOOST_TEST(std::count(d.begin(), d.end(), 0.563) == 1);
  BOOST_TEST(std::count(d.begin(), d.end(), 563 * T) == 0);
  BOOST_TEST(std::count(d.begin(), d.end(), 0.9) == 1);
  // Also when the grid time sorts first: 3 * 0.3 rounds to 0.8999999999999999.
  const FaultModel coarse({Signal(1, 2, 0, kInf, {Noise(1.0, 1)}), Signal(2, 2, 0.9, 2.0, {Constant(1.0)})}, 3,
                          0.3);
  BOOST_TEST_REQUIRE(3 * 0.3 < 0.9);
  const std::vector<double> c = coarse.Discontinuities(0.1, 2.5);
  const std::vector<double> want = {0.3, 0.6, 0.9, 4 * 0.3, 5 * 0.3, 6 * 0.3, 2.0, 7 * 0.3, 8 * 0.3};
  BOOST_TEST(c == want, boost::test_tools::per_element());
  BOOST_TEST(d.back() == 999 * T);
  BOOST_CHECK_THROW(m.Discontinuities(0, kInf), concord::InputError);
}

BOOST_AUTO_TEST_CASE(begin_segment_selects_the_open_piece) {
  FaultModel m({Signal(1, 2, 30, 50, {Constant(2.0)})}, 1, 1e-3);
  BOOST_TEST(Added(m, 1, 2, 30.0, 30.001, 30.0) == 2.0);  // opens at 30: the piece after it is on
  BOOST_TEST(Added(m, 1, 2, 29.999, 30.0, 30.0) == 0.0);  // the piece before it is off, even at t = 30
  BOOST_TEST(Added(m, 1, 2, 49.999, 50.0, 50.0) == 2.0);
  BOOST_TEST(Added(m, 1, 2, 50.0, 50.001, 50.0) == 0.0);
  BOOST_TEST(Added(m, 1, 2, 0.0, 30.0, 15.0) == 0.0);     // long segments away from the window
  BOOST_TEST(Added(m, 1, 2, 30.0, 50.0, 40.0) == 2.0);
  BOOST_TEST(Added(m, 1, 2, 50.0, 100.0, 70.0) == 0.0);
  // A degenerate segment at an end decides by the closed window.
  BOOST_TEST(Added(m, 1, 2, 30.0, 30.0, 30.0) == 2.0);
}

BOOST_AUTO_TEST_CASE(begin_segment_selects_the_noise_sample) {
  const double T = 1e-3;
  FaultModel m({Signal(4, 3, 40, 80, {Constant(1.5), Noise(0.1, 9)})}, 11, T);
  for (std::int64_t k : {40000, 40001, 51234, 79999}) {
    const double ta = static_cast<double>(k) * T, tb = static_cast<double>(k + 1) * T;
    const double expected = 1.5 + 0.1 * FaultModel::StandardNormal(11, 9, k);
    // The held sample is the same at both ends of its own period.
    BOOST_TEST(Added(m, 4, 3, ta, tb, ta) == expected);
    BOOST_TEST(Added(m, 4, 3, ta, tb, tb) == expected);
    // Value (closed definition) agrees inside the period.
    BOOST_TEST(m.Value(0, 0.5 * (ta + tb)) == expected);
  }
  // After t_off the piece is off.
  BOOST_TEST(Added(m, 4, 3, 80.0, 80.001, 80.0) == 0.0);
  // At a grid time the closed definition takes the sample that starts there.
  BOOST_TEST(m.Value(0, 51234 * T) == 1.5 + 0.1 * FaultModel::StandardNormal(11, 9, 51234));
  BOOST_TEST(m.Value(0, std::nextafter(51234 * T, 0.0)) ==
             1.5 + 0.1 * FaultModel::StandardNormal(11, 9, 51233));
}

BOOST_AUTO_TEST_CASE(add_to_right_component_only) {
  FaultModel m({Signal(1, 3, 0, 10, {Constant(5.0)}), Signal(3, 0, 0, 10, {Constant(-1.0)}),
                Signal(1, 3, 0, 10, {Ramp(1.0, 0.0)}), Signal(1, 1, 20, 30, {Constant(100.0)})},
               1, 1e-3);
  m.BeginSegment(1.0, 2.0);
  double x[4] = {1, 2, 3, 4};
  m.AddTo(1, 1.5, x);
  BOOST_TEST(x[0] == 1.0);
  BOOST_TEST(x[1] == 2.0);  // inactive signal on component 1
  BOOST_TEST(x[2] == 3.0);
  BOOST_TEST(x[3] == 4.0 + 5.0 + 1.5);  // two signals on one component add up
  double y[4] = {1, 2, 3, 4};
  m.AddTo(2, 1.5, y);  // no faults on robot 2
  m.AddTo(7, 1.5, y);  // beyond every signal's robot
  BOOST_TEST(y[0] == 1.0);
  BOOST_TEST(y[1] == 2.0);
  BOOST_TEST(y[2] == 3.0);
  BOOST_TEST(y[3] == 4.0);
  m.AddTo(3, 1.5, y);
  BOOST_TEST(y[0] == 0.0);
  BOOST_TEST(y[3] == 4.0);
}

BOOST_AUTO_TEST_CASE(add_to_matches_value) {
  const double T = 1e-3;
  FaultModel m({Signal(2, 2, 30, 50, {Ramp(0.1, -3.0), Noise(0.1, 4), Constant(0.5), Noise(0.2, 5, 1.0)}, 10.0)},
               99, T);
  for (std::int64_t k : {30000, 41111, 49999}) {
    const double ta = k * T, tb = (k + 1) * T, t = ta + 0.3 * T;
    double x[4] = {0, 0, 0, 0};
    m.BeginSegment(ta, tb);
    m.AddTo(2, t, x);
    BOOST_TEST(x[2] == m.Value(0, t));
    BOOST_TEST(x[2] != 0.0);
  }
}

BOOST_AUTO_TEST_CASE(noise_independent_of_call_order_and_thread) {
  const int n = 2000;
  std::vector<double> forward(n);
  for (int k = 0; k < n; ++k) forward[k] = FaultModel::StandardNormal(1234, 7, k);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(5));
  std::vector<double> shuffled(n);
  for (int k : order) shuffled[k] = FaultModel::StandardNormal(1234, 7, k);
  BOOST_TEST(forward == shuffled);

  std::vector<double> threaded(n);
  std::thread a([&] {
    for (int k = 0; k < n; k += 2) threaded[k] = FaultModel::StandardNormal(1234, 7, k);
  });
  std::thread b([&] {
    for (int k = n - 1; k >= 0; k -= 2) threaded[k] = FaultModel::StandardNormal(1234, 7, k);
  });
  a.join();
  b.join();
  BOOST_TEST(forward == threaded);

  // Through the model, in shuffled segment order, the held values are the same.
  const double T = 1e-3;
  FaultModel m({Signal(1, 2, 0, 10, {Noise(1.0, 7)})}, 1234, T);
  for (int k : order) {
    BOOST_TEST_REQUIRE(Added(m, 1, 2, k * T, (k + 1) * T, k * T) == forward[k]);
  }

  // Another seed, another stream: different samples.
  int same_seed = 0, same_stream = 0;
  for (int k = 0; k < n; ++k) {
    same_seed += FaultModel::StandardNormal(1235, 7, k) == forward[k];
    same_stream += FaultModel::StandardNormal(1234, 8, k) == forward[k];
  }
  BOOST_TEST(same_seed == 0);
  BOOST_TEST(same_stream == 0);
  // Negative sample indices (t < 0) are valid and distinct.
  BOOST_TEST(std::isfinite(FaultModel::StandardNormal(1234, 7, -1)));
  BOOST_TEST(FaultModel::StandardNormal(1234, 7, -1) != forward[1]);
}

BOOST_AUTO_TEST_CASE(noise_statistics) {
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0, lag = 0.0, within_one = 0.0;
  double prev = FaultModel::StandardNormal(2021, 3, -1);
  for (int k = 0; k < n; ++k) {
    const double z = FaultModel::StandardNormal(2021, 3, k);
    BOOST_TEST_REQUIRE(std::isfinite(z));
    sum += z;
    sum_sq += z * z;
    lag += z * prev;
    within_one += std::abs(z) <= 1.0;
    prev = z;
  }
  const double mean = sum / n;
  const double sd = std::sqrt((sum_sq - n * mean * mean) / (n - 1));
  BOOST_TEST(std::abs(mean) < 5.0 / std::sqrt(n));
  BOOST_TEST(std::abs(sd - 1.0) < 0.01);
  BOOST_TEST(std::abs(lag / n) < 5.0 / std::sqrt(n));  // consecutive samples uncorrelated
  // Normal, not merely unit variance: P(|z| <= 1) = 0.682689.
  const double p = 0.682689492137086;
  BOOST_TEST(std::abs(within_one / n - p) < 5.0 * std::sqrt(p * (1 - p) / n));

  // Through the model with sigma = 0.1 and mean 0.3 over the window.
  const double T = 1e-3, sigma = 0.1;
  const FaultModel m({Signal(4, 2, 40, 240, {Noise(sigma, 12, 0.3)})}, 77, T);
  double s1 = 0.0, s2 = 0.0;
  for (int k = 0; k < n; ++k) {
    const double v = m.Value(0, (40000 + k + 0.5) * T) - 0.3;
    s1 += v;
    s2 += v * v;
  }
  const double m1 = s1 / n;
  const double sd1 = std::sqrt((s2 - n * m1 * m1) / (n - 1));
  BOOST_TEST(std::abs(m1) < 5.0 * sigma / std::sqrt(n));
  BOOST_TEST(std::abs(sd1 - sigma) / sigma < 0.01);
}

BOOST_AUTO_TEST_CASE(philox_known_answers) {
  // Random123's published known-answer vectors for philox4x32, 10 rounds.
  using A4 = std::array<std::uint32_t, 4>;
  BOOST_TEST((concord::Philox4x32x10({0, 0, 0, 0}, {0, 0}) == A4{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}));
  BOOST_TEST((concord::Philox4x32x10({0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, {0xffffffff, 0xffffffff}) ==
              A4{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}));
  BOOST_TEST((concord::Philox4x32x10({0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, {0xa4093822, 0x299f31d0}) ==
              A4{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}));
}

BOOST_AUTO_TEST_CASE(standard_normal_mapping) {
  // Philox(counter = (k, stream), key = seed) -> two 53-bit uniforms (top bits of words 0:1 and
  // 2:3, plus half an ulp) -> Box-Muller cosine branch. For seed = stream = k = 0 the words are
  // the first known answer below; this value was computed from them independently.
  BOOST_TEST(std::abs(FaultModel::StandardNormal(0, 0, 0) - (-0.12151797595308106)) < 1e-15);
  // The counter is (k low, k high, stream low, stream high), the key (seed low, seed high): the
  // third known answer below is k = 0x85a308d3243f6a88, stream = 0x0370734413198a2e,
  // seed = 0x299f31d0a4093822.
  BOOST_TEST(std::abs(FaultModel::StandardNormal(0x299f31d0a4093822u, 0x0370734413198a2eu,
                                                 static_cast<std::int64_t>(0x85a308d3243f6a88u)) -
                      (-0.24262491967130764)) < 1e-15);
  BOOST_TEST(FaultModel::StandardNormal(0, 0, std::int64_t{1} << 32) != FaultModel::StandardNormal(0, 0, 0));
  BOOST_TEST(FaultModel::StandardNormal(0, std::uint64_t{1} << 32, 0) != FaultModel::StandardNormal(0, 0, 0));
  BOOST_TEST(FaultModel::StandardNormal(std::uint64_t{1} << 32, 0, 0) != FaultModel::StandardNormal(0, 0, 0));
}

BOOST_AUTO_TEST_CASE(validation) {
  auto make = [](FaultSignal s, double T = 1e-3) {
    return [s, T] { FaultModel m({Signal(1, 2, 0, 1, {Constant(1)}), s}, 0, T); };
  };
  BOOST_TEST(ThrowsWith(make(Signal(0, 2, 0, 1, {Constant(1)})), {"signals[1].", "robot"}));
  BOOST_TEST(ThrowsWith(make(Signal(1, -1, 0, 1, {Constant(1)})), {"signals[1].", "component"}));
  BOOST_TEST(ThrowsWith(make(Signal(1, 2, 5, 1, {Constant(1)})), {"signals[1].", "t_on", "t_off"}));
  BOOST_TEST(ThrowsWith(make(Signal(1, 2, -kInf, 1, {Constant(1)})), {"signals[1].", "t_on"}));
  BOOST_TEST(ThrowsWith(make(Signal(1, 2, std::nan(""), 1, {Constant(1)})), {"signals[1].", "t_on"}));
  BOOST_TEST(ThrowsWith(make(Signal(1, 2, 0, std::nan(""), {Constant(1)})), {"signals[1].", "t_off"}));
  BOOST_TEST(ThrowsWith(make(Signal(1, 2, 0, 1, {Constant(1), Noise(-0.1, 0)})), {"signals[1].", "terms[1]", "sigma"}));
  BOOST_TEST(ThrowsWith(make(Signal(1, 2, 0, 1, {Constant(std::nan(""))})), {"signals[1].", "terms[0]", "b"}));
  BOOST_TEST(ThrowsWith(make(Signal(1, 2, 0, 1, {Ramp(kInf, 0)})), {"signals[1].", "terms[0]", "a"}));
  BOOST_TEST(ThrowsWith(make(Signal(1, 2, 0, 1, {Noise(0.1, 0, kInf)})), {"signals[1].", "terms[0]", "mean"}));
  BOOST_TEST(ThrowsWith(make(Signal(1, 2, 0, 1, {Constant(1)}, kInf)), {"signals[1].", "severity"}));
  BOOST_TEST(ThrowsWith(make(Signal(1, 2, 0, 1, {Constant(1)}), 0.0), {"sample_period"}));
  BOOST_TEST(ThrowsWith(make(Signal(1, 2, 0, 1, {Constant(1)}), -1e-3), {"sample_period"}));
  try {
    make(Signal(0, 2, 0, 1, {Constant(1)}))();
    BOOST_FAIL("robot 0 was accepted");
  } catch (const concord::InputError& e) {
    BOOST_TEST(std::string(e.what()) == "FaultModel: signals[1].robot: must be >= 1 (the leader 0 is fault-free), got 0");
    BOOST_TEST(e.field() == "signals[1].robot");
  }
  // Valid corner cases.
  BOOST_CHECK_NO_THROW(make(Signal(1, 0, 3, 3, {}))());            // a point window, no terms
  BOOST_CHECK_NO_THROW(make(Signal(9, 2, 0, kInf, {Noise(0, 0)}))());  // permanent, sigma = 0
}

BOOST_AUTO_TEST_CASE(default_model_is_empty) {
  FaultModel m;
  BOOST_TEST(m.Discontinuities(0, 100).empty());
  m.BeginSegment(0, 1);
  double x[4] = {1, 2, 3, 4};
  m.AddTo(1, 0.5, x);
  BOOST_TEST(x[2] == 3.0);
}
