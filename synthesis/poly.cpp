#include "synthesis/poly.h"

#include "solvers/common/errors.h"

namespace concord::synthesis {

Poly Poly::Variable(int j, double w) {
  Poly p;
  p.lin[j] = w;
  return p;
}

Poly& Poly::operator+=(const Poly& o) {
  c += o.c;
  for (const auto& [j, w] : o.lin) lin[j] += w;
  for (const auto& [ij, w] : o.quad) quad[ij] += w;
  return *this;
}

Poly& Poly::operator*=(double s) {
  c *= s;
  for (auto& [j, w] : lin) w *= s;
  for (auto& [ij, w] : quad) w *= s;
  return *this;
}

double Poly::Value(const Eigen::VectorXd& x) const {
  double v = c;
  for (const auto& [j, w] : lin) v += w * x(j);
  for (const auto& [ij, w] : quad) v += w * x(ij.first) * x(ij.second);
  return v;
}

Poly operator+(Poly a, const Poly& b) { return a += b; }
Poly operator-(Poly a, const Poly& b) {
  Poly nb = b;
  nb *= -1.0;
  return a += nb;
}
Poly operator*(double s, Poly a) { return a *= s; }

Poly Multiply(const Poly& a, const Poly& b) {
  // The formulations multiply affine entries only (products of degree 2 at most).
  CONCORD_THROW_UNLESS(a.Degree() <= 1 && b.Degree() <= 1, "Multiply: degree above 2");
  Poly p;
  p.c = a.c * b.c;
  for (const auto& [j, w] : a.lin) p.lin[j] += w * b.c;
  for (const auto& [j, w] : b.lin) p.lin[j] += w * a.c;
  for (const auto& [i, wi] : a.lin)
    for (const auto& [j, wj] : b.lin) p.quad[{std::min(i, j), std::max(i, j)}] += wi * wj;
  return p;
}

PolyMatrix Zeros(int rows, int cols) { return PolyMatrix(rows, std::vector<Poly>(cols)); }

PolyMatrix FromConstant(const Eigen::MatrixXd& M) {
  PolyMatrix a = Zeros(static_cast<int>(M.rows()), static_cast<int>(M.cols()));
  for (int i = 0; i < M.rows(); ++i)
    for (int j = 0; j < M.cols(); ++j) a[i][j].c = M(i, j);
  return a;
}

PolyMatrix Add(const PolyMatrix& a, const PolyMatrix& b, double sb) {
  PolyMatrix r = a;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < a[i].size(); ++j) r[i][j] += sb * b[i][j];
  return r;
}

PolyMatrix Scale(const PolyMatrix& a, double s) {
  PolyMatrix r = a;
  for (auto& row : r)
    for (auto& p : row) p *= s;
  return r;
}

PolyMatrix Transpose(const PolyMatrix& a) {
  if (a.empty()) return a;
  PolyMatrix r = Zeros(static_cast<int>(a[0].size()), static_cast<int>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < a[i].size(); ++j) r[j][i] = a[i][j];
  return r;
}

PolyMatrix MulConstLeft(const Eigen::MatrixXd& C, const PolyMatrix& a) {
  const int cols = a.empty() ? 0 : static_cast<int>(a[0].size());
  PolyMatrix r = Zeros(static_cast<int>(C.rows()), cols);
  for (int i = 0; i < C.rows(); ++i)
    for (int k = 0; k < C.cols(); ++k)
      if (C(i, k) != 0.0)
        for (int j = 0; j < cols; ++j) r[i][j] += C(i, k) * a[k][j];
  return r;
}

PolyMatrix MulConstRight(const PolyMatrix& a, const Eigen::MatrixXd& C) {
  return Transpose(MulConstLeft(C.transpose(), Transpose(a)));
}

PolyMatrix Multiply(const PolyMatrix& a, const PolyMatrix& b) {
  const int rows = static_cast<int>(a.size());
  const int inner = static_cast<int>(b.size());
  const int cols = inner == 0 ? 0 : static_cast<int>(b[0].size());
  PolyMatrix r = Zeros(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int k = 0; k < inner; ++k)
      for (int j = 0; j < cols; ++j) r[i][j] += Multiply(a[i][k], b[k][j]);
  return r;
}

Eigen::MatrixXd Value(const PolyMatrix& a, const Eigen::VectorXd& x) {
  const int cols = a.empty() ? 0 : static_cast<int>(a[0].size());
  Eigen::MatrixXd M(a.size(), cols);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int j = 0; j < cols; ++j) M(i, j) = a[i][j].Value(x);
  return M;
}

int VechSize(int n) { return n * (n + 1) / 2; }
int VechIndex(int i, int j) { return i * (i + 1) / 2 + j; }

PolyMatrix SymmetricVariable(int n, int first) {
  PolyMatrix a = Zeros(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) a[i][j] = a[j][i] = Poly::Variable(first + VechIndex(i, j));
  return a;
}

PolyMatrix LowerTriangularVariable(int n, int first) {
  PolyMatrix a = Zeros(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) a[i][j] = Poly::Variable(first + VechIndex(i, j));
  return a;
}

std::vector<Poly> Vech(const PolyMatrix& a) {
  std::vector<Poly> v;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j <= i; ++j) v.push_back(a[i][j]);
  return v;
}

