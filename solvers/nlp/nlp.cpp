// The stacked problem: validation, pattern merging, evaluation, and the helper pieces.
#include "solvers/nlp/nlp.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "solvers/common/errors.h"

namespace concord::nlp {

namespace {

constexpr const char* kSource = "nlp::Problem";

// A piece built wrong by the caller.
[[noreturn]] void Fail(const std::string& what) { throw InputError(kSource, "", what); }

// A piece's vector or matrix of the wrong size.
[[noreturn]] void FailSize(const std::string& piece, const std::string& matrix, Eigen::Index rows,
                           Eigen::Index cols, Eigen::Index expected_rows, Eigen::Index expected_cols) {
  throw DimensionError(kSource, piece, matrix, rows, cols, expected_rows, expected_cols);
}

void CheckBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                 const std::string& piece) {
  if (lower.size() != upper.size()) FailSize(piece, "upper", upper.size(), 1, lower.size(), 1);
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    const double lo = lower[i], up = upper[i];
    // NaN fails every comparison, so these also refuse NaN bounds.
    if (!(lo <= up) || lo == kInfinity || up == -kInfinity) {
      Fail(piece + ": bounds of entry " + std::to_string(i) + " must satisfy lower <= upper with " +
           "lower < +inf and upper > -inf, got [" + std::to_string(lo) + ", " +
           std::to_string(up) + "]");
    }
  }
}

void CheckPattern(const Pattern& pattern, int rows, int cols, const std::string& what) {
  for (std::size_t k = 0; k < pattern.size(); ++k) {
    const Entry& e = pattern[k];
    if (e.row < 0 || e.row >= rows || e.col < 0 || e.col >= cols) {
      Fail(what + " entry " + std::to_string(k) + " (" + std::to_string(e.row) + ", " +
           std::to_string(e.col) + ") is outside " + std::to_string(rows) + " x " +
           std::to_string(cols));
    }
  }
}

class FunctionConstraint final : public ConstraintBlock {
 public:
  FunctionConstraint(std::string name, Eigen::VectorXd lower, Eigen::VectorXd upper,
                     ConstraintFunctions f)
      : ConstraintBlock(std::move(name), std::move(lower), std::move(upper)), f_(std::move(f)) {
    if (!f_.value || !f_.jacobian) Fail("constraint '" + Name() + "' needs value and jacobian");
  }
  void Evaluate(const ConstVectorRef& x, VectorRef g) const override { f_.value(x, g); }
  Pattern JacobianPattern() const override { return f_.jacobian_pattern; }
  void Jacobian(const ConstVectorRef& x, double* values) const override { f_.jacobian(x, values); }
  bool HasHessian() const override { return static_cast<bool>(f_.hessian); }
  Pattern HessianPattern() const override { return f_.hessian_pattern; }
  void Hessian(const ConstVectorRef& x, const ConstVectorRef& lambda,
               double* values) const override {
    f_.hessian(x, lambda, values);
  }

 private:
  ConstraintFunctions f_;
};

class FunctionCost final : public CostTerm {
 public:
  FunctionCost(std::string name, CostFunctions f) : CostTerm(std::move(name)), f_(std::move(f)) {
    if (!f_.value || !f_.gradient) Fail("cost '" + Name() + "' needs value and gradient");
  }
  double Value(const ConstVectorRef& x) const override { return f_.value(x); }
  void Gradient(const ConstVectorRef& x, VectorRef grad) const override { f_.gradient(x, grad); }
  bool HasHessian() const override { return static_cast<bool>(f_.hessian); }
  Pattern HessianPattern() const override { return f_.hessian_pattern; }
  void Hessian(const ConstVectorRef& x, double* values) const override { f_.hessian(x, values); }

 private:
  CostFunctions f_;
};

// Evaluators of the fixed-size helpers refuse an x too short for them (a problem built wrong).
void RequireSize(const ConstVectorRef& x, Eigen::Index needed, const std::string& piece) {
  if (x.size() < needed)
    throw DimensionError(kSource, piece, "x", x.size(), 1, "at least " + std::to_string(needed) + " x 1");
}

