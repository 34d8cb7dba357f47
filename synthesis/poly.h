// Polynomials of degree <= 2 in the NLP variables, and matrices of them: the matrix inequalities
// of synthesis are assembled symbolically, so their Jacobians and Hessians are exact by
// construction (each entry is c + a^T x + sum w x_i x_j).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "solvers/nlp/nlp.h"

namespace concord::synthesis {

struct Poly {
  double c = 0.0;
  std::map<int, double> lin;                 // x_j -> coefficient
  std::map<std::pair<int, int>, double> quad;  // (i <= j) -> w of w x_i x_j

  static Poly Constant(double v) { return Poly{v, {}, {}}; }
  static Poly Variable(int j, double w = 1.0);
  int Degree() const { return !quad.empty() ? 2 : (!lin.empty() ? 1 : 0); }
  Poly& operator+=(const Poly& o);
  Poly& operator*=(double s);
  double Value(const Eigen::VectorXd& x) const;
};
Poly operator+(Poly a, const Poly& b);
Poly operator-(Poly a, const Poly& b);
Poly operator*(double s, Poly a);
// Product of two polynomials of degree <= 1 (InternalError otherwise).
Poly Multiply(const Poly& a, const Poly& b);

using PolyMatrix = std::vector<std::vector<Poly>>;  // row-major

PolyMatrix Zeros(int rows, int cols);
PolyMatrix FromConstant(const Eigen::MatrixXd& M);
PolyMatrix Add(const PolyMatrix& a, const PolyMatrix& b, double sb = 1.0);  // a + sb b
PolyMatrix Scale(const PolyMatrix& a, double s);
PolyMatrix Transpose(const PolyMatrix& a);
PolyMatrix MulConstLeft(const Eigen::MatrixXd& C, const PolyMatrix& a);    // C a
PolyMatrix MulConstRight(const PolyMatrix& a, const Eigen::MatrixXd& C);   // a C
PolyMatrix Multiply(const PolyMatrix& a, const PolyMatrix& b);            // both of degree <= 1
Eigen::MatrixXd Value(const PolyMatrix& a, const Eigen::VectorXd& x);

// A symmetric matrix variable from vech variables: M(i, j) = M(j, i) = x[first + k(i, j)].
PolyMatrix SymmetricVariable(int n, int first);
// A lower-triangular matrix variable (vech order, row by row).
PolyMatrix LowerTriangularVariable(int n, int first);
int VechSize(int n);
int VechIndex(int i, int j);  // i >= j

// Equality/inequality rows lower <= p_k(x) <= upper, one per polynomial, with exact Jacobian and
// Hessian.
std::shared_ptr<const nlp::ConstraintBlock> MakePolyConstraint(std::string name, std::vector<Poly> rows,
                                                               Eigen::VectorXd lower, Eigen::VectorXd upper);
std::shared_ptr<const nlp::CostTerm> MakePolyCost(std::string name, Poly p);

// The lower triangle of a symmetric matrix of polynomials, row by row (vech order).
std::vector<Poly> Vech(const PolyMatrix& a);

}  // namespace concord::synthesis
