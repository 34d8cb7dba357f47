// Central finite differences against a problem's analytic derivatives.
#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "solvers/nlp/nlp.h"

namespace concord::nlp {

double DerivativeErrors::Max() const { return std::max({gradient, jacobian, hessian}); }

namespace {

// Weights for the rows of one block: nonzero and distinct, so that errors in different rows do
// not cancel.
double RowWeight(int k) { return (k % 2 == 0 ? 1.0 : -1.0) * (1.0 + 0.37 * (k % 5)); }

}  // namespace

DerivativeErrors CheckDerivatives(const Problem& problem, const Eigen::VectorXd& x, double h) {
  const int n = problem.NumVariables();
  const int m = problem.NumConstraints();
  if (x.size() != n) {
    throw std::invalid_argument("CheckDerivatives: x has " + std::to_string(x.size()) +
                                " entries, the problem " + std::to_string(n) + " variables");
  }
  if (!(h > 0.0) || !std::isfinite(h)) {
    throw std::invalid_argument("CheckDerivatives: step h must be a finite number > 0");
  }

  DerivativeErrors out;
  double worst = -1.0;
  auto consider = [&](double& slot, double analytic, double fd,
                      const std::function<std::string()>& where) {
    double err = std::abs(analytic - fd) / std::max(1.0, std::abs(fd));
    if (!std::isfinite(err)) err = kInfinity;
    slot = std::max(slot, err);
    if (err > worst) {
      worst = err;
      out.worst = where();
    }
  };

  Eigen::VectorXd grad(n), grad_p(n), grad_m(n);
  problem.CostGradient(x, grad);
  const Eigen::MatrixXd jac = problem.DenseJacobian(x);

  const auto& blocks = problem.ConstraintBlocks();
  const bool hess = problem.HasHessian();
  out.hessian_checked = hess;
  Eigen::MatrixXd cost_hess, cost_hess_fd;
  std::vector<Eigen::VectorXd> weights;
  std::vector<Eigen::MatrixXd> block_hess, block_hess_fd;
  if (hess) {
    const Eigen::VectorXd no_lambda = Eigen::VectorXd::Zero(m);
    cost_hess = problem.DenseLagrangianHessian(x, 1.0, no_lambda);
    cost_hess_fd.resize(n, n);
    for (const auto& b : blocks) {
      Eigen::VectorXd w = Eigen::VectorXd::Zero(m);
      const int offset = problem.ConstraintOffset(b->Name());
      for (int k = 0; k < b->Size(); ++k) w[offset + k] = RowWeight(k);
      block_hess.push_back(problem.DenseLagrangianHessian(x, 0.0, w));
      block_hess_fd.emplace_back(n, n);
      weights.push_back(std::move(w));
    }
  }

  Eigen::VectorXd xp = x, xm = x, gp(m), gm(m);
  for (int j = 0; j < n; ++j) {
    const double step = h * std::max(1.0, std::abs(x[j]));
    xp[j] = x[j] + step;
    xm[j] = x[j] - step;
    const double two_step = xp[j] - xm[j];  // the step actually taken, after rounding

    const double dfd = (problem.Cost(xp) - problem.Cost(xm)) / two_step;
    consider(out.gradient, grad[j], dfd, [&] { return "gradient " + problem.DescribeVariable(j); });

    if (m > 0) {
      problem.Constraints(xp, gp);
      problem.Constraints(xm, gm);
      for (int r = 0; r < m; ++r) {
        consider(out.jacobian, jac(r, j), (gp[r] - gm[r]) / two_step, [&] {
          return "jacobian " + problem.DescribeConstraint(r) + " / " + problem.DescribeVariable(j);
        });
      }
    }

    if (hess) {
      problem.CostGradient(xp, grad_p);
      problem.CostGradient(xm, grad_m);
      cost_hess_fd.col(j) = (grad_p - grad_m) / two_step;
      if (!blocks.empty()) {
        const Eigen::MatrixXd jp = problem.DenseJacobian(xp);
        const Eigen::MatrixXd jm = problem.DenseJacobian(xm);
        for (std::size_t b = 0; b < blocks.size(); ++b) {
          block_hess_fd[b].col(j) = (jp - jm).transpose() * weights[b] / two_step;
        }
      }
    }
    xp[j] = x[j];
    xm[j] = x[j];
  }

  if (hess) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        consider(out.hessian, cost_hess(i, j), cost_hess_fd(i, j), [&] {
          return "hessian of the cost / " + problem.DescribeVariable(i) + ", " +
                 problem.DescribeVariable(j);
        });
        for (std::size_t b = 0; b < blocks.size(); ++b) {
          consider(out.hessian, block_hess[b](i, j), block_hess_fd[b](i, j), [&] {
            return "hessian of constraint '" + blocks[b]->Name() + "' / " +
                   problem.DescribeVariable(i) + ", " + problem.DescribeVariable(j);
          });
        }
      }
    }
  }
  return out;
}

}  // namespace concord::nlp