class LinearConstraint final : public ConstraintBlock {
 public:
  LinearConstraint(std::string name, const Eigen::SparseMatrix<double>& a, Eigen::VectorXd lower,
                   Eigen::VectorXd upper)
      : ConstraintBlock(std::move(name), std::move(lower), std::move(upper)), a_(a) {
    if (a_.rows() != Size()) FailSize("linear constraint '" + Name() + "'", "A", a_.rows(), a_.cols(), Size(), -1);
    a_.makeCompressed();
    for (int k = 0; k < a_.outerSize(); ++k) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(a_, k); it; ++it) {
        pattern_.push_back({static_cast<int>(it.row()), static_cast<int>(it.col())});
        values_.push_back(it.value());
      }
    }
  }
  void Evaluate(const ConstVectorRef& x, VectorRef g) const override {
    RequireSize(x, a_.cols(), "linear constraint '" + Name() + "'");
    g = a_ * x.head(a_.cols());
  }
  Pattern JacobianPattern() const override { return pattern_; }
  void Jacobian(const ConstVectorRef& x, double* values) const override {
    std::copy(values_.begin(), values_.end(), values);
  }
  bool HasHessian() const override { return true; }  // exactly zero

 private:
  Eigen::SparseMatrix<double> a_;
  Pattern pattern_;
  std::vector<double> values_;
};

class QuadraticCost final : public CostTerm {
 public:
  QuadraticCost(std::string name, const Eigen::SparseMatrix<double>& q, Eigen::VectorXd c, double c0)
      : CostTerm(std::move(name)), c_(std::move(c)), c0_(c0) {
    // c sets the size: Q is c.size() x c.size().
    if (q.rows() != q.cols() || q.rows() != c_.size())
      FailSize("quadratic cost '" + Name() + "'", "Q", q.rows(), q.cols(), c_.size(), c_.size());
    // Keep the lower triangle and use it as the whole symmetric Q.
    q_lower_ = q.triangularView<Eigen::Lower>();
    q_lower_.makeCompressed();
    for (int k = 0; k < q_lower_.outerSize(); ++k) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(q_lower_, k); it; ++it) {
        pattern_.push_back({static_cast<int>(it.row()), static_cast<int>(it.col())});
        values_.push_back(it.value());
      }
    }
  }
  double Value(const ConstVectorRef& x) const override {
    RequireSize(x, c_.size(), "quadratic cost '" + Name() + "'");
    const auto y = x.head(c_.size());
    const Eigen::VectorXd qy = q_lower_.selfadjointView<Eigen::Lower>() * y;
    return 0.5 * y.dot(qy) + c_.dot(y) + c0_;
  }
  void Gradient(const ConstVectorRef& x, VectorRef grad) const override {
    RequireSize(x, c_.size(), "quadratic cost '" + Name() + "'");
    grad.head(c_.size()) = q_lower_.selfadjointView<Eigen::Lower>() * x.head(c_.size()) + c_;
  }
  bool HasHessian() const override { return true; }
  Pattern HessianPattern() const override { return pattern_; }
  void Hessian(const ConstVectorRef& x, double* values) const override {
    std::copy(values_.begin(), values_.end(), values);
  }

 private:
  Eigen::SparseMatrix<double> q_lower_;
  Eigen::VectorXd c_;
  double c0_;
  Pattern pattern_;
  std::vector<double> values_;
};

}  // namespace

Pattern DensePattern(int rows, int col_begin, int cols) {
  Pattern p;
  p.reserve(static_cast<std::size_t>(rows) * cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) p.push_back({r, col_begin + c});
  }
  return p;
}

Pattern LowerTrianglePattern(int begin, int size) {
  Pattern p;
  for (int r = 0; r < size; ++r) {
    for (int c = 0; c <= r; ++c) p.push_back({begin + r, begin + c});
  }
  return p;
}

ConstraintBlock::ConstraintBlock(std::string name, Eigen::VectorXd lower, Eigen::VectorXd upper)
    : name_(std::move(name)), lower_(std::move(lower)), upper_(std::move(upper)) {
  if (lower_.size() != upper_.size()) FailSize("constraint '" + name_ + "'", "upper", upper_.size(), 1, lower_.size(), 1);
}

