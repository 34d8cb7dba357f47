// WriteShortest must give exactly fmt's "{}" of a double (the form trajectory.csv had when it was
// written through fmt): the special values, the borders of the fixed notation, every digit count,
// and a few million random doubles of every magnitude and bit pattern.
#define BOOST_TEST_MODULE shortest_number
#include <boost/test/unit_test.hpp>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "studies/common/shortest_number.h"

using concord::kShortestMaxChars;
using concord::WriteShortest;

namespace {

// Empty when the two agree, else both forms.
std::string Mismatch(double v) {
  char buf[64];
  std::memset(buf, '#', sizeof buf);
  char* end = WriteShortest(v, buf);
  const std::string ours(buf, end), fmts = fmt::format(FMT_COMPILE("{}"), v);
  if (end - buf > kShortestMaxChars) return "too long: " + ours;
  return ours == fmts ? std::string() : ours + " (fmt: " + fmts + ")";
}

double FromBits(std::uint64_t b) {
  double v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

}  // namespace

BOOST_AUTO_TEST_CASE(special_values_and_borders) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (double v : {0.0, -0.0, 1.0, -1.0, 0.1, 0.5, 2.0, 10.0, 100.0, 49.800000000000004, 1.0009515969607496, inf,
                   -inf, nan, -nan, DBL_MAX, -DBL_MAX, DBL_MIN, DBL_TRUE_MIN, -DBL_TRUE_MIN, 5e-324, 1e-5, 1e-4,
                   9.9999e-5, 0.00012345678901234567, 1e15, 1e16, 9999999999999998.0, 1234567890123456.0,
                   12345678901234567.0, 1e100, 1e-100, 1.5e300, 1e-307, 123456789.0, 0.3, 1.0 / 3.0})
    BOOST_TEST(Mismatch(v) == "", "for " << fmt::format("{}", v));
  // Every power of ten, and its neighbours, across the range: each digit count and exponent size.
  for (int e = -323; e <= 308; ++e) {
    const double p = std::pow(10.0, e);
    for (double v : {p, std::nextafter(p, 0.0), std::nextafter(p, inf), 3.0 * p, -7.25 * p})
      BOOST_TEST(Mismatch(v) == "", "for 1e" << e);
  }
  // Integers of every length (the fixed notation without a point up to 16 digits).
  std::uint64_t k = 1;
  for (int d = 1; d <= 19; ++d, k *= 10) {
    for (std::uint64_t v : {k, k + 1, 2 * k - 1, 9 * k + (k - 1)})
      BOOST_TEST(Mismatch(static_cast<double>(v)) == "", "for " << v);
  }
}

BOOST_AUTO_TEST_CASE(random_doubles) {
  std::mt19937_64 g(20261216);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  int bad = 0;
  for (int k = 0; k < 2000000 && bad < 10; ++k) {
    // Every bit pattern (subnormals, NaNs, infinities included), and values of a trajectory's size.
    const double v = k % 2 ? FromBits(g()) : unit(g) * std::pow(10.0, exponent(g));
    const std::string m = Mismatch(v);
    if (!m.empty()) ++bad;
    BOOST_TEST(m == "");
  }
}
