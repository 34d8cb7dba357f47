#include "solvers/verified/rational.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "solvers/common/errors.h"

namespace concord::verified {

namespace {

using Integer = boost::multiprecision::mpz_int;

[[noreturn]] void NotDecimal(std::string_view text, const char* why) {
  throw InputError("decimal", std::string(text), std::string("not a decimal literal: ") + why);
}

Integer PowerOfTen(unsigned k) { return boost::multiprecision::pow(Integer(10), k); }

// The exponent of "e-12" and similar; bounded so that 10^k stays a reasonable integer.
long ParseExponent(std::string_view text, std::string_view e) {
  long k = 0;
  const char* first = e.data();
  if (!e.empty() && e.front() == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, e.data() + e.size(), k);
  if (ec != std::errc() || ptr != e.data() + e.size() || first == e.data() + e.size()) NotDecimal(text, "bad exponent");
  if (k > 100000 || k < -100000) NotDecimal(text, "exponent beyond +-100000");
  return k;
}

}  // namespace

Rational ParseDecimal(std::string_view text) {
  std::string_view s = text;
  bool negative = false;
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) {
    negative = s.front() == '-';
    s.remove_prefix(1);
  }
  const std::size_t epos = s.find_first_of("eE");
  const std::string_view mantissa = s.substr(0, epos);
  long exponent = epos == std::string_view::npos ? 0 : ParseExponent(text, s.substr(epos + 1));
  std::string digits;
  bool seen_point = false;
  for (const char ch : mantissa) {
    if (ch == '.' && !seen_point) {
      seen_point = true;
    } else if (ch >= '0' && ch <= '9') {
      digits.push_back(ch);
      if (seen_point) --exponent;
    } else {
      NotDecimal(text, "unexpected character");
    }
  }
  if (digits.empty()) NotDecimal(text, "no digits");
  // GMP reads a leading 0 as octal.
  const std::size_t first = std::min(digits.find_first_not_of('0'), digits.size() - 1);
  Integer n(digits.substr(first));
  if (negative) n = -n;
  if (exponent >= 0) return Rational(n * PowerOfTen(static_cast<unsigned>(exponent)));
  return Rational(n, PowerOfTen(static_cast<unsigned>(-exponent)));
}

Rational ExactOf(double x) {
  if (!std::isfinite(x)) throw InputError("double", std::to_string(x), "a finite number (not inf or NaN)");
  return Rational(x);  // mpq_set_d: exact
}

std::string ShortestDecimal(double x) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  CONCORD_THROW_UNLESS(ec == std::errc(), "to_chars of a double");
  return std::string(buffer, ptr);
}

Rational DecimalOf(double x) {
  if (!std::isfinite(x)) throw InputError("double", std::to_string(x), "a finite number (not inf or NaN)");
  return ParseDecimal(ShortestDecimal(x));
}

double ToDouble(const Rational& q) { return q.convert_to<double>(); }

RationalMatrix::RationalMatrix(int rows, int cols)
    : rows_(rows), cols_(cols), v_(static_cast<std::size_t>(rows) * cols, Rational(0)) {}

RationalMatrix RationalMatrix::Identity(int n) {
  RationalMatrix m(n, n);
  for (int i = 0; i < n; ++i) m(i, i) = 1;
  return m;
}

RationalMatrix RationalMatrix::Exact(const Eigen::MatrixXd& m) {
  RationalMatrix r(static_cast<int>(m.rows()), static_cast<int>(m.cols()));
  for (int i = 0; i < r.rows_; ++i)
    for (int j = 0; j < r.cols_; ++j) r(i, j) = ExactOf(m(i, j));
  return r;
}

RationalMatrix RationalMatrix::Decimal(const Eigen::MatrixXd& m) {
  RationalMatrix r(static_cast<int>(m.rows()), static_cast<int>(m.cols()));
  for (int i = 0; i < r.rows_; ++i)
    for (int j = 0; j < r.cols_; ++j) r(i, j) = DecimalOf(m(i, j));
  return r;
}

RationalMatrix RationalMatrix::FromStrings(const std::vector<std::vector<std::string>>& rows) {
  const int n = static_cast<int>(rows.size());
  const int c = n == 0 ? 0 : static_cast<int>(rows.front().size());
  RationalMatrix r(n, c);
  for (int i = 0; i < n; ++i) {
    if (static_cast<int>(rows[i].size()) != c)
      throw DimensionError("RationalMatrix::FromStrings", "rows", "M", n, static_cast<long>(rows[i].size()), n, c);
    for (int j = 0; j < c; ++j) r(i, j) = ParseDecimal(rows[i][j]);
  }
  return r;
}

RationalMatrix RationalMatrix::Transpose() const {
  RationalMatrix t(cols_, rows_);
  for (int i = 0; i < rows_; ++i)
    for (int j = 0; j < cols_; ++j) t(j, i) = (*this)(i, j);
  return t;
}

RationalMatrix RationalMatrix::SymmetricPart() const {
  if (rows_ != cols_) throw DimensionError("RationalMatrix::SymmetricPart", "M", "M", rows_, cols_, "a square matrix");
  RationalMatrix s(rows_, cols_);
  for (int i = 0; i < rows_; ++i)
    for (int j = 0; j < cols_; ++j) s(i, j) = ((*this)(i, j) + (*this)(j, i)) / 2;
  return s;
}

bool RationalMatrix::IsSymmetric() const {
  if (rows_ != cols_) return false;
  for (int i = 0; i < rows_; ++i)
    for (int j = i + 1; j < cols_; ++j)
      if ((*this)(i, j) != (*this)(j, i)) return false;
  return true;
}

Eigen::MatrixXd RationalMatrix::ToDouble() const {
  Eigen::MatrixXd m(rows_, cols_);
  for (int i = 0; i < rows_; ++i)
    for (int j = 0; j < cols_; ++j) m(i, j) = verified::ToDouble((*this)(i, j));
  return m;
}

namespace {

void SameSize(const RationalMatrix& a, const RationalMatrix& b, const char* op) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    throw DimensionError(std::string("RationalMatrix ") + op, "b", "b", b.rows(), b.cols(), a.rows(), a.cols());
}

}  // namespace

RationalMatrix operator+(const RationalMatrix& a, const RationalMatrix& b) {
  SameSize(a, b, "+");
  RationalMatrix r = a;
  for (std::size_t k = 0; k < r.v_.size(); ++k) r.v_[k] += b.v_[k];
  return r;
}

RationalMatrix operator-(const RationalMatrix& a, const RationalMatrix& b) {
  SameSize(a, b, "-");
  RationalMatrix r = a;
  for (std::size_t k = 0; k < r.v_.size(); ++k) r.v_[k] -= b.v_[k];
  return r;
}

RationalMatrix operator*(const RationalMatrix& a, const RationalMatrix& b) {
  if (a.cols() != b.rows())
    throw DimensionError("RationalMatrix *", "b", "b", b.rows(), b.cols(), a.cols(), -1);
  RationalMatrix r(a.rows(), b.cols());
  for (int i = 0; i < a.rows(); ++i)
    for (int k = 0; k < a.cols(); ++k) {
      if (a(i, k).is_zero()) continue;  // the matrices of the model are sparse
      for (int j = 0; j < b.cols(); ++j)
        if (!b(k, j).is_zero()) r(i, j) += a(i, k) * b(k, j);
    }
  return r;
}

RationalMatrix operator*(const Rational& s, const RationalMatrix& a) {
  RationalMatrix r = a;
  for (auto& x : r.v_) x *= s;
  return r;
}

}  // namespace concord::verified