std::shared_ptr<const ConstraintBlock> MakeConstraint(std::string name, Eigen::VectorXd lower,
                                                      Eigen::VectorXd upper,
                                                      ConstraintFunctions functions) {
  return std::make_shared<FunctionConstraint>(std::move(name), std::move(lower), std::move(upper),
                                              std::move(functions));
}

std::shared_ptr<const CostTerm> MakeCost(std::string name, CostFunctions functions) {
  return std::make_shared<FunctionCost>(std::move(name), std::move(functions));
}

std::shared_ptr<const ConstraintBlock> MakeLinearConstraint(std::string name,
                                                            const Eigen::SparseMatrix<double>& a,
                                                            Eigen::VectorXd lower,
                                                            Eigen::VectorXd upper) {
  return std::make_shared<LinearConstraint>(std::move(name), a, std::move(lower),
                                            std::move(upper));
}

std::shared_ptr<const CostTerm> MakeQuadraticCost(std::string name,
                                                  const Eigen::SparseMatrix<double>& q,
                                                  Eigen::VectorXd c, double c0) {
  return std::make_shared<QuadraticCost>(std::move(name), q, std::move(c), c0);
}

// ---- Problem: building ----

VariableRange Problem::AddVariables(const std::string& name, int size, double lower, double upper,
                                    double initial) {
  if (size <= 0) Fail("variable block '" + name + "': size must be > 0");
  return AddVariables(name, Eigen::VectorXd::Constant(size, lower),
                      Eigen::VectorXd::Constant(size, upper),
                      Eigen::VectorXd::Constant(size, initial));
}

VariableRange Problem::AddVariables(const std::string& name, Eigen::VectorXd lower,
                                    Eigen::VectorXd upper, Eigen::VectorXd initial) {
  const std::string piece = "variable block '" + name + "'";
  if (name.empty()) Fail("a variable block needs a name");
  for (const auto& v : variables_) {
    if (v.name == name) Fail(piece + " is defined twice");
  }
  if (lower.size() == 0) Fail(piece + ": size must be > 0");
  CheckBounds(lower, upper, piece);
  if (initial.size() != lower.size()) FailSize(piece, "initial", initial.size(), 1, lower.size(), 1);
  if (!initial.allFinite()) Fail(piece + ": initial values must be finite");

  VariableBlock block;
  block.name = name;
  block.range = {NumVariables(), static_cast<int>(lower.size())};
  block.lower = std::move(lower);
  block.upper = std::move(upper);
  block.initial = std::move(initial);

  const int n = NumVariables() + block.range.size;
  x_lower_.conservativeResize(n);
  x_upper_.conservativeResize(n);
  x_initial_.conservativeResize(n);
  x_lower_.tail(block.range.size) = block.lower;
  x_upper_.tail(block.range.size) = block.upper;
  x_initial_.tail(block.range.size) = block.initial;
  variables_.push_back(std::move(block));
  return variables_.back().range;
}

std::vector<int> Problem::MergeHessianPattern(const Pattern& pattern, const std::string& piece) {
  CheckPattern(pattern, NumVariables(), NumVariables(), piece + " Hessian");
  std::vector<int> slots;
  slots.reserve(pattern.size());
  for (const Entry& e : pattern) {
    const Entry lower{std::max(e.row, e.col), std::min(e.row, e.col)};
    auto [it, inserted] =
        hess_index_.emplace(std::make_pair(lower.row, lower.col), static_cast<int>(hess_pattern_.size()));
    if (inserted) hess_pattern_.push_back(lower);
    slots.push_back(it->second);
  }
  return slots;
}

