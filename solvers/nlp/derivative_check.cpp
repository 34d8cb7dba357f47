// Central finite differences against a problem's analytic derivatives.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "solvers/common/errors.h"
#include "solvers/nlp/nlp.h"

namespace concord::nlp {

double DerivativeErrors::Max() const { return std::max({gradient, jacobian, hessian}); }

namespace {

// Weights for the rows of one block: nonzero and distinct, so that errors in different rows do
// not cancel.
double RowWeight(int k) { return (k % 2 == 0 ? 1.0 : -1.0) * (1.0 + 0.37 * (k % 5)); }

// One check: the analytic derivatives at x, their differences column by column, and the worst
// entry seen so far.
class Checker {
 public:
  Checker(const Problem& problem, const Eigen::VectorXd& x, double h)
      : p_(problem), x_(x), h_(h), n_(problem.NumVariables()), m_(problem.NumConstraints()) {
    grad_.resize(n_);
    p_.CostGradient(x_, grad_);
    jac_ = p_.DenseJacobian(x_);
    out_.hessian_checked = p_.HasHessian();
    if (out_.hessian_checked) AnalyticHessians();
  }

  DerivativeErrors Run() {
    Eigen::VectorXd xp = x_, xm = x_;
    for (int j = 0; j < n_; ++j) {
      const double step = h_ * std::max(1.0, std::abs(x_[j]));
      xp[j] = x_[j] + step;
      xm[j] = x_[j] - step;
      Column(j, xp, xm, xp[j] - xm[j]);  // the step actually taken, after rounding
      xp[j] = x_[j];
      xm[j] = x_[j];
    }
    if (out_.hessian_checked) CompareHessians();
    return out_;
  }

 private:
  void Consider(double& slot, double analytic, double fd, const std::function<std::string()>& where) {
    double err = std::abs(analytic - fd) / std::max(1.0, std::abs(fd));
    if (!std::isfinite(err)) err = kInfinity;
    slot = std::max(slot, err);
    if (err > worst_) {
      worst_ = err;
      out_.worst = where();
    }
  }

  // The cost Hessian, and per constraint block the Hessian of its weighted rows.
  void AnalyticHessians() {
    cost_hess_ = p_.DenseLagrangianHessian(x_, 1.0, Eigen::VectorXd::Zero(m_));
    cost_hess_fd_.resize(n_, n_);
    for (const auto& b : p_.ConstraintBlocks()) {
      Eigen::VectorXd w = Eigen::VectorXd::Zero(m_);
      const int offset = p_.ConstraintOffset(b->Name());
      for (int k = 0; k < b->Size(); ++k) w[offset + k] = RowWeight(k);
      block_hess_.push_back(p_.DenseLagrangianHessian(x_, 0.0, w));
      block_hess_fd_.emplace_back(n_, n_);
      weights_.push_back(std::move(w));
    }
  }

  // Central differences in x_j: the gradient and Jacobian entries now, a column of each
  // differenced Hessian for later.
  void Column(int j, const Eigen::VectorXd& xp, const Eigen::VectorXd& xm, double two_step) {
    const double dfd = (p_.Cost(xp) - p_.Cost(xm)) / two_step;
    Consider(out_.gradient, grad_[j], dfd, [&] { return "gradient " + p_.DescribeVariable(j); });
    if (m_ > 0) {
      Eigen::VectorXd gp(m_), gm(m_);
      p_.Constraints(xp, gp);
      p_.Constraints(xm, gm);
      for (int r = 0; r < m_; ++r) {
        Consider(out_.jacobian, jac_(r, j), (gp[r] - gm[r]) / two_step, [&] {
          return "jacobian " + p_.DescribeConstraint(r) + " / " + p_.DescribeVariable(j);
        });
      }
    }
    if (!out_.hessian_checked) return;
    Eigen::VectorXd grad_p(n_), grad_m(n_);
    p_.CostGradient(xp, grad_p);
    p_.CostGradient(xm, grad_m);
    cost_hess_fd_.col(j) = (grad_p - grad_m) / two_step;
    if (block_hess_.empty()) return;
    const Eigen::MatrixXd jp = p_.DenseJacobian(xp);
    const Eigen::MatrixXd jm = p_.DenseJacobian(xm);
    for (std::size_t b = 0; b < block_hess_.size(); ++b)
      block_hess_fd_[b].col(j) = (jp - jm).transpose() * weights_[b] / two_step;
  }

  void CompareHessians() {
    const auto& blocks = p_.ConstraintBlocks();
    for (int j = 0; j < n_; ++j) {
      for (int i = 0; i < n_; ++i) {
        Consider(out_.hessian, cost_hess_(i, j), cost_hess_fd_(i, j), [&] {
          return "hessian of the cost / " + p_.DescribeVariable(i) + ", " + p_.DescribeVariable(j);
        });
        for (std::size_t b = 0; b < blocks.size(); ++b) {
          Consider(out_.hessian, block_hess_[b](i, j), block_hess_fd_[b](i, j), [&] {
            return "hessian of constraint '" + blocks[b]->Name() + "' / " + p_.DescribeVariable(i) +
                   ", " + p_.DescribeVariable(j);
          });
        }
      }
    }
  }

  const Problem& p_;
  const Eigen::VectorXd& x_;
  const double h_;
  const int n_, m_;
  DerivativeErrors out_;
  double worst_ = -1.0;
  Eigen::VectorXd grad_;
  Eigen::MatrixXd jac_, cost_hess_, cost_hess_fd_;
  std::vector<Eigen::VectorXd> weights_;
  std::vector<Eigen::MatrixXd> block_hess_, block_hess_fd_;
};

}  // namespace

DerivativeErrors CheckDerivatives(const Problem& problem, const Eigen::VectorXd& x, double h) {
  constexpr const char* kSource = "nlp::CheckDerivatives";
  if (x.size() != problem.NumVariables())
    throw DimensionError(kSource, "", "x", x.size(), 1, problem.NumVariables(), 1);
  if (!(h > 0.0) || !std::isfinite(h)) throw InputError(kSource, "h", "must be a finite number > 0");
  return Checker(problem, x, h).Run();
}

}  // namespace concord::nlp