namespace {

// Jacobian and Hessian pattern of a list of polynomials, and their evaluation.
class PolyConstraint final : public nlp::ConstraintBlock {
 public:
  PolyConstraint(std::string name, std::vector<Poly> rows, Eigen::VectorXd lower, Eigen::VectorXd upper)
      : nlp::ConstraintBlock(std::move(name), std::move(lower), std::move(upper)), rows_(std::move(rows)) {
    std::map<std::pair<int, int>, int> jac, hess;
    for (int k = 0; k < static_cast<int>(rows_.size()); ++k) {
      const Poly& p = rows_[k];
      for (const auto& [j, w] : p.lin) jac.emplace(std::make_pair(k, j), 0);
      for (const auto& [ij, w] : p.quad) {
        jac.emplace(std::make_pair(k, ij.first), 0);
        jac.emplace(std::make_pair(k, ij.second), 0);
        hess.emplace(std::make_pair(ij.second, ij.first), 0);  // lower triangle (row >= col)
      }
    }
    for (auto& [rc, slot] : jac) {
      slot = static_cast<int>(jac_pattern_.size());
      jac_pattern_.push_back({rc.first, rc.second});
    }
    for (auto& [rc, slot] : hess) {
      slot = static_cast<int>(hess_pattern_.size());
      hess_pattern_.push_back({rc.first, rc.second});
    }
    // Precomputed contributions: value slot += coef * x[var] (var < 0: coef alone).
    for (int k = 0; k < static_cast<int>(rows_.size()); ++k) {
      const Poly& p = rows_[k];
      for (const auto& [j, w] : p.lin) jac_terms_.push_back({jac.at({k, j}), -1, w});
      for (const auto& [ij, w] : p.quad) {
        const auto [i, j] = ij;
        if (i == j) {
          jac_terms_.push_back({jac.at({k, i}), i, 2.0 * w});
        } else {
          jac_terms_.push_back({jac.at({k, i}), j, w});
          jac_terms_.push_back({jac.at({k, j}), i, w});
        }
        hess_terms_.push_back({hess.at({j, i}), k, i == j ? 2.0 * w : w});
      }
    }
  }

  void Evaluate(const nlp::ConstVectorRef& x, nlp::VectorRef g) const override {
    for (int k = 0; k < static_cast<int>(rows_.size()); ++k) {
      const Poly& p = rows_[k];
      double v = p.c;
      for (const auto& [j, w] : p.lin) v += w * x(j);
      for (const auto& [ij, w] : p.quad) v += w * x(ij.first) * x(ij.second);
      g(k) = v;
    }
  }
  nlp::Pattern JacobianPattern() const override { return jac_pattern_; }
  void Jacobian(const nlp::ConstVectorRef& x, double* values) const override {
    std::fill(values, values + jac_pattern_.size(), 0.0);
    for (const auto& t : jac_terms_) values[t.slot] += t.var < 0 ? t.coef : t.coef * x(t.var);
  }
  bool HasHessian() const override { return true; }
  nlp::Pattern HessianPattern() const override { return hess_pattern_; }
  void Hessian(const nlp::ConstVectorRef& x, const nlp::ConstVectorRef& lambda, double* values) const override {
    std::fill(values, values + hess_pattern_.size(), 0.0);
    for (const auto& t : hess_terms_) values[t.slot] += t.coef * lambda(t.var);
  }

 private:
  struct Term {
    int slot, var;
    double coef;
  };
  std::vector<Poly> rows_;
  nlp::Pattern jac_pattern_, hess_pattern_;
  std::vector<Term> jac_terms_, hess_terms_;  // hess_terms_.var is the row k (for lambda_k)
};

class PolyCost final : public nlp::CostTerm {
 public:
  PolyCost(std::string name, Poly p) : nlp::CostTerm(std::move(name)), p_(std::move(p)) {
    std::map<std::pair<int, int>, int> hess;
    for (const auto& [ij, w] : p_.quad) hess.emplace(std::make_pair(ij.second, ij.first), 0);
    for (auto& [rc, slot] : hess) {
      slot = static_cast<int>(pattern_.size());
      pattern_.push_back({rc.first, rc.second});
    }
    for (const auto& [ij, w] : p_.quad)
      slots_.push_back({hess.at({ij.second, ij.first}), ij.first == ij.second ? 2.0 * w : w});
  }
  double Value(const nlp::ConstVectorRef& x) const override { return p_.Value(x); }
  void Gradient(const nlp::ConstVectorRef& x, nlp::VectorRef grad) const override {
    for (const auto& [j, w] : p_.lin) grad(j) += w;
    for (const auto& [ij, w] : p_.quad) {
      if (ij.first == ij.second) {
        grad(ij.first) += 2.0 * w * x(ij.first);
      } else {
        grad(ij.first) += w * x(ij.second);
        grad(ij.second) += w * x(ij.first);
      }
    }
  }
  bool HasHessian() const override { return true; }
  nlp::Pattern HessianPattern() const override { return pattern_; }
  void Hessian(const nlp::ConstVectorRef& x, double* values) const override {
    std::fill(values, values + pattern_.size(), 0.0);
    for (const auto& [slot, w] : slots_) values[slot] += w;
  }

 private:
  Poly p_;
  nlp::Pattern pattern_;
  std::vector<std::pair<int, double>> slots_;
};

}  // namespace

std::shared_ptr<const nlp::ConstraintBlock> MakePolyConstraint(std::string name, std::vector<Poly> rows,
                                                               Eigen::VectorXd lower, Eigen::VectorXd upper) {
  return std::make_shared<PolyConstraint>(std::move(name), std::move(rows), std::move(lower), std::move(upper));
}

std::shared_ptr<const nlp::CostTerm> MakePolyCost(std::string name, Poly p) {
  return std::make_shared<PolyCost>(std::move(name), std::move(p));
}

}  // namespace concord::synthesis