void Problem::AddConstraint(std::shared_ptr<const ConstraintBlock> block) {
  if (!block) Fail("null constraint block");
  const std::string piece = "constraint '" + block->Name() + "'";
  if (block->Name().empty()) Fail("a constraint block needs a name");
  for (const auto& c : constraints_) {
    if (c->Name() == block->Name()) Fail(piece + " is defined twice");
  }
  if (block->Size() == 0) Fail(piece + ": size must be > 0");
  CheckBounds(block->Lower(), block->Upper(), piece);

  const int offset = NumConstraints();
  const Pattern jac = block->JacobianPattern();
  CheckPattern(jac, block->Size(), NumVariables(), piece + " Jacobian");
  std::vector<int> jac_slots;
  jac_slots.reserve(jac.size());
  for (const Entry& e : jac) {
    auto [it, inserted] = jac_index_.emplace(std::make_pair(offset + e.row, e.col),
                                             static_cast<int>(jac_pattern_.size()));
    if (inserted) jac_pattern_.push_back({offset + e.row, e.col});
    jac_slots.push_back(it->second);
  }
  std::vector<int> hess_slots;
  if (block->HasHessian()) {
    hess_slots = MergeHessianPattern(block->HessianPattern(), piece);
  } else {
    has_hessian_ = false;
  }

  const int m = offset + block->Size();
  g_lower_.conservativeResize(m);
  g_upper_.conservativeResize(m);
  g_lower_.tail(block->Size()) = block->Lower();
  g_upper_.tail(block->Size()) = block->Upper();
  constraint_offsets_.push_back(offset);
  jac_slots_.push_back(std::move(jac_slots));
  con_hess_slots_.push_back(std::move(hess_slots));
  constraints_.push_back(std::move(block));
}

void Problem::AddCost(std::shared_ptr<const CostTerm> term) {
  if (!term) Fail("null cost term");
  const std::string piece = "cost '" + term->Name() + "'";
  if (term->Name().empty()) Fail("a cost term needs a name");
  std::vector<int> hess_slots;
  if (term->HasHessian()) {
    hess_slots = MergeHessianPattern(term->HessianPattern(), piece);
  } else {
    has_hessian_ = false;
  }
  cost_hess_slots_.push_back(std::move(hess_slots));
  costs_.push_back(std::move(term));
}

void Problem::SetInitialValues(const std::string& variable_block, const Eigen::VectorXd& values) {
  const VariableBlock& v = Variables(variable_block);
  const std::string piece = "variable block '" + variable_block + "'";
  if (values.size() != v.range.size) FailSize(piece, "initial", values.size(), 1, v.range.size, 1);
  if (!values.allFinite()) Fail(piece + ": initial values must be finite");
  x_initial_.segment(v.range.offset, v.range.size) = values;
  for (auto& b : variables_) {
    if (b.name == variable_block) b.initial = values;
  }
}

void Problem::SetInitialValues(const Eigen::VectorXd& x) {
  if (x.size() != NumVariables()) FailSize("", "x", x.size(), 1, NumVariables(), 1);
  if (!x.allFinite()) Fail("initial values must be finite");
  x_initial_ = x;
  for (auto& b : variables_) b.initial = x.segment(b.range.offset, b.range.size);
}

const VariableBlock& Problem::Variables(const std::string& name) const {
  for (const auto& v : variables_) {
    if (v.name == name) return v;
  }
  Fail("no variable block '" + name + "'");
}

int Problem::ConstraintOffset(const std::string& name) const {
  for (std::size_t b = 0; b < constraints_.size(); ++b) {
    if (constraints_[b]->Name() == name) return constraint_offsets_[b];
  }
  Fail("no constraint block '" + name + "'");
}

std::string Problem::DescribeVariable(int index) const {
  for (const auto& v : variables_) {
    if (index >= v.range.offset && index < v.range.offset + v.range.size) {
      return v.range.size == 1 ? v.name
                               : v.name + "[" + std::to_string(index - v.range.offset) + "]";
    }
  }
  return "x[" + std::to_string(index) + "]";
}

std::string Problem::DescribeConstraint(int row) const {
  for (std::size_t b = 0; b < constraints_.size(); ++b) {
    const int offset = constraint_offsets_[b];
    const int size = constraints_[b]->Size();
    if (row >= offset && row < offset + size) {
      return size == 1 ? constraints_[b]->Name()
                       : constraints_[b]->Name() + "[" + std::to_string(row - offset) + "]";
    }
  }
  return "g[" + std::to_string(row) + "]";
}

// ---- Problem: evaluation ----

double Problem::Cost(const ConstVectorRef& x) const {
  double f = 0.0;
  for (const auto& t : costs_) f += t->Value(x);
  return f;
}

void Problem::CostGradient(const ConstVectorRef& x, VectorRef grad) const {
  grad.setZero();
  Eigen::VectorXd term_grad(NumVariables());
  for (const auto& t : costs_) {
    term_grad.setZero();  // each term gets its own zeroed vector, so it may assign or add
    t->Gradient(x, term_grad);
    grad += term_grad;
  }
}

