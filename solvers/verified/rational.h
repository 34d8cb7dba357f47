// Exact rational numbers and matrices (GMP through Boost.Multiprecision) for proofs of
// definiteness: a matrix formed from the decimal input the model means, not from rounded doubles.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <boost/multiprecision/gmp.hpp>
#include <Eigen/Dense>

namespace concord::verified {

using Rational = boost::multiprecision::mpq_rational;

// "-0.0338", "5", "1.5e-3", "+2E4": the exact value of a decimal literal. Throws InputError
// (source "decimal", the text) for anything else.
Rational ParseDecimal(std::string_view text);

// The exact binary value of a finite double (InputError for inf and NaN).
Rational ExactOf(double x);

// The decimal the double was read from: the shortest decimal that rounds to x (std::to_chars).
// A literal of at most 15 significant digits reads back as itself (DBL_DIG), so for every input
// file concord reads this is the number as written; the conversion is not a rounding of x.
Rational DecimalOf(double x);
std::string ShortestDecimal(double x);

// A double near q (for margins and messages; never used in a decision).
double ToDouble(const Rational& q);

// A dense matrix of rationals, row-major.
class RationalMatrix {
 public:
  RationalMatrix() = default;
  RationalMatrix(int rows, int cols);
  static RationalMatrix Identity(int n);
  // Every entry exactly as stored in the double (ExactOf) or as the decimal it was read from
  // (DecimalOf).
  static RationalMatrix Exact(const Eigen::MatrixXd& m);
  static RationalMatrix Decimal(const Eigen::MatrixXd& m);
  // Rows of decimal literals (ParseDecimal); every row as long as the first.
  static RationalMatrix FromStrings(const std::vector<std::vector<std::string>>& rows);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  Rational& operator()(int i, int j) { return v_[static_cast<std::size_t>(i) * cols_ + j]; }
  const Rational& operator()(int i, int j) const { return v_[static_cast<std::size_t>(i) * cols_ + j]; }

  RationalMatrix Transpose() const;
  RationalMatrix SymmetricPart() const;  // (M + Mᵀ) / 2, square only
  bool IsSymmetric() const;
  Eigen::MatrixXd ToDouble() const;

  friend RationalMatrix operator+(const RationalMatrix& a, const RationalMatrix& b);
  friend RationalMatrix operator-(const RationalMatrix& a, const RationalMatrix& b);
  friend RationalMatrix operator*(const RationalMatrix& a, const RationalMatrix& b);
  friend RationalMatrix operator*(const Rational& s, const RationalMatrix& a);

 private:
  int rows_ = 0, cols_ = 0;
  std::vector<Rational> v_;
};

}  // namespace concord::verified
