// A smooth NLP built from pieces (variable blocks, constraint blocks, cost terms), in the manner
// of ifopt and Drake: the pieces are stacked (constraints) and summed (costs) into one problem
//   minimise  Σ f_t(x)   subject to  x_L <= x <= x_U,  g_L <= g(x) <= g_U,
// with exact first and, where every piece provides them, exact second derivatives. Sparse
// throughout: each piece declares its nonzero pattern once and fills values in that order.
// Nothing here knows what the variables mean.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace concord::nlp {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;
using VectorRef = Eigen::Ref<Eigen::VectorXd>;

// A structurally nonzero matrix entry.
struct Entry {
  int row = 0;
  int col = 0;
  friend bool operator==(const Entry&, const Entry&) = default;
};
using Pattern = std::vector<Entry>;

// Every (row, col_begin + j) for row < rows, j < cols: a dense Jacobian block.
Pattern DensePattern(int rows, int col_begin, int cols);
// The lower triangle (row >= col) of the square block of x[begin, begin + size): a dense Hessian.
Pattern LowerTrianglePattern(int begin, int size);

// Where a variable block sits in the stacked x.
struct VariableRange {
  int offset = 0;
  int size = 0;
  int operator[](int i) const { return offset + i; }
};

struct VariableBlock {
  std::string name;
  VariableRange range;
  Eigen::VectorXd lower, upper, initial;
};

// g(x) for a group of rows with bounds g_L <= g(x) <= g_U (an equality where g_L == g_U; ±kInfinity
// for a missing side). Evaluators see the whole x; column indices refer to the whole x.
class ConstraintBlock {
 public:
  ConstraintBlock(std::string name, Eigen::VectorXd lower, Eigen::VectorXd upper);
  virtual ~ConstraintBlock() = default;

  const std::string& Name() const { return name_; }
  int Size() const { return static_cast<int>(lower_.size()); }
  const Eigen::VectorXd& Lower() const { return lower_; }
  const Eigen::VectorXd& Upper() const { return upper_; }

  virtual void Evaluate(const ConstVectorRef& x, VectorRef g) const = 0;
  // Rows local to the block (0 .. Size()-1). Read once, when the block is added to a problem.
  virtual Pattern JacobianPattern() const = 0;
  // values[k] belongs to JacobianPattern()[k]; entries listed twice are summed.
  virtual void Jacobian(const ConstVectorRef& x, double* values) const = 0;

  // Hessian of Σ_k lambda_k g_k(x) (lambda has Size() entries). Pattern entries name elements of
  // the symmetric matrix, each at most once: (i, j) and (j, i) are the same element.
  virtual bool HasHessian() const { return false; }
  virtual Pattern HessianPattern() const { return {}; }
  virtual void Hessian(const ConstVectorRef& x, const ConstVectorRef& lambda, double* values) const {}

 private:
  std::string name_;
  Eigen::VectorXd lower_, upper_;
};

// One summand of the objective.
class CostTerm {
 public:
  explicit CostTerm(std::string name) : name_(std::move(name)) {}
  virtual ~CostTerm() = default;

  const std::string& Name() const { return name_; }

  virtual double Value(const ConstVectorRef& x) const = 0;
  // grad has the size of x and arrives zeroed.
  virtual void Gradient(const ConstVectorRef& x, VectorRef grad) const = 0;
  // As for ConstraintBlock: elements of the symmetric ∇²f, each at most once.
  virtual bool HasHessian() const { return false; }
  virtual Pattern HessianPattern() const { return {}; }
  virtual void Hessian(const ConstVectorRef& x, double* values) const {}

 private:
  std::string name_;
};

// Pieces from callables, for problems written inline. Leave hessian empty for no Hessian.
struct ConstraintFunctions {
  std::function<void(const ConstVectorRef& x, VectorRef g)> value;
  Pattern jacobian_pattern;
  std::function<void(const ConstVectorRef& x, double* values)> jacobian;
  Pattern hessian_pattern;
  std::function<void(const ConstVectorRef& x, const ConstVectorRef& lambda, double* values)> hessian;
};
std::shared_ptr<const ConstraintBlock> MakeConstraint(std::string name, Eigen::VectorXd lower,
                                                      Eigen::VectorXd upper,
                                                      ConstraintFunctions functions);

struct CostFunctions {
  std::function<double(const ConstVectorRef& x)> value;
  std::function<void(const ConstVectorRef& x, VectorRef grad)> gradient;
  Pattern hessian_pattern;
  std::function<void(const ConstVectorRef& x, double* values)> hessian;
};
std::shared_ptr<const CostTerm> MakeCost(std::string name, CostFunctions functions);

// lower <= A x <= upper; A has one column per variable of x (or fewer: the leading ones).
std::shared_ptr<const ConstraintBlock> MakeLinearConstraint(std::string name,
                                                            const Eigen::SparseMatrix<double>& a,
                                                            Eigen::VectorXd lower,
                                                            Eigen::VectorXd upper);
// ½ xᵀ Q x + cᵀ x + c0 (Q symmetric; only its lower triangle is read). Sizes as for A above.
std::shared_ptr<const CostTerm> MakeQuadraticCost(std::string name,
                                                  const Eigen::SparseMatrix<double>& q,
                                                  Eigen::VectorXd c, double c0 = 0.0);