void Problem::Constraints(const ConstVectorRef& x, VectorRef g) const {
  for (std::size_t b = 0; b < constraints_.size(); ++b) {
    auto rows = g.segment(constraint_offsets_[b], constraints_[b]->Size());
    rows.setZero();
    constraints_[b]->Evaluate(x, rows);
  }
}

void Problem::Jacobian(const ConstVectorRef& x, double* values) const {
  std::fill(values, values + jac_pattern_.size(), 0.0);
  std::vector<double> local;
  for (std::size_t b = 0; b < constraints_.size(); ++b) {
    const auto& slots = jac_slots_[b];
    local.assign(slots.size(), 0.0);
    constraints_[b]->Jacobian(x, local.data());
    for (std::size_t k = 0; k < slots.size(); ++k) values[slots[k]] += local[k];
  }
}

Eigen::MatrixXd Problem::DenseJacobian(const ConstVectorRef& x) const {
  std::vector<double> values(jac_pattern_.size());
  Jacobian(x, values.data());
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(NumConstraints(), NumVariables());
  for (std::size_t k = 0; k < values.size(); ++k) j(jac_pattern_[k].row, jac_pattern_[k].col) += values[k];
  return j;
}

void Problem::LagrangianHessian(const ConstVectorRef& x, double sigma, const ConstVectorRef& lambda,
                                double* values) const {
  if (!has_hessian_) Fail("LagrangianHessian: some pieces provide no Hessian (HasHessian() is false)");
  std::fill(values, values + hess_pattern_.size(), 0.0);
  std::vector<double> local;
  if (sigma != 0.0) {
    for (std::size_t t = 0; t < costs_.size(); ++t) {
      const auto& slots = cost_hess_slots_[t];
      local.assign(slots.size(), 0.0);
      costs_[t]->Hessian(x, local.data());
      for (std::size_t k = 0; k < slots.size(); ++k) values[slots[k]] += sigma * local[k];
    }
  }
  for (std::size_t b = 0; b < constraints_.size(); ++b) {
    const auto& slots = con_hess_slots_[b];
    if (slots.empty()) continue;
    local.assign(slots.size(), 0.0);
    constraints_[b]->Hessian(x, lambda.segment(constraint_offsets_[b], constraints_[b]->Size()),
                             local.data());
    for (std::size_t k = 0; k < slots.size(); ++k) values[slots[k]] += local[k];
  }
}

Eigen::MatrixXd Problem::DenseLagrangianHessian(const ConstVectorRef& x, double sigma,
                                                const ConstVectorRef& lambda) const {
  std::vector<double> values(hess_pattern_.size());
  LagrangianHessian(x, sigma, lambda, values.data());
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(NumVariables(), NumVariables());
  for (std::size_t k = 0; k < values.size(); ++k) {
    const Entry& e = hess_pattern_[k];
    h(e.row, e.col) += values[k];
    if (e.row != e.col) h(e.col, e.row) += values[k];
  }
  return h;
}

Problem::Violation Problem::MaxViolation(const ConstVectorRef& x) const {
  Violation v;
  auto consider = [&v](double amount, const std::function<std::string()>& where) {
    if (!std::isfinite(amount)) amount = kInfinity;
    if (amount > v.value) {
      v.value = amount;
      v.where = where();
    }
  };
  if (x.size() != NumVariables()) return {kInfinity, "x has the wrong size"};
  for (int i = 0; i < NumVariables(); ++i) {
    const double amount =
        std::isfinite(x[i]) ? std::max({x_lower_[i] - x[i], x[i] - x_upper_[i], 0.0}) : kInfinity;
    consider(amount, [&] { return "bounds of " + DescribeVariable(i); });
  }
  if (!x.allFinite()) return v;  // g(x) is meaningless there
  Eigen::VectorXd g(NumConstraints());
  Constraints(x, g);
  for (int r = 0; r < NumConstraints(); ++r) {
    const double amount =
        std::isfinite(g[r]) ? std::max({g_lower_[r] - g[r], g[r] - g_upper_[r], 0.0}) : kInfinity;
    consider(amount, [&] { return DescribeConstraint(r); });
  }
  return v;
}

}  // namespace concord::nlp