// The stacked problem. Building it validates every piece (sizes, bounds, pattern indices) and
// throws InputError naming the piece (DimensionError for a vector or matrix of the wrong size);
// evaluation is const and thread-safe as long as the pieces' evaluators are.
class Problem {
 public:
  // Variables must be added before the pieces that use them.
  VariableRange AddVariables(const std::string& name, int size, double lower = -kInfinity,
                             double upper = kInfinity, double initial = 0.0);
  VariableRange AddVariables(const std::string& name, Eigen::VectorXd lower, Eigen::VectorXd upper,
                             Eigen::VectorXd initial);
  void AddConstraint(std::shared_ptr<const ConstraintBlock> block);
  void AddCost(std::shared_ptr<const CostTerm> term);
  void SetInitialValues(const std::string& variable_block, const Eigen::VectorXd& values);
  void SetInitialValues(const Eigen::VectorXd& x);

  int NumVariables() const { return static_cast<int>(x_lower_.size()); }
  int NumConstraints() const { return static_cast<int>(g_lower_.size()); }
  const VariableBlock& Variables(const std::string& name) const;  // throws if unknown
  const std::vector<VariableBlock>& VariableBlocks() const { return variables_; }
  // First row of a constraint block in g (throws if unknown).
  int ConstraintOffset(const std::string& name) const;
  const Eigen::VectorXd& VariableLower() const { return x_lower_; }
  const Eigen::VectorXd& VariableUpper() const { return x_upper_; }
  const Eigen::VectorXd& InitialValues() const { return x_initial_; }
  const Eigen::VectorXd& ConstraintLower() const { return g_lower_; }
  const Eigen::VectorXd& ConstraintUpper() const { return g_upper_; }
  std::string DescribeVariable(int index) const;      // "P[3]"
  std::string DescribeConstraint(int row) const;      // "lmi[2]"

  double Cost(const ConstVectorRef& x) const;
  void CostGradient(const ConstVectorRef& x, VectorRef grad) const;
  void Constraints(const ConstVectorRef& x, VectorRef g) const;
  // Unique entries with rows in g; values in this order.
  const Pattern& JacobianPattern() const { return jac_pattern_; }
  void Jacobian(const ConstVectorRef& x, double* values) const;
  Eigen::MatrixXd DenseJacobian(const ConstVectorRef& x) const;

  // True when every cost term and constraint block provides its Hessian.
  bool HasHessian() const { return has_hessian_; }
  // Unique lower-triangle entries (row >= col) of ∇²(sigma f + λᵀ g).
  const Pattern& HessianPattern() const { return hess_pattern_; }
  void LagrangianHessian(const ConstVectorRef& x, double sigma, const ConstVectorRef& lambda,
                         double* values) const;
  Eigen::MatrixXd DenseLagrangianHessian(const ConstVectorRef& x, double sigma,
                                         const ConstVectorRef& lambda) const;  // full, symmetric

  // Largest absolute violation of x_L <= x <= x_U and g_L <= g(x) <= g_U (+inf when x or g(x)
  // is not finite), and where it is.
  struct Violation {
    double value = 0.0;
    std::string where;
  };
  Violation MaxViolation(const ConstVectorRef& x) const;

  const std::vector<std::shared_ptr<const ConstraintBlock>>& ConstraintBlocks() const {
    return constraints_;
  }
  const std::vector<std::shared_ptr<const CostTerm>>& CostTerms() const { return costs_; }

 private:
  // Maps a piece's pattern onto the problem's unique entries.
  std::vector<int> MergeHessianPattern(const Pattern& pattern, const std::string& piece);

  std::vector<VariableBlock> variables_;
  Eigen::VectorXd x_lower_, x_upper_, x_initial_;

  std::vector<std::shared_ptr<const ConstraintBlock>> constraints_;
  std::vector<int> constraint_offsets_;
  std::vector<std::vector<int>> jac_slots_;      // per block: pattern entry -> jac_pattern_ slot
  std::vector<std::vector<int>> con_hess_slots_; // per block: pattern entry -> hess_pattern_ slot
  Eigen::VectorXd g_lower_, g_upper_;
  Pattern jac_pattern_;
  std::map<std::pair<int, int>, int> jac_index_;

  std::vector<std::shared_ptr<const CostTerm>> costs_;
  std::vector<std::vector<int>> cost_hess_slots_;
  Pattern hess_pattern_;
  std::map<std::pair<int, int>, int> hess_index_;
  bool has_hessian_ = true;
};

// Finite-difference check of a problem's derivatives at x (central differences, step
// h * max(1, |x_j|)). Errors are max |analytic - fd| / max(1, |fd|) over all entries, so a
// nonzero missing from a pattern shows up too. The constraint Hessian is checked block by block
// (weights fixed, nonzero) against differences of the analytic Jacobian, the cost Hessian against
// differences of the analytic gradient.
struct DerivativeErrors {
  double gradient = 0.0;
  double jacobian = 0.0;
  double hessian = 0.0;
  bool hessian_checked = false;  // false when the problem has no exact Hessian
  std::string worst;             // the entry with the largest error, e.g. "jacobian circle[0], x[1]"
  double Max() const;
};
DerivativeErrors CheckDerivatives(const Problem& problem, const Eigen::VectorXd& x,
                                  double h = 1e-6);

}  // namespace concord::nlp
